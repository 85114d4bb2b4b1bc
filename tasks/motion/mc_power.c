/* mc_power.c -- MC_Power: the drive's controller on while Enable is high. Refused in
 * ErrorStop and on a drive that is not ready; Status once the drive reports enabled with
 * the brake open; a drive that drops out while enabled is an Error until Enable falls. */
#include "tasks/motion/mc_blocks.h"

static void power_error(MC_Power_typ *fb, uint16_t id)
{
    fb->Error = 1;
    fb->ErrorID = id;
    fb->Status = 0;
    fb->Busy = 0;
}

void MC_Power(MC_Power_typ *fb)
{
    MC_Axis *ax = fb->Axis;
    int rising = fb->Enable && !fb->enable_old;
    fb->enable_old = fb->Enable;
    if (!fb->Enable) {
        if (ax && ax->bound && ax->power)
            mc_axis_power_off(ax);
        fb->Status = fb->Busy = fb->Error = 0;
        fb->ErrorID = 0;
        return;
    }
    if (!ax || !ax->bound) {
        power_error(fb, MC_ERR_AXIS_INVALID);
        return;
    }
    if (fb->Error)
        return;   /* until Enable falls: a new attempt is a new rising edge */
    if (rising) {
        if (ax->state == MC_STATE_ERRORSTOP) {
            power_error(fb, MC_ERR_ERRORSTOP);
            return;
        }
        if (!(ax->st->status & DRIVE_ST_READY) || (ax->st->status & DRIVE_ST_FAULT)) {
            power_error(fb, MC_ERR_DRIVE_NOT_READY);
            return;
        }
        mc_axis_power_on(ax);   /* after a switch-off still pending: once it has ended */
        fb->cycles = 0;
    }
    if (!ax->power) {   /* switched off under us: a drive fault, a lost enable or brake */
        power_error(fb, ax->error_id ? ax->error_id : MC_ERR_DRIVE_DISABLED);
        return;
    }
    fb->Status = (uint8_t)ax->powered;
    fb->Busy = (uint8_t)!ax->powered;
    if (!ax->powered && (double)++fb->cycles * ax->par.cycle_s > ax->par.power_timeout_s) {
        mc_axis_power_off(ax);
        power_error(fb, MC_ERR_POWER_TIMEOUT);
    }
}
