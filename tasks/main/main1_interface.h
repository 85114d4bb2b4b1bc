/* main1_interface.h -- Main1's process variables (tasks/README.md, "Main1"): the command a
 * non-cyclic client (HMI, DDS, tests) writes as one transaction with a new counter, Main1's
 * reply (acknowledged counter, refusal reason) and its status (state machine, set and actual
 * TCP, joint set values, the feed-forward source in use). SI units, base frame {R}. */
#ifndef MAIN1_INTERFACE_H
#define MAIN1_INTERFACE_H

#include <stdint.h>

#include "plc_runtime/plc_types.h"
#include "tasks/main/main1_reason.h" /* MainReason: the codes of refusals and messages */
#include "tasks/model_interface.h"   /* ModelFfSource: the feed-forward sources */

#define MAIN1_COMMAND_PV "Main1.command"   /* external: declared by the client before start */
#define MAIN1_REPLY_PV "Main1.reply"
#define MAIN1_STATUS_PV "Main1.status"
#define MAIN1_TEXT_MAX 80                  /* STRING[79] */

/* The states of thesis chapter 7 (Figure 7.1 and 7.2), plus two of this project:
 * STATE_STOPPING (a stop of a point-to-point move along its line) and STATE_ERROR (the axes
 * stopped by ErrorHandling; only a reset leaves it). */
typedef enum MainState {
    STATE_WAIT = 0,
    STATE_CHECK_WORKSPACE = 1,
    STATE_MOVING = 2,
    STATE_REF_CHANGE = 3,
    STATE_JOGGING = 4,
    STATE_STOPPING = 5,
    STATE_ERROR = 6
} MainState;

typedef enum MainCommandCode {
    CMD_NONE = 0,
    CMD_MOVE = 1,        /* target, acc [m/s^2] */
    CMD_HOME = 2,        /* acc [m/s^2]: a move to the home pose */
    CMD_JOG_LINE = 3,    /* dir, speed [m/s], acc [m/s^2], profile */
    CMD_JOG_CIRCLE = 4,  /* centre (x, z; y is the plate's), speed [rad/s], acc [rad/s^2] */
    CMD_JOG_SPEED = 5,   /* a new jog speed while jogging: speed, acc */
    CMD_STOP = 6,        /* stop the move or jog (controlled) */
    CMD_RESET = 7,       /* acknowledge a refusal or an error */
    CMD_FF_SOURCE = 8,   /* ff (ModelFfSource), switchspeed */
    CMD_PARAM_SET = 9,   /* apply Main1.param_request (app_params.h) */
    CMD_MOTORS_ON = 10,  /* thesis 8.3: axis 1 first, then 2-4, each homed */
    CMD_MOTORS_OFF = 11,
    CMD_AXIS_POWER = 12  /* axis (1..4): power and home that axis alone, the Start motors
                          * page's switch (8.3): axis 1 first, then 2-4; motors on once all are */
} MainCommandCode;
#define MAIN1_COMMAND_CODES 13

/* s: an FF_SOURCE that changes the drives' Fig. 6.4 parameters is answered once every drive
 * has confirmed them, or refused after this (four writes of 2 bus cycles each; each write
 * has its own MC_PARID_TIMEOUT_S of 50 ms). Any other command is answered in its cycle. */
#define MAIN1_FF_WRITE_TIMEOUT_S 0.25
/* s: a RESET in STATE_ERROR while an axis still runs its stop ramp (ErrorHandling's MC_Stop,
 * an ErrorStop's ramp) is answered once every axis stands (PLCopen: MC_Reset only at
 * standstill, MC_Stop Done at rest), or refused after this, "reset: axes still stopping".
 * The longest ramp is MotorSpeedMax / AXIS_STOP_DECEL_MOTOR = 628 / 3141.6 = 0.20 s, and the
 * drives follow their set ramp with their position loop's lag (ms): 0.25 s covers both. */
