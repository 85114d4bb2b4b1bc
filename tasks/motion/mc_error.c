/* mc_error.c -- texts of the motion library's ErrorIDs and of the drive's error numbers:
 * constant strings, so cyclic code can hand them out without formatting. */
#include "tasks/motion/mc_error.h"

#include "drive/drive_frame.h"

const char *mc_error_text(uint16_t id)
{
    switch ((MC_ErrorID)id) {
    case MC_ERR_NONE: return "no error";
    case MC_ERR_AXIS_INVALID: return "axis not bound to a drive";
    case MC_ERR_NOT_POWERED: return "axis not powered: MC_Power first";
    case MC_ERR_ERRORSTOP: return "axis in ErrorStop: MC_Reset first";
    case MC_ERR_STATE: return "command not allowed in the axis state";
    case MC_ERR_STOPPING: return "axis stopping: release MC_Stop first";
    case MC_ERR_NOT_HOMED: return "axis not homed: MC_Home first";
    case MC_ERR_BAD_INPUT: return "input not finite or out of range";
    case MC_ERR_JUMP: return "set position too far from actual: would jump";
    case MC_ERR_DRIVE_NOT_READY: return "drive not ready";
    case MC_ERR_START_ORDER: return "start axis 1 first: its brake releases axes 1-3";
    case MC_ERR_NOT_AT_HOME: return "motors start only in the home position";
    case MC_ERR_POWER_TIMEOUT: return "drive not enabled with open brake in time";
    case MC_ERR_HOME_TIMEOUT: return "drive not homed in time";
    case MC_ERR_RESET_FAILED: return "drive fault persists after reset";
    case MC_ERR_PARID_REFUSED: return "drive refused the parameter write";
    case MC_ERR_PARID_TIMEOUT: return "drive did not answer the parameter write in time";
    case MC_ERR_RESTORE_REFUSED: return "lost reference not restorable: home by hand";
    case MC_ERR_NO_REFERENCE: return "no reference to restore: home directly";
    case MC_ERR_END_RAMP: return "axis ramping to rest after its cyclic move: wait for Standstill";
    case MC_ERR_BUFFER_MODE: return "buffer mode not supported: only mcABORTING";
    case MC_ERR_DRIVE_FAULT: return "drive fault";
    case MC_ERR_DRIVE_DISABLED: return "drive switched off without command";
    case MC_ERR_SET_STEP: return "set position step over the speed limit";
    case MC_ERR_LIMIT: return "set position outside the arm limits";
    case MC_ERR_BRAKE: return "brake closed: axis 1 switched off";
    }
    return "unknown error";
}

const char *mc_drive_error_text(int32_t drive_error)
{
    switch (drive_error) {
    case DRIVE_ERR_NONE: return "none";
    case DRIVE_ERR_LAG: return "lag error over its limit";
    case DRIVE_ERR_END_STOP: return "end stop reached";
    case DRIVE_ERR_ENCODER: return "resolver fault";
    case DRIVE_ERR_OVERSPEED: return "overspeed";
    case DRIVE_ERR_PLANT: return "plant solver failure";
    }
    return "unknown drive error";
}
