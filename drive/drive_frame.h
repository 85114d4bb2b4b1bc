/* drive_frame.h -- the cyclic data frame between the PLC and one servo drive (ACOPOS over POWERLINK):
 * what the NC manager exchanges with the drive every bus cycle (0.4 ms), motor side, SI units. */
#ifndef DRIVE_FRAME_H
#define DRIVE_FRAME_H

#include <stdint.h>

#define DRIVE_AXES 4
/* DriveCommand.control bits (PLC -> drive) */
#define DRIVE_CTRL_ENABLE        0x01u /* controller on: power stage and loops active */
#define DRIVE_CTRL_BRAKE_RELEASE 0x02u /* open the holding brake (only honoured while enabled) */
#define DRIVE_CTRL_FAULT_RESET   0x04u /* rising edge clears a latched fault whose cause is gone */
#define DRIVE_CTRL_SET_HOME      0x08u /* rising edge: homing in home_mode (DriveHomeMode) */
#define DRIVE_CTRL_QUICKSTOP     0x10u /* quick stop (level): the drive ramps its own set speed to 0 with
                                        * quickstop_decel from the actual speed, holds, closes the brake and
                                        * switches off; set by the bus master when the PLC stops cycling
                                        * (the twin: after its own common ramp, twin/sync_stop.h,
                                        * or at once when it cannot plan one) */
/* DriveCommand.home_mode, taken on the SET_HOME edge (acopos_drive.h says how):
 * DIRECT: the position counter is set so s_act = home_position (B&R's direct homing);
 * RESTORE: after a lost reference (a resolver fault), the count is restored from the last valid
 * count and the resolver's single-turn angle (B&R's ncRESTORE_POS); home_position is not used.
 * Refused (DRIVE_ST_HOME_REFUSED, the axis stays unhomed) when the drive has no valid count of
 * this power-on or the motor may have turned half a revolution while the reference was lost. */
typedef enum DriveHomeMode { DRIVE_HOME_DIRECT = 0, DRIVE_HOME_RESTORE = 1 } DriveHomeMode;
typedef enum DriveMode { DRIVE_MODE_POSITION = 0,  /* cascade of Fig. 6.1: s_set + torque_load feed-forward */
                         DRIVE_MODE_TORQUE = 1 } DriveMode; /* loops off, current from torque_load only (9.1) */
/* The parameter channel (the acyclic ParID service that MC_BR_WriteParID and MC_BR_ReadParID
 * use, carried in the cyclic frame): a DriveCommand.par_seq different from the last one the
 * drive saw asks it to write par_value to parameter par_id, or, with DRIVE_PAR_READ or-ed into
 * par_id, only to report it; the drive answers in DriveStatus with par_ack = that seq,
 * par_result (DriveParResult) and par_value = the value now in force (a read-back). One
 * request per frame; a written value holds until the next write (or the drive's power-on,
 * which restores the drive table). par_seq 0 is "no request". Values SI, motor side. */
#define DRIVE_PAR_READ 0x100  /* or-ed into DriveCommand.par_id: read, write nothing */
typedef enum DriveParId {
    DRIVE_PAR_NONE = 0,
    DRIVE_PAR_FF_KV_TORQUE = 1,   /* N m s/rad: Fig. 6.4 kv_torque, speed-proportional losses */
    DRIVE_PAR_FF_INERTIA = 2,     /* kg m^2: Fig. 6.4 inertia (motor side) */
    DRIVE_PAR_FF_TORQUE_POS = 3,  /* N m: Fig. 6.4 torque_pos, added while v_feed > 0 (>= 0) */
    DRIVE_PAR_FF_TORQUE_NEG = 4,  /* N m: Fig. 6.4 torque_neg, added while v_feed < 0 (<= 0) */
    DRIVE_PAR_QUICKSTOP_DECEL = 5 /* rad/s^2: the quick-stop ramp's deceleration (drive table,
                                   * DRIVE_CTRL_QUICKSTOP), read only */
} DriveParId;
#define DRIVE_PAR_COUNT 6
typedef enum DriveParResult {
    DRIVE_PAR_OK = 0,
    DRIVE_PAR_UNKNOWN_ID = 1,     /* no such parameter */
    DRIVE_PAR_OUT_OF_RANGE = 2,   /* not finite or outside the parameter's range: not written */
    DRIVE_PAR_READ_ONLY = 3       /* a write to a read-only parameter: not written */
} DriveParResult;

typedef struct DriveCommand {
    uint32_t control;
    int32_t mode;           /* DriveMode */
    double s_set;           /* rad, motor side: the cyclic set position (MC_BR_MoveCyclicPosition) */
    double torque_load;     /* N m, motor side: feed-forward of Fig. 6.4 (MC_BR_CyclicWrite) */
    double home_position;   /* rad, motor side, taken on the DRIVE_CTRL_SET_HOME edge */
    int32_t home_mode;      /* DriveHomeMode, taken on the same edge */
    uint32_t par_seq;       /* parameter channel: a new value is a new write request, 0 none */
    int32_t par_id;         /* DriveParId */
    double par_value;       /* the value to write */
} DriveCommand;
/* DriveStatus.status bits (drive -> PLC) */
#define DRIVE_ST_READY        0x01u /* power on, no fault: may be enabled */
#define DRIVE_ST_ENABLED      0x02u /* controller active */
#define DRIVE_ST_BRAKE_OPEN   0x04u
#define DRIVE_ST_FAULT        0x08u /* latched; error_id says which */
#define DRIVE_ST_WARNING      0x10u /* e.g. torque at its limit for a moment */
#define DRIVE_ST_HOMED        0x20u
#define DRIVE_ST_TORQUE_LIMIT 0x40u /* torque command clipped this cycle */
#define DRIVE_ST_QUICKSTOP    0x80u /* a quick stop is running or has switched the drive off (until
                                     * QUICKSTOP is low and ENABLE was seen low: a new switch-on) */
#define DRIVE_ST_HOME_REFUSED 0x100u /* the last SET_HOME edge (RESTORE) was refused: the reference
                                      * stays lost, until the next SET_HOME edge */
#define DRIVE_ST_REF_KEPT     0x200u /* the drive keeps a valid count of this power-on (homed once,
                                      * no restore refused since): HOMED, or a restore may follow */
typedef enum DriveError { DRIVE_ERR_NONE = 0, DRIVE_ERR_LAG = 1 /* lag error over its limit */,
    DRIVE_ERR_END_STOP = 2, DRIVE_ERR_ENCODER = 3 /* resolver fault */, DRIVE_ERR_OVERSPEED = 4,
    DRIVE_ERR_PLANT = 5 /* plant solver failure: the twin's own fault */ } DriveError;
typedef struct DriveStatus {
    uint32_t status;
    int32_t error_id;       /* DriveError */
    double s_act;           /* rad, motor side: resolver position (quantised) */
    double v_act;           /* rad/s, motor side: the speed loop's measured speed */
    double torque_act;      /* N m, motor side: the drive's torque = its torque constant x its current */
    double lag_error;       /* rad, motor side: s_set - s_act as the position loop sees it */
    double torque_feed;     /* N m: the feed-forward in use (Fig. 6.4 output) */
    uint32_t par_ack;       /* parameter channel: the par_seq last answered, 0 none yet */
    int32_t par_result;     /* DriveParResult of that request */
    double par_value;       /* the value in force of its par_id after it (read-back) */
} DriveStatus;

#endif
