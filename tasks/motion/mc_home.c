/* mc_home.c -- MC_Home: in Standstill, direct mode sets the drive's position counter so that
 * s_act = Position (DRIVE_CTRL_SET_HOME edge, home_mode DIRECT), the set position sent as
 * Position in the same frame so the loop sees no step; restore mode (B&R's ncRESTORE_POS, after
 * a lost reference) has the drive restore its count where the axis stands, the set position
 * left alone. Done once the drive reports homed after the bus round trip (2 cycles). */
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

/* mcHOME_DEFAULT: restore after a lost reference while the drive keeps a count to restore
 * (DRIVE_ST_REF_KEPT; 8.3's direct homing needs the robot at home, which a robot stopped by a
 * resolver fault is not), direct at the first homing and when the drive keeps no count (a
 * drive power cycle, a refused restore): the start rule (axis_start.c) then asks the home
 * position, as at the first homing. */
static int32_t home_mode(const MC_Home_typ *fb)
{
    const MC_Axis *ax = fb->Axis;
    uint32_t s = ax->st->status;
    if (fb->HomingMode != mcHOME_DEFAULT)
        return fb->HomingMode;
    return ax->referenced && !(s & DRIVE_ST_HOMED) && (s & DRIVE_ST_REF_KEPT) ? mcHOME_RESTORE_POS
                                                                            : mcHOME_DIRECT;
}

static uint16_t home_refusal(const MC_Home_typ *fb, int32_t mode)
{
    const MC_Axis *ax = fb->Axis;
    if (!ax || !ax->bound)
        return MC_ERR_AXIS_INVALID;
    if (mode != mcHOME_DIRECT && mode != mcHOME_RESTORE_POS)
        return MC_ERR_BAD_INPUT;
    if (fb->BufferMode != mcABORTING)
        return MC_ERR_BUFFER_MODE;
    if (mode == mcHOME_DIRECT && (!isfinite(fb->Position) || fb->Position < ax->par.s_min ||
                                  fb->Position > ax->par.s_max))
        return MC_ERR_BAD_INPUT;
    switch (ax->state) {
    case MC_STATE_STANDSTILL: break;
    case MC_STATE_DISABLED: return MC_ERR_NOT_POWERED;
    case MC_STATE_ERRORSTOP: return MC_ERR_ERRORSTOP;
    case MC_STATE_STOPPING: return mc_axis_stopping_error(ax);
    default: return MC_ERR_STATE;
    }
    if (mode == mcHOME_RESTORE_POS && !ax->referenced)
        return MC_ERR_NO_REFERENCE;
    return MC_ERR_NONE;
}

static void home_start(MC_Home_typ *fb, int32_t mode)
{
    MC_Axis *ax = fb->Axis;
    fb->mode = mode;
    fb->position = fb->Position;                 /* latched: later edits do not count */
    fb->motion = mc_axis_take_motion(ax);
    ax->state = MC_STATE_HOMING;
    if (mode == mcHOME_DIRECT) {
        ax->s_cmd = ax->s_last = fb->position;   /* with the counter: no step in the loop */
        ax->cmd->s_set = fb->position;
        ax->cmd->home_position = fb->position;
        ax->cmd->home_mode = DRIVE_HOME_DIRECT;
    } else {
        ax->cmd->home_mode = DRIVE_HOME_RESTORE; /* the count stays where it is: so does s_set */
    }
    ax->cmd->control |= DRIVE_CTRL_SET_HOME;
    fb->Busy = fb->Active = 1;
    fb->cycles = 0;
}

/* One cycle of a homing in progress: done, refused by the drive, or timed out. */
static void home_progress(MC_Home_typ *fb)
{
    MC_Axis *ax = fb->Axis;
    uint32_t s = ax->st->status;
    int restore = fb->mode == mcHOME_RESTORE_POS, seen = ++fb->cycles >= MC_ROUND_TRIP_CYCLES;
    if (seen && (s & DRIVE_ST_HOMED) &&
        (restore || fabs(ax->st->s_act - fb->position) <= ax->par.home_tolerance)) {
        ax->state = MC_STATE_STANDSTILL;
        ax->referenced = 1;
        ax->home_aborted = 0;
        home_finish(fb);
        fb->Done = 1;
        fb->Restored = (uint8_t)restore;
    } else if (seen && restore && (s & DRIVE_ST_HOME_REFUSED)) {
        ax->state = MC_STATE_STANDSTILL;         /* powered, holding, unhomed: no move starts */
        ax->referenced = 0;                      /* the next default homing is direct */
        home_finish(fb);
        home_refuse(fb, MC_ERR_RESTORE_REFUSED);
    } else if ((double)fb->cycles * ax->par.cycle_s > ax->par.home_timeout_s) {
        home_finish(fb);
        ax->home_aborted = 1;   /* a late report of the drive homes nothing */
        mc_axis_error(ax, MC_ERR_HOME_TIMEOUT, DRIVE_ERR_NONE);
        home_refuse(fb, MC_ERR_HOME_TIMEOUT);
    }
}

void MC_Home(MC_Home_typ *fb)
{
    int rising = fb->Execute && !fb->execute_old;
    fb->execute_old = fb->Execute;
    if (!fb->Execute && !fb->Busy) {   /* shown until Execute falls, or for one call */
        fb->Done = fb->Error = fb->CommandAborted = fb->Restored = 0;
        fb->ErrorID = 0;
    }
    if (rising && !fb->Busy) {
        fb->Done = fb->Error = fb->CommandAborted = fb->Restored = 0;
        fb->ErrorID = 0;
        int32_t mode = fb->Axis && fb->Axis->bound ? home_mode(fb) : fb->HomingMode;
        uint16_t id = home_refusal(fb, mode);
        if (id != MC_ERR_NONE) {
            home_refuse(fb, id);
            return;
        }
        home_start(fb, mode);
        return;
    }
    if (!fb->Busy)
        return;
    MC_Axis *ax = fb->Axis;
    if (ax->motion_id != fb->motion || ax->state != MC_STATE_HOMING) {
        home_finish(fb);
        fb->CommandAborted = 1;
        ax->home_aborted = 1;   /* the drive may have set its counter: not homed by us */
        return;
    }
    home_progress(fb);
}
