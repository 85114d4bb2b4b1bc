/* mc_axis.c -- the axis reference: binding, the PLCopen state diagram's transitions that
 * the drive causes (fault, lost enable, closed brake -> ErrorStop; enabled -> Standstill),
 * the enable handshake, the set position (following the actual one while off, checked
 * steps) and stop ramps. */
#include "tasks/motion/mc_axis.h"

#include <math.h>
#include <string.h>

static const char *const state_names[MC_STATE_COUNT] = {
    "Disabled", "Standstill", "Homing", "DiscreteMotion", "ContinuousMotion",
    "SynchronizedMotion", "Stopping", "ErrorStop"};

const char *mc_state_name(MC_AxisState s)
{
    return (s >= 0 && s < MC_STATE_COUNT) ? state_names[s] : "invalid";
}

static int params_ok(const MC_AxisParams *p)
{
    return p && isfinite(p->cycle_s) && p->cycle_s > 0 && isfinite(p->home_position) &&
           isfinite(p->home_tolerance) && p->home_tolerance >= 0 && !isnan(p->s_min) &&
           !isnan(p->s_max) && p->s_min < p->s_max && isfinite(p->speed_max) &&
           p->speed_max > 0 && isfinite(p->jump_max) && p->jump_max >= 0 &&
           isfinite(p->stop_decel) && p->stop_decel > 0 && isfinite(p->power_timeout_s) &&
           p->power_timeout_s > 0 && isfinite(p->home_timeout_s) && p->home_timeout_s > 0;
}

int mc_axis_bind(MC_Axis *ax, DriveCommand *cmd, const DriveStatus *st,
                 const DriveStatus *brake_master, const MC_AxisParams *par)
{
    if (!ax)
        return MC_ERR_AXIS_INVALID;
    memset(ax, 0, sizeof *ax);
    if (!cmd || !st)
        return MC_ERR_AXIS_INVALID;
    if (!params_ok(par))
        return MC_ERR_BAD_INPUT;
    ax->cmd = cmd;
    ax->st = st;
    ax->brake_master = brake_master;
    ax->par = *par;
    ax->bound = 1;
    ax->state = MC_STATE_DISABLED;
    ax->s_cmd = ax->s_last = isfinite(st->s_act) ? st->s_act : 0.0;
    cmd->control = 0;
    /* A drive still on from an earlier PLC run now gets ENABLE low: it is switching off. */
    ax->off_pending = (st->status & DRIVE_ST_ENABLED) != 0;
    cmd->mode = DRIVE_MODE_POSITION;
    cmd->s_set = ax->s_cmd;
    cmd->torque_load = 0.0;
    cmd->home_position = par->home_position;
    /* The parameter channel continues after the drive's last answer: a restarted PLC's first
     * request is new to a drive that kept running. */
    ax->par_seq = st->par_ack;
    cmd->par_seq = st->par_ack;
    cmd->par_id = DRIVE_PAR_NONE;
    cmd->par_value = 0.0;
    return 0;
}

/* dst = a + ": " + b (b may be NULL), truncated: no stdio in cyclic code. */
static void text_join(char *dst, const char *a, const char *b)
{
    size_t n = 0;
    for (; *a && n + 1 < MC_TEXT_MAX; a++)
        dst[n++] = *a;
    if (b) {
        for (const char *sep = ": "; *sep && n + 1 < MC_TEXT_MAX; sep++)
            dst[n++] = *sep;
        for (; *b && n + 1 < MC_TEXT_MAX; b++)
            dst[n++] = *b;
    }
    dst[n] = '\0';
}

/* ENABLE low. A drive that had it may be on (or switching on: its status of that is not
 * back yet); with its brake open it holds until the brake has closed (brake_delay), then
 * switches off. Until a status at least a round trip younger reports it off, the statuses
 * may still show it enabled with the brake open from before: a new ENABLE waits for that
 * report, so neither the drive's switch-off nor an old status is taken for the new
 * switch-on (soak finding 10: an ENABLE that arrived just after the switch-off ended, while
 * the PLC saw "enabled, brake open" of the moment before, was an ErrorStop 1102). */
static void drive_off(MC_Axis *ax)
{
    if (ax->cmd->control & DRIVE_CTRL_ENABLE) {
        ax->off_pending = 1;
        ax->off_cycles = 0;
    }
    ax->power = 0;
    ax->powered = 0;
    ax->ramp_decel = 0.0;
    ax->cmd->control &= ~(DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE);
}

void mc_axis_error(MC_Axis *ax, uint16_t id, int32_t drive_error)
{
    if (ax->state == MC_STATE_ERRORSTOP)
        return;   /* the first error is the cause: kept until MC_Reset */
    ax->state = MC_STATE_ERRORSTOP;
    ax->error_id = id;
    ax->drive_error = drive_error;
    text_join(ax->error_text, mc_error_text(id),
              id == MC_ERR_DRIVE_FAULT ? mc_drive_error_text(drive_error) : NULL);
    ax->motion_id++;   /* every motion block is aborted */
    ax->stop_hold = 0;
    ax->end_ramp = 0;
    if (ax->power)
        mc_axis_start_ramp(ax, ax->par.stop_decel);
}

