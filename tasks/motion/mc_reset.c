/* mc_reset.c -- MC_Reset: leaves ErrorStop once the axis is at rest (Busy while the ErrorStop
 * ramp runs) and the drive's fault is gone (a FAULT_RESET edge is sent while the drive reports
 * one), to Standstill if the drive is still on, else Disabled. The set position restarts from
 * the actual position, so nothing leaps towards a stale set value. Outside ErrorStop it is
 * Done at once. */
#include "tasks/motion/mc_blocks.h"

#include <math.h>

static void reset_finish(MC_Reset_typ *fb)
{
    fb->Axis->cmd->control &= ~DRIVE_CTRL_FAULT_RESET;
    fb->Busy = 0;
}

void MC_Reset(MC_Reset_typ *fb)
{
    int rising = fb->Execute && !fb->execute_old;
    fb->execute_old = fb->Execute;
    MC_Axis *ax = fb->Axis;
    if (!fb->Execute && !fb->Busy) {
        fb->Done = fb->Error = 0;
        fb->ErrorID = 0;
    }
    if (rising && !fb->Busy) {
        fb->Done = fb->Error = 0;
        fb->ErrorID = 0;
        if (!ax || !ax->bound) {
            fb->Error = 1;
            fb->ErrorID = MC_ERR_AXIS_INVALID;
            return;
        }
        if (ax->state != MC_STATE_ERRORSTOP) {
            fb->Done = 1;   /* nothing to reset */
            return;
        }
        fb->Busy = 1;
        fb->cycles = 0;
    }
    if (!fb->Busy)
        return;
    /* The ErrorStop ramp (an axis error with the drive on) first: PLCopen resets at rest. It
     * ends within |v| / stop_decel, so the wait is bounded (a ramp runs only while the drive
     * holds the axis: switched off, it has none); the fault time-out starts after. */
    if (ax->ramp_decel > 0.0 && ax->powered)
        return;
    const DriveStatus *st = ax->st;
    if (st->status & DRIVE_ST_FAULT) {
        /* the edge: low for one cycle, then high until the drive reports the fault gone */
        if (fb->cycles == 0)
            ax->cmd->control &= ~DRIVE_CTRL_FAULT_RESET;
        else
            ax->cmd->control |= DRIVE_CTRL_FAULT_RESET;
    }
    fb->cycles++;
    if (!(st->status & DRIVE_ST_FAULT) && ax->ramp_decel == 0.0 && fb->cycles > 2) {
        ax->error_id = MC_ERR_NONE;
        ax->drive_error = DRIVE_ERR_NONE;
        ax->error_text[0] = '\0';
        ax->state = ax->powered ? MC_STATE_STANDSTILL : MC_STATE_DISABLED;
        if (isfinite(st->s_act)) {   /* restart from where the motor is */
            ax->s_cmd = ax->s_last = st->s_act;
            ax->v_cmd = 0.0;
            ax->cmd->s_set = st->s_act;
        }
        reset_finish(fb);
        fb->Done = 1;
    } else if ((double)fb->cycles * ax->par.cycle_s > ax->par.power_timeout_s) {
        reset_finish(fb);
        fb->Error = 1;
        fb->ErrorID = MC_ERR_RESET_FAILED;
    }
}
