/* axis_interface.h -- the process-variable interface of the axis layer (tasks/README.md):
 * per axis i (0..3) the request Axis_0i.request that a class-#1 program (Main1) writes, the
 * state Axis_0i.state that Axis_0i publishes, and the configuration Axis_0i.config that
 * AxisConfig publishes. Motor side (theta_m = GearRatio * theta), SI units. */
#ifndef AXIS_INTERFACE_H
#define AXIS_INTERFACE_H

#include <stdint.h>

#include "plc_runtime/plc_types.h"

#define AXIS_COUNT 4
#define AXIS_TEXT_MAX 80    /* error_text: STRING[79] */

/* What the commanding program asks of one axis, every cycle (levels unless said). */
typedef struct AxisRequest {
    uint8_t power;          /* BOOL: MC_Power.Enable; a rising edge is a start (thesis 8.3 rules) */
    uint8_t home;           /* BOOL, edge: MC_Home.Execute (mcHOME_DEFAULT: direct, s_act :=
                             * config.home_position; after a lost reference the position restored) */
    uint8_t stop;           /* BOOL: MC_Stop.Execute (Stopping while high) */
    uint8_t reset;          /* BOOL, edge: MC_Reset.Execute (leaves ErrorStop, clears a refusal) */
    uint8_t cyclic;         /* BOOL: MC_BR_MoveCyclicPosition + MC_BR_CyclicWrite .Enable */
    double s_set;           /* rad, motor side: the cyclic set position */
    double torque_load;     /* N m, motor side: the feed-forward of Fig. 6.4 */
    double stop_decel;      /* rad/s^2, motor side: MC_Stop.Deceleration (0: config.stop_decel) */
    /* The drive's Fig. 6.4 feed-forward parameters wanted (levels, motor side): Axis_0i writes
     * a value to the drive (MC_BR_WriteParID) whenever it differs from the one confirmed. All
     * 0 (thesis 6.2: the models' torque_load carries everything) unless the drive's parameter
     * feed-forward of 9.5 is chosen. */
    double ff_kv_torque;    /* N m s/rad: speed-proportional losses */
    double ff_inertia;      /* kg m^2 */
    double ff_torque_pos;   /* N m (>= 0): Coulomb torque while the set speed is > 0 */
    double ff_torque_neg;   /* N m (<= 0): ... while it is < 0 */
} AxisRequest;

/* What the axis reports, every cycle. */
typedef struct AxisState {
    int32_t state;          /* ENUM MC_AxisState: PLCopen state */
    uint8_t bound;          /* BOOL: the axis has its bus variables (an I/O driver declared them) */
    uint8_t power_on;       /* BOOL: MC_Power.Status (enabled, brake open) */
    uint8_t homed;          /* BOOL: the drive reports homed */
    uint8_t restored;       /* BOOL: the last homing restored the position after a lost reference
                             * (MC_Home's restore mode), not set it (direct): kept until the next */
    uint8_t cyclic_active;  /* BOOL: MC_BR_MoveCyclicPosition.Active */
    uint8_t busy;           /* BOOL: a command (power, home, stop, reset) is in progress */
    uint8_t done;           /* BOOL: the last home / stop / reset command is done */
    uint8_t stopping;       /* BOOL: not yet at rest: a stop ramp runs or the drive is still
                             * switching off (mc_axis_stopping); a RESET waits for its end */
    uint8_t error;          /* BOOL: ErrorStop, or the last command was refused */
    uint8_t warning;        /* BOOL: the drive warns (e.g. torque at its limit for a moment) */
    uint16_t error_id;      /* UINT: MC_ErrorID (tasks/motion/mc_error.h), 0: none */
    int32_t drive_error;    /* DINT: DriveError of a drive fault */
    uint32_t error_count;   /* UDINT: incremented at every new error or refusal */
    char error_text[AXIS_TEXT_MAX]; /* STRING[79]: what went wrong */
    double s_act;           /* rad: actual position */
    double v_act;           /* rad/s: actual speed */
    double torque_act;      /* N m: actual torque */
    double lag_error;       /* rad: lag error as the drive sees it */
    double s_set;           /* rad: the set position handed to the drive this cycle */
    /* The Fig. 6.4 parameters in force in the drive (its read-back after each write). */
    uint8_t ff_synced;      /* BOOL: all four confirmed and equal to the request's */
    uint16_t ff_error_id;   /* UINT: the last write's error (MC_ErrorID), 0: none; a refusal
                             * is kept until the request changes (not sent again), a timeout
                             * until a retry (one per MC_PARID_TIMEOUT_S) is answered */
    double ff_kv_torque;    /* N m s/rad */
    double ff_inertia;      /* kg m^2 */
    double ff_torque_pos;   /* N m */
    double ff_torque_neg;   /* N m */
    /* The drive table's quick-stop deceleration (MC_BR_ReadParID once the drive is there):
     * the bus master's safe stop decelerates with it, Main1's workspace rule predicts that
     * stop from it. */
    double quickstop_decel; /* rad/s^2, motor side; 0 until read */
    uint16_t quickstop_error_id; /* UINT: the read's error (MC_ErrorID), 0: none */
} AxisState;

/* The axis' parameters, as AxisConfig set them (read only for everyone else). */
typedef struct AxisConfigData {
    double gear_ratio;      /* -: theta_m = gear_ratio * theta */
    double home_position;   /* rad, motor side */
    double home_tolerance;  /* rad, motor side: "in the home position" (8.3) */
    double s_min, s_max;    /* rad, motor side: the arm limits */
    double speed_max;       /* rad/s, motor side */
    double jump_max;        /* rad: the largest |s_set - s_act| a cyclic move starts with */
    double stop_decel;      /* rad/s^2, motor side */
    int32_t brake_master;   /* DINT: the axis whose brake signal holds this one, -1: own */
    uint8_t bound;          /* BOOL */
} AxisConfigData;

extern const PlcType axis_request_type, axis_state_type, axis_config_type;
extern const PlcType axis_state_enum_type;   /* ENUM MC_AxisState */

#endif
