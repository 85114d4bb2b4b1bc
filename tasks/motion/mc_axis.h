/* mc_axis.h -- the axis reference of the motion library (MC_Axis, one per axis: what B&R's
 * NC manager keeps for an ACOPOS axis): its binding to the drive frame, its parameters and
 * the PLCopen axis state diagram. Plain C, no heap; the function blocks are in mc_blocks.h. */
#ifndef MC_AXIS_H
#define MC_AXIS_H

#include <stdint.h>

#include "drive/drive_frame.h"
#include "tasks/motion/mc_error.h"

/* The PLCopen axis states (Part 1, state diagram). DiscreteMotion and ContinuousMotion
 * exist for the diagram (MC_MoveAbsolute / MC_MoveVelocity are not in this library);
 * the cyclic set position of MC_BR_MoveCyclicPosition is SynchronizedMotion. */
typedef enum MC_AxisState {
    MC_STATE_DISABLED = 0,
    MC_STATE_STANDSTILL = 1,
    MC_STATE_HOMING = 2,
    MC_STATE_DISCRETE_MOTION = 3,
    MC_STATE_CONTINUOUS_MOTION = 4,
    MC_STATE_SYNCHRONIZED_MOTION = 5,
    MC_STATE_STOPPING = 6,
    MC_STATE_ERRORSTOP = 7
} MC_AxisState;
#define MC_STATE_COUNT 8
const char *mc_state_name(MC_AxisState s);

#define MC_TEXT_MAX 80          /* error texts, NUL included */
/* A command written in cycle k acts in the drive in bus cycle k+1 and is seen in the status
 * of cycle k+2 (drive_frame.h's frame, one bus cycle each way): a status read sooner may
 * predate it. */
#define MC_ROUND_TRIP_CYCLES 2u

/* One axis' parameters, motor side (theta_m = GearRatio * theta), SI units. */
typedef struct MC_AxisParams {
    double cycle_s;             /* s: period of the block calls (class #1 = bus cycle) */
    double home_position;       /* rad: the motor position of the home pose */
    double home_tolerance;      /* rad: "in the home position" (thesis 8.3) within this */
    double s_min, s_max;        /* rad: software limits of the set position (arm limits) */
    double speed_max;           /* rad/s: a set-position step above speed_max * cycle_s is refused */
    double jump_max;            /* rad: largest |set - actual| a cyclic move may start with */
    double stop_decel;          /* rad/s^2: MC_Stop's default, the ErrorStop and disable ramp */
    double power_timeout_s;     /* s: enable + brake open must be reported within this */
    double home_timeout_s;      /* s: homed must be reported within this */
} MC_AxisParams;

/* The axis reference. Bound once (mc_axis_bind); the blocks command it through cmd and
 * read st. Members are the library's: read them through the MC_Read* blocks. */
typedef struct MC_Axis {
    DriveCommand *cmd;          /* the bus output of this drive */
    const DriveStatus *st;      /* the bus input of this drive */
    const DriveStatus *brake_master; /* the drive whose brake signal holds this axis, or NULL */
    MC_AxisParams par;
    int bound;
    MC_AxisState state;
    uint16_t error_id;          /* the axis error (ErrorStop), MC_ERR_NONE otherwise */
    int32_t drive_error;        /* DriveError of the fault, DRIVE_ERR_NONE otherwise */
    char error_text[MC_TEXT_MAX];
    int power;                  /* MC_Power has the drive enabled (commanded) */
    int powered;                /* ... and the drive reports enabled with open brake */
    int off_pending;            /* ENABLE went low: no new ENABLE until the drive reports off */
    uint32_t off_cycles;        /* cycles since ENABLE went low (the status is that old) */
    int home_aborted;           /* a homing was aborted (CommandAborted): its SET_HOME may have
                                 * reached the drive, which may report homed; the axis is not
                                 * homed until an MC_Home is Done (PLCopen: only Done homes) */
    int referenced;             /* the drive reported homed since bind and no restore was refused
                                 * since: unhomed now, it lost its reference (restore position) */
    double s_cmd;               /* rad: the set position handed to the drive */
    double s_last;              /* rad: s_cmd one cycle earlier */
    double v_cmd;               /* rad/s: the set speed of the last cycle */
    double ramp_decel;          /* rad/s^2: > 0 while a stop ramp runs */
    int stop_hold;              /* MC_Stop holds the axis in Stopping (its Execute is high) */
    int end_ramp;               /* Stopping is the cyclic move's end ramp, no MC_Stop's */
    uint32_t motion_id;         /* incremented when a block takes the motion: older ones abort */
    uint32_t par_seq;           /* the parameter channel's last request (MC_BR_WriteParID) */
    int par_busy;               /* ... and it waits for its answer */
} MC_Axis;

