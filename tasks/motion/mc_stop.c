/* mc_stop.c -- MC_Stop: ramps the set speed to zero with Deceleration (Stopping), Done at
 * rest; the axis stays Stopping while Execute is high (moves refused) and returns to
 * Standstill when it falls. Refused on a Disabled axis, in ErrorStop, and while another
 * MC_Stop has the axis (CODESYS's reading of Part 1: the running stop is not aborted). */
#include "tasks/motion/mc_blocks.h"

#include <math.h>

static uint16_t stop_refusal(const MC_Stop_typ *fb)
{
    const MC_Axis *ax = fb->Axis;
    if (!ax || !ax->bound)
        return MC_ERR_AXIS_INVALID;
    if (!isfinite(fb->Deceleration) || fb->Deceleration < 0)
        return MC_ERR_BAD_INPUT;
    if (ax->state == MC_STATE_DISABLED)
        return MC_ERR_NOT_POWERED;
    if (ax->state == MC_STATE_ERRORSTOP)
        return MC_ERR_ERRORSTOP;
    if (ax->state == MC_STATE_STOPPING && !ax->end_ramp)
        return MC_ERR_STOPPING;   /* another MC_Stop holds the axis */
    return MC_ERR_NONE;
}

void MC_Stop(MC_Stop_typ *fb)
{
    int rising = fb->Execute && !fb->execute_old;
    fb->execute_old = fb->Execute;
    MC_Axis *ax = fb->Axis;
    if (!fb->Execute && !fb->Busy) {
        if (fb->Done && ax && ax->motion_id == fb->motion && ax->state == MC_STATE_STOPPING) {
            ax->stop_hold = 0;                 /* released: back to Standstill */
            ax->state = MC_STATE_STANDSTILL;
        }
        fb->Done = fb->Error = fb->CommandAborted = 0;
        fb->ErrorID = 0;
    }
    if (rising && !fb->Busy) {
        fb->Done = fb->Error = fb->CommandAborted = 0;
        fb->ErrorID = 0;
        uint16_t id = stop_refusal(fb);
        if (id != MC_ERR_NONE) {
            fb->Error = 1;
            fb->ErrorID = id;
            return;
        }
        ax->cmd->control &= ~DRIVE_CTRL_SET_HOME;
        fb->motion = mc_axis_take_motion(ax);
        ax->state = MC_STATE_STOPPING;
        ax->stop_hold = 1;
        mc_axis_start_ramp(ax, fb->Deceleration > 0 ? fb->Deceleration : ax->par.stop_decel);
        fb->Busy = 1;
    }
    if (!fb->Busy && !fb->Done)
        return;
    if (ax->motion_id != fb->motion) {   /* ErrorStop or power off */
        if (fb->Busy) {
            fb->Busy = 0;
            fb->CommandAborted = 1;
        }
        return;   /* a Done stop stays Done until Execute falls: it had completed */
    }
    ax->stop_hold = fb->Execute;
    if (fb->Busy && ax->ramp_decel == 0.0) {
        fb->Busy = 0;
        fb->Done = 1;
        if (!fb->Execute)
            ax->state = MC_STATE_STANDSTILL;
    }
}