int mc_axis_set_position(MC_Axis *ax, double s)
{
    uint16_t id = MC_ERR_NONE;
    if (!isfinite(s))
        id = MC_ERR_BAD_INPUT;
    else if (s < ax->par.s_min || s > ax->par.s_max)
        id = MC_ERR_LIMIT;
    else if (fabs(s - ax->s_cmd) > ax->par.speed_max * ax->par.cycle_s * (1.0 + 1e-9))
        id = MC_ERR_SET_STEP;
    if (id != MC_ERR_NONE) {
        mc_axis_error(ax, id, DRIVE_ERR_NONE);
        return id;
    }
    ax->s_cmd = s;
    ax->cmd->s_set = s;
    return 0;
}

/* ENABLE, and BRAKE_RELEASE if the brake master's brake is open; nothing while off is pending. */
static void command_enable(MC_Axis *ax)
{
    if (ax->off_pending)
        return;
    ax->cmd->control |= DRIVE_CTRL_ENABLE;
    if (mc_axis_brake_permitted(ax))
        ax->cmd->control |= DRIVE_CTRL_BRAKE_RELEASE;
    else
        ax->cmd->control &= ~DRIVE_CTRL_BRAKE_RELEASE;
}

void mc_axis_power_on(MC_Axis *ax)
{
    ax->power = 1;
    command_enable(ax);
}

void mc_axis_power_off(MC_Axis *ax)
{
    drive_off(ax);
    ax->motion_id++;
    ax->stop_hold = 0;
    ax->end_ramp = 0;
    ax->cmd->control &= ~(DRIVE_CTRL_SET_HOME | DRIVE_CTRL_FAULT_RESET);
    ax->cmd->torque_load = 0.0;
    if (ax->state != MC_STATE_ERRORSTOP)
        ax->state = MC_STATE_DISABLED;
}

static void ramp_step(MC_Axis *ax);

void mc_axis_start_ramp(MC_Axis *ax, double decel)
{
    ax->ramp_decel = decel;
    if (ax->powered)
        ramp_step(ax);   /* this cycle already: the cycle a stop starts in is not at rest */
}

int mc_axis_brake_permitted(const MC_Axis *ax)
{
    return !ax->brake_master || (ax->brake_master->status & DRIVE_ST_BRAKE_OPEN);
}

int mc_axis_stopping(const MC_Axis *ax)
{
    return ax->bound && (ax->ramp_decel > 0.0 || ax->off_pending ||
                         (!(ax->cmd->control & DRIVE_CTRL_ENABLE) &&
                          (ax->st->status & DRIVE_ST_BRAKE_OPEN)));
}

uint32_t mc_axis_take_motion(MC_Axis *ax)
{
    ax->stop_hold = 0;
    ax->end_ramp = 0;
    return ++ax->motion_id;
}

/* One cycle of the stop ramp: the set speed falls by decel * T towards 0. */
static void ramp_step(MC_Axis *ax)
{
    double T = ax->par.cycle_s, dv = ax->ramp_decel * T, v = ax->v_cmd;
    v = fabs(v) <= dv ? 0.0 : v - copysign(dv, v);
    double s = ax->s_cmd + v * T;
    if (s < ax->par.s_min || s > ax->par.s_max) {   /* never ramp through a limit */
        s = s < ax->par.s_min ? ax->par.s_min : ax->par.s_max;
        v = 0.0;
    }
    ax->s_cmd = s;
    ax->cmd->s_set = s;
    if (v == 0.0) {
        ax->ramp_decel = 0.0;
        if (ax->state == MC_STATE_STOPPING && !ax->stop_hold) {
            ax->state = MC_STATE_STANDSTILL;
            ax->end_ramp = 0;
        }
    }
}

void mc_axis_update(MC_Axis *ax)
{
    if (!ax || !ax->bound)
        return;
    const DriveStatus *st = ax->st;
    ax->v_cmd = (ax->s_cmd - ax->s_last) / ax->par.cycle_s;
    ax->s_last = ax->s_cmd;

    if (st->status & DRIVE_ST_HOMED)
        ax->referenced = 1;
    if (ax->off_pending && ++ax->off_cycles >= MC_ROUND_TRIP_CYCLES &&
        !(st->status & DRIVE_ST_ENABLED))
        ax->off_pending = 0;
    if (st->status & DRIVE_ST_FAULT) {
        mc_axis_error(ax, MC_ERR_DRIVE_FAULT, st->error_id);
        drive_off(ax);
    } else if (ax->powered && !(st->status & DRIVE_ST_ENABLED)) {
        mc_axis_error(ax, MC_ERR_DRIVE_DISABLED, DRIVE_ERR_NONE);
        drive_off(ax);
    } else if (ax->powered && ax->brake_master &&
               !(ax->brake_master->status & DRIVE_ST_BRAKE_OPEN)) {
        mc_axis_error(ax, MC_ERR_BRAKE, DRIVE_ERR_NONE);
        drive_off(ax);
    }

    if (ax->power) {
        command_enable(ax);
        if (!ax->powered && !ax->off_pending && (st->status & DRIVE_ST_ENABLED) &&
            (st->status & DRIVE_ST_BRAKE_OPEN)) {
            ax->powered = 1;
            if (ax->state == MC_STATE_DISABLED)
                ax->state = MC_STATE_STANDSTILL;
        }
    }
    /* Until the drive holds the axis, the set position is where the motor is: enabling
     * (and MC_Reset + MC_Power after an error) then starts without a jump. */
    if (!ax->powered && isfinite(st->s_act)) {
        ax->s_cmd = ax->s_last = st->s_act;
        ax->v_cmd = 0.0;
        ax->cmd->s_set = st->s_act;
        if (!ax->power)
            ax->cmd->torque_load = 0.0;
    }
    if (ax->powered && ax->ramp_decel > 0.0)
        ramp_step(ax);
}