/* Binds ax to a drive's frame and parameters; brake_master NULL for an own brake. The set
 * position starts at the actual position. 0, or MC_ERR_AXIS_INVALID / MC_ERR_BAD_INPUT. */
int mc_axis_bind(MC_Axis *ax, DriveCommand *cmd, const DriveStatus *st,
                 const DriveStatus *brake_master, const MC_AxisParams *par);
/* The NC manager's part, once per cycle before the blocks: drive faults and a lost enable
 * or brake -> ErrorStop, the set position following the actual one while off, the stop
 * ramps. Bounded work. */
void mc_axis_update(MC_Axis *ax);

/* --- for the function blocks (mc_*.c) --- */
/* Enter ErrorStop with an axis error (the first error is kept until MC_Reset). */
void mc_axis_error(MC_Axis *ax, uint16_t id, int32_t drive_error);
/* Hand s [rad] to the drive as the next set position: refused (ErrorStop, returns the
 * ErrorID) when not finite, outside [s_min, s_max] or a step over speed_max * cycle_s. */
int mc_axis_set_position(MC_Axis *ax, double s);
/* MC_Power's Enable rising: the drive commanded on (ENABLE, and BRAKE_RELEASE if permitted)
 * in this cycle, or, while a switch-off is pending, once the drive has reported off. */
void mc_axis_power_on(MC_Axis *ax);
/* Switch the drive off (MC_Power's Enable falling): Disabled, ErrorStop stays ErrorStop. */
void mc_axis_power_off(MC_Axis *ax);
/* Start a stop ramp at decel [rad/s^2] from the current set speed. */
void mc_axis_start_ramp(MC_Axis *ax, double decel);
/* 1 if this axis' brake may open: own brake, or the brake master's is open. */
int mc_axis_brake_permitted(const MC_Axis *ax);
/* 1 while the axis is not yet at rest: a stop ramp runs (MC_Stop, the cyclic move's end, an
 * ErrorStop with the drive on), or its drive is still switching off after ENABLE fell (with
 * its brake open it holds until the brake has closed), or, ENABLE low, the drive still
 * reports its brake open (after a fault the brake closes brake_delay later: axis 1's closes
 * axes 2-3's too). */
int mc_axis_stopping(const MC_Axis *ax);
/* Take the motion: returns the new motion id; a block holding an older one is aborted. */
uint32_t mc_axis_take_motion(MC_Axis *ax);
/* The actual position. */
static inline double mc_axis_actual(const MC_Axis *ax) { return ax->st->s_act; }
/* 1 if the axis is homed: the drive reports homed and no homing was aborted since the last
 * MC_Home Done (an aborted one may have set the drive's counter). */
static inline int mc_axis_homed(const MC_Axis *ax)
{
    return (ax->st->status & DRIVE_ST_HOMED) && !ax->home_aborted;
}
/* The refusal of a motion command in Stopping, naming its cause: an MC_Stop (1005) or the
 * cyclic move's end ramp (1019). */
static inline uint16_t mc_axis_stopping_error(const MC_Axis *ax)
{
    return ax->end_ramp ? MC_ERR_END_RAMP : MC_ERR_STOPPING;
}

#endif