#define MAIN1_RESET_WAIT_S 0.25

/* The source in force this cycle (the outcome of the choice). */
typedef enum MainModel {
    MODEL_NONE = 0, MODEL_DM1 = 1, MODEL_DM2 = 2, MODEL_EXACT = 3, MODEL_PARAM = 4
} MainModel;

typedef struct MainCommand {
    uint32_t counter;     /* UDINT: a new value is a new command */
    int32_t code;         /* MainCommandCode */
    double target[3];     /* m */
    double dir[3];        /* -: line jog direction (any length > 0) */
    double centre[3];     /* m: circle centre (its y is ignored: the circle lies in y = plate) */
    double speed;         /* m/s (line) or rad/s (circle) */
    double acc;           /* m/s^2 (move, line) or rad/s^2 (circle) */
    int32_t profile;      /* PathProfile: 0 cubic (thesis), 1 quintic (jerk-continuous) */
    int32_t ff;           /* ModelFfSource (none, param, dm, exact) */
    double switchspeed;   /* m/s or rad/s as the jog: 7.2's switch between the models */
    uint32_t client;      /* UDINT: who sent it (the command queue's client number), echoed */
    uint32_t request;     /* UDINT: that client's request number, echoed in the reply */
    int32_t axis;         /* AXIS_POWER: 1..4 */
} MainCommand;

/* One answer per command. A command answered later (FF_SOURCE, PARAM_SET, a RESET while axes
 * stop: MAIN1_*_S) holds every new one back until its answer: a client sends the next
 * command only after the answer to its last (the command queue does so for all clients). */
typedef struct MainReply {
    uint32_t ack_counter; /* UDINT: the counter of the last command answered */
    uint8_t accepted;     /* BOOL */
    char reason[MAIN1_TEXT_MAX]; /* STRING[79]: why refused, "" if accepted */
    uint32_t answered;    /* UDINT: commands answered since start */
    int32_t code;         /* MainReason: REASON_NONE when accepted */
    uint32_t client;      /* UDINT: the answered command's client and request, echoed */
    uint32_t request;
} MainReply;

typedef struct MainStatus {
    int32_t state;        /* MainState */
    int32_t ff;           /* ModelFfSource chosen */
    int32_t model;        /* MainModel in force */
    uint8_t motors_on;    /* BOOL: every axis powered, homed, cyclic */
    uint8_t axes_ready;   /* bit i: axis i + 1 powered and homed (the Start motors page) */
    uint8_t at_home;      /* BOOL: the axes stand (|v_act| <= 1 rad/s motor) within
                           * config.home_tolerance of home, at rest, the rest pose sent
                           * (8.3's home position from the actual positions) */
    uint8_t refused;      /* BOOL: a workspace refusal waits for a reset */
    uint8_t error;        /* BOOL: STATE_ERROR */
    uint32_t reset_count; /* UDINT: resets answered (ErrorHandling clears its latch on a new one) */
    double t_path;        /* s since the start of the path */
    double p_set[3];      /* m: set TCP */
    double v_set[3];      /* m/s */
    double p_act[3];      /* m: TCP from FK of the actual angles */
    double pos_error;     /* m: |p_set - p_act| */
    double theta[4];      /* rad: joint set values (arm side) */
    double dtheta[4];     /* rad/s */
    double ddtheta[4];    /* rad/s^2 */
    double torque_ff[4];  /* N m, motor side: the torque_load sent */
    double phi_done;      /* rad: circle jog, angle travelled */
    double switchspeed;   /* the switch speed in force */
    char message[MAIN1_TEXT_MAX]; /* STRING[79]: the latest refusal or error */
    int32_t message_code; /* MainReason of message (REASON_WORKSPACE, REASON_ERROR, ...) */
} MainStatus;

extern const PlcType main_command_type, main_reply_type, main_status_type;

const char *main_state_name(int s);

#endif
