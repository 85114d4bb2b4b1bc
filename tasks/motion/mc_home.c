/* mc_home.c -- MC_Home, direct mode: in Standstill, the drive's position counter is set so
 * that s_act = Position (DRIVE_CTRL_SET_HOME edge). The set position is sent as Position in
 * the same frame, so the drive's loop sees no step; Done once the drive reports homed at
 * Position after the bus round trip (2 cycles). */
#include "tasks/motion/mc_blocks.h"

#include <math.h>

static void home_finish(MC_Home_typ *fb)
{
    if (fb->Axis && fb->Axis->bound)
        fb->Axis->cmd->control &= ~DRIVE_CTRL_SET_HOME;
    fb->Busy = fb->Active = 0;
}

static void home_refuse(MC_Home_typ *fb, uint16_t id)
{
    fb->Error = 1;
    fb->ErrorID = id;
}

static uint16_t home_refusal(const MC_Home_typ *fb)
{
    const MC_Axis *ax = fb->Axis;
    if (!ax || !ax->bound)
        return MC_ERR_AXIS_INVALID;
    if (fb->HomingMode != mcHOME_DIRECT || !isfinite(fb->Position) ||
        fb->Position < ax->par.s_min || fb->Position > ax->par.s_max)
        return MC_ERR_BAD_INPUT;
    switch (ax->state) {
    case MC_STATE_STANDSTILL: return MC_ERR_NONE;
    case MC_STATE_DISABLED: return MC_ERR_NOT_POWERED;
    case MC_STATE_ERRORSTOP: return MC_ERR_ERRORSTOP;
    case MC_STATE_STOPPING: return MC_ERR_STOPPING;
    default: return MC_ERR_STATE;
    }
}

void MC_Home(MC_Home_typ *fb)
{
    int rising = fb->Execute && !fb->execute_old;
    fb->execute_old = fb->Execute;
    if (!fb->Execute && !fb->Busy) {   /* shown until Execute falls, or for one call */
        fb->Done = fb->Error = fb->CommandAborted = 0;
        fb->ErrorID = 0;
    }
    if (rising && !fb->Busy) {
        fb->Done = fb->Error = fb->CommandAborted = 0;
        fb->ErrorID = 0;
        uint16_t id = home_refusal(fb);
        if (id != MC_ERR_NONE) {
            home_refuse(fb, id);
            return;
        }
        MC_Axis *ax = fb->Axis;
        fb->motion = mc_axis_take_motion(ax);
        ax->state = MC_STATE_HOMING;
        ax->s_cmd = ax->s_last = fb->Position;   /* with the counter: no step in the loop */
        ax->cmd->s_set = fb->Position;
        ax->cmd->home_position = fb->Position;
        ax->cmd->control |= DRIVE_CTRL_SET_HOME;
        fb->Busy = fb->Active = 1;
        fb->cycles = 0;
        return;
    }
    if (!fb->Busy)
        return;
    MC_Axis *ax = fb->Axis;
    if (ax->motion_id != fb->motion || ax->state != MC_STATE_HOMING) {
        home_finish(fb);
        fb->CommandAborted = 1;
        return;
    }
    fb->cycles++;
    if (fb->cycles >= MC_ROUND_TRIP_CYCLES && (ax->st->status & DRIVE_ST_HOMED) &&
        fabs(ax->st->s_act - fb->Position) <= ax->par.home_tolerance) {
        ax->state = MC_STATE_STANDSTILL;
        home_finish(fb);
        fb->Done = 1;
    } else if ((double)fb->cycles * ax->par.cycle_s > ax->par.home_timeout_s) {
        home_finish(fb);
        mc_axis_error(ax, MC_ERR_HOME_TIMEOUT, DRIVE_ERR_NONE);
        fb->Error = 1;
        fb->ErrorID = MC_ERR_HOME_TIMEOUT;
    }
}
