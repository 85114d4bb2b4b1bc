/* mc_cyclic.c -- the B&R cyclic blocks of thesis 8.1 that command the drive every cycle:
 * MC_BR_MoveCyclicPosition (the set position s_set) and MC_BR_CyclicWrite (torque_load,
 * the feed-forward of Fig. 6.4). */
#include "tasks/motion/mc_blocks.h"

#include <math.h>

static uint16_t cyclic_refusal(const MC_BR_MoveCyclicPosition_typ *fb)
{
    const MC_Axis *ax = fb->Axis;
    if (!ax || !ax->bound)
        return MC_ERR_AXIS_INVALID;
    if (!isfinite(fb->CyclicPosition))
        return MC_ERR_BAD_INPUT;
    switch (ax->state) {
    case MC_STATE_DISABLED: return MC_ERR_NOT_POWERED;
    case MC_STATE_ERRORSTOP: return MC_ERR_ERRORSTOP;
    case MC_STATE_STOPPING: return mc_axis_stopping_error(ax);
    case MC_STATE_HOMING: return MC_ERR_STATE;
    default: break;
    }
    if (!mc_axis_homed(ax))
        return MC_ERR_NOT_HOMED;
    if (!(fabs(fb->CyclicPosition - ax->st->s_act) <= ax->par.jump_max))
        return MC_ERR_JUMP;
    return MC_ERR_NONE;
}

void MC_BR_MoveCyclicPosition(MC_BR_MoveCyclicPosition_typ *fb)
{
    MC_Axis *ax = fb->Axis;
    if (!fb->Enable) {
        if (fb->Active && ax->motion_id == fb->motion &&
            ax->state == MC_STATE_SYNCHRONIZED_MOTION) {
            /* To rest with the stop ramp, then Standstill. Stopping (not PLCopen's: there only
             * MC_Stop stops) because this application reads Stopping as "not at rest"; a move
             * in it is refused with 1019, naming the ramp (docs/plcopen.md). */
            ax->state = MC_STATE_STOPPING;
            ax->end_ramp = 1;
            mc_axis_start_ramp(ax, ax->par.stop_decel);
        }
        fb->Busy = fb->Active = fb->CommandAborted = fb->Error = 0;
        fb->ErrorID = 0;
        return;
    }
    if (fb->Error || fb->CommandAborted)
        return;   /* until Enable falls */
    if (!fb->Active) {
        uint16_t id = cyclic_refusal(fb);
        if (id != MC_ERR_NONE) {
            fb->Error = 1;
            fb->ErrorID = id;
            return;
        }
        fb->motion = mc_axis_take_motion(ax);
        ax->state = MC_STATE_SYNCHRONIZED_MOTION;
        fb->Active = fb->Busy = 1;
    }
    if (ax->motion_id != fb->motion) {
        fb->Active = fb->Busy = 0;
        fb->CommandAborted = 1;
        return;
    }
    uint16_t id = (uint16_t)mc_axis_set_position(ax, fb->CyclicPosition);
    if (id != MC_ERR_NONE) {   /* the axis is in ErrorStop now */
        fb->Active = fb->Busy = 0;
        fb->Error = 1;
        fb->ErrorID = id;
    }
}

void MC_BR_CyclicWrite(MC_BR_CyclicWrite_typ *fb)
{
    MC_Axis *ax = fb->Axis;
    int bound = ax && ax->bound;
    if (!fb->Enable) {
        if (bound && fb->Busy)
            ax->cmd->torque_load = 0.0;
        fb->Valid = fb->Busy = fb->Error = 0;
        fb->ErrorID = 0;
        return;
    }
    if (!bound) {
        fb->Error = 1;
        fb->ErrorID = MC_ERR_AXIS_INVALID;
        return;
    }
    fb->Busy = 1;
    if (!fb->Error && !isfinite(fb->Value)) {
        fb->Error = 1;
        fb->ErrorID = MC_ERR_BAD_INPUT;
    }
    if (fb->Error || !ax->powered || ax->state == MC_STATE_ERRORSTOP) {
        ax->cmd->torque_load = 0.0;   /* never a stale or non-finite feed-forward */
        fb->Valid = 0;
        return;
    }
    ax->cmd->torque_load = fb->Value;
    fb->Valid = 1;
}
