/* mc_error.h -- the ErrorIDs of the motion library (tasks/motion/): what a function block's
 * ErrorID and the axis error (MC_ReadAxisError) mean, each with a fixed text for messages.
 * The numbers are this library's own (documented in tasks/README.md), stable across releases. */
#ifndef MC_ERROR_H
#define MC_ERROR_H

#include <stdint.h>

typedef enum MC_ErrorID {
    MC_ERR_NONE = 0,
    /* refusals of a block: the axis state is left as it was */
    MC_ERR_AXIS_INVALID = 1001,  /* the axis reference is not bound to a drive */
    MC_ERR_NOT_POWERED = 1002,   /* the axis is Disabled: the command needs MC_Power first */
    MC_ERR_ERRORSTOP = 1003,     /* the axis is in ErrorStop: MC_Reset first */
    MC_ERR_STATE = 1004,         /* not allowed in the axis' current state (e.g. Home while moving) */
    MC_ERR_STOPPING = 1005,      /* an MC_Stop has the axis (Stopping): a move or a second MC_Stop
                                  * waits until it is released (Execute low after Done) */
    MC_ERR_NOT_HOMED = 1006,     /* a cyclic move needs a homed axis (MC_Home) */
    MC_ERR_BAD_INPUT = 1007,     /* an input is not finite or out of its range */
    MC_ERR_JUMP = 1008,          /* cyclic set position too far from the actual one: would jump */
    MC_ERR_DRIVE_NOT_READY = 1009, /* the drive does not report READY (fault or no power) */
    MC_ERR_START_ORDER = 1010,   /* thesis 8.3: axis 1 first (its brake releases axes 1-3) */
    MC_ERR_NOT_AT_HOME = 1011,   /* thesis 8.3: motors start only in the home position */
    MC_ERR_POWER_TIMEOUT = 1012, /* the drive did not report enabled with open brake in time */
    MC_ERR_HOME_TIMEOUT = 1013,  /* the drive did not report homed at the position in time */
    MC_ERR_RESET_FAILED = 1014,  /* the drive's fault persists after FAULT_RESET (cause not gone) */
    MC_ERR_PARID_REFUSED = 1015, /* the drive refused a parameter write (unknown ParID, range) */
    MC_ERR_PARID_TIMEOUT = 1016, /* the drive did not answer a parameter write in time */
    MC_ERR_RESTORE_REFUSED = 1017, /* MC_Home: the drive refused to restore its position (the motor
                                    * may have turned half a revolution while the reference was lost) */
    MC_ERR_NO_REFERENCE = 1018,  /* MC_Home restore: the axis had no reference to restore */
    MC_ERR_END_RAMP = 1019,      /* the axis is Stopping on the end ramp of its cyclic move (its
                                  * Enable fell): a move waits for Standstill */
    MC_ERR_BUFFER_MODE = 1020,   /* a BufferMode other than mcABORTING (not implemented) */
    /* axis errors: the axis goes to ErrorStop */
    MC_ERR_DRIVE_FAULT = 1101,   /* the drive latched a fault; drive_error says which */
    MC_ERR_DRIVE_DISABLED = 1102, /* the drive switched its controller off without being told */
    MC_ERR_SET_STEP = 1103,      /* a set-position step faster than the speed limit */
    MC_ERR_LIMIT = 1104,         /* set position outside the software limits (arm limits) */
    MC_ERR_BRAKE = 1105          /* the shared brake closed (axis 1 off) while this axis was on */
} MC_ErrorID;

/* Fixed text of an ErrorID ("unknown error" for a number not above). */
const char *mc_error_text(uint16_t id);
/* Fixed text of a drive's DriveError (drive/drive_frame.h). */
const char *mc_drive_error_text(int32_t drive_error);

#endif
