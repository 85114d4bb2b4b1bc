/* acopos_drive.c -- one simulated ACOPOS drive: the cascade of thesis Figures 6.1-6.4 run sample
 * by sample (position 400 us, speed 200 us, current 50 us), its limits and monitoring, the
 * resolver, the brake and the switch-on / fault state machine (acopos_drive.h says what and why).
 * Bounded work per sample, no heap, no I/O. */
#include <math.h>
#include <string.h>
#include "twin/acopos_drive.h"

#define TS_CURRENT (ACOPOS_CURRENT_SAMPLE_NS * 1e-9)
#define TS_SPEED (ACOPOS_SPEED_SAMPLE_NS * 1e-9)
#define TS_POSITION (ACOPOS_POSITION_SAMPLE_NS * 1e-9)
#define TWO_PI 6.283185307179586

static double clampd(double x, double lim, int *clipped)
{
    if (x > lim) {
        *clipped = 1;
        return lim;
    }
    if (x < -lim) {
        *clipped = 1;
        return -lim;
    }
    return x;
}

void acopos_init(AcoposDrive *d, const AcoposParams *p)
{
    double i_torque;
    memset(d, 0, sizeof *d);
    d->p = *p;
    /* p is meant to have passed drive_params_validate; a torque constant that is not > 0
     * still gives no current rather than a NaN. */
    d->kt_inv = p->torque_constant > 0 ? 1.0 / p->torque_constant : 0;
    i_torque = p->torque_max * d->kt_inv;
    d->i_lim = i_torque < p->current_max ? i_torque : p->current_max;
    if (!(d->i_lim > 0))
        d->i_lim = 0;
    /* Exact discretisation of the lag with i_ref held over the sample. */
    d->i_coeff = p->current_tau > 0 ? 1.0 - exp(-TS_CURRENT / p->current_tau) : 1.0;
    d->v_coeff = 1.0 - exp(-TS_SPEED / ACOPOS_SPEED_FILTER_TAU);
    d->quantum = p->resolver_counts >= 1 ? TWO_PI / p->resolver_counts : 0;
    d->brake_samples = (uint32_t)ceil(p->brake_delay / TS_CURRENT - 1e-9);
    d->fault = DRIVE_ERR_NONE;
}

/* x wrapped to [-pi, pi): the shorter way round between two single-turn angles. */
static double wrap_turn(double x)
{
    return x - TWO_PI * floor((x + 0.5 * TWO_PI) / TWO_PI);
}

/* An encoder fault: the count is no longer trusted. If it was homed, the last valid count
 * (ref_s, ref_counted) is what a restore starts from, and the motion is watched from now. */
static void lose_reference(AcoposDrive *d)
{
    if (d->homed && !d->ref_lost) {
        d->ref_lost = 1;
        d->lost_moved = 0;
    }
    d->homed = 0;
}

static void latch_fault(AcoposDrive *d, int e)
{
    if (!d->fault)
        d->fault = e;
    d->enabled = 0;
    d->switching_off = 0;
    d->enable_blocked = 1;
    d->i_ctrl = d->i_feed = d->i_act = 0;
    if (d->qs_active) { /* the fault ends the quick stop: the brake closes as after any fault */
        d->qs_active = 0;
        d->qs_done = 1;
    }
    if (e == DRIVE_ERR_ENCODER)
        lose_reference(d);
}

void acopos_fault(AcoposDrive *d, DriveError e)
{
    if (e == DRIVE_ERR_NONE)
        return;
    latch_fault(d, (int)e);
    d->cause_samples = ACOPOS_POSITION_DIV;
}

/* The resolver: a counter of quantum steps (floor, as an incremental count) plus the homing offset. */
static double resolver(const AcoposDrive *d, double theta)
{
    if (d->quantum <= 0)
        return theta + d->offset;
    return floor(theta / d->quantum) * d->quantum + d->offset;
}

/* The quantised angle the resolver reads (floor, as an incremental count); its value mod 2 pi
 * is all the resolver itself knows, the turns are the drive's count. */
static double resolver_angle(const AcoposDrive *d, double theta)
{
    return d->quantum <= 0 ? theta : floor(theta / d->quantum) * d->quantum;
}

/* The watch of a lost reference, once per valid reading (counted: its angle): each reading's
 * step from the one before, taken the shorter way round; an outage's motion estimated from the
 * speeds read before and after it (the step of the reading after its first one). */
static void watch_motion(AcoposDrive *d, double counted)
{
    double step = wrap_turn(counted - d->counted_prev);
    if (d->outage > 0) { /* the first reading after an outage: the next one gives its speed */
        d->outage_samples = d->outage + 1;
        d->outage = 0;
        d->outage_closing = 1;
    } else if (d->outage_closing) {
        double v1 = step / TS_CURRENT, t_out = d->outage_samples * TS_CURRENT;
        if (d->ref_lost)
            d->lost_moved += 0.5 * (d->outage_v0 + v1) * t_out + step;
        d->outage_closing = 0;
    } else if (d->ref_lost) {
        d->lost_moved += step;
    }
    d->step_prev = step;
    d->counted_prev = counted;
}

/* A sample without a valid reading: the outage grows (one that begins right after the first
 * reading of the last one continues it: that reading's speed is not known). */
static void watch_outage(AcoposDrive *d)
{
    if (!d->measured)
        return;
    if (d->outage == 0) {
        if (d->outage_closing) {
            d->outage = d->outage_samples;
            d->outage_closing = 0;
        } else {
            d->outage_v0 = d->step_prev / TS_CURRENT;
        }
    }
    d->outage++;
}

/* One valid reading: s_act. Homed, the count; the reference lost, the position within half a
 * turn of the last valid count (a single-turn angle tells no more). */
static double read_resolver(AcoposDrive *d, double theta)
{
    double counted = resolver_angle(d, theta), s;
    if (d->measured)
        watch_motion(d, counted);
    else
        d->counted_prev = counted;
    if (d->ref_lost)
        return d->ref_s + wrap_turn(counted - d->ref_counted);
    s = resolver(d, theta);
    if (d->homed) {
        d->ref_s = s;
        d->ref_counted = counted;
    }
    return s;
}

static void set_home(AcoposDrive *d, double theta, double home)
{
    double counted = resolver(d, theta) - d->offset;
    /* the jump from what was shown: with the reference lost that may be a turn off the count */
    double shift = home - (d->ref_lost ? d->s_act : counted + d->offset);
    d->offset = home - counted;
    d->s_speed_prev += shift; /* the speed difference does not see the jump */
    d->s_act = counted + d->offset;
    d->homed = 1;
    d->ref_valid = 1;
    d->ref_lost = 0;
    d->home_refused = 0;
    d->ref_s = d->s_act;
    d->ref_counted = resolver_angle(d, theta);
}

/* Restore position (DRIVE_HOME_RESTORE): the position shown since the reference was lost
 * becomes the count again, if there is a valid count of this power-on and the motor turned
 * less than ACOPOS_RESTORE_MOVED_MAX meanwhile; else refused, and the valid count dropped.
 * s_act does not change: the loops see no step. */
static void restore_position(AcoposDrive *d)
{
    if (d->homed) { /* nothing lost: the count stands */
        d->home_refused = 0;
        return;
    }
    if (!d->ref_valid || d->outage_closing || !(fabs(d->lost_moved) < ACOPOS_RESTORE_MOVED_MAX)) {
        d->home_refused = 1;
        d->ref_valid = 0;
        return;
    }
    d->offset = d->s_act - d->counted_prev; /* the count goes on from here */
    d->ref_lost = 0;
    d->homed = 1;
    d->home_refused = 0;
}

static void switch_on(AcoposDrive *d, const DriveCommand *cmd)
{
    d->enabled = 1;
    d->switching_off = 0;
    d->s_set = d->s_set_prev = isfinite(cmd->s_set) ? cmd->s_set : d->s_act;
    d->v_feed = d->a_feed = d->v_ff = d->v_ff_f = d->v_pos = 0;
    d->pos_int = d->speed_int = 0;
    d->i_ctrl = d->i_feed = 0;
    d->v_set = 0;
}

/* The quick stop's ramp starts where the axis is, at the speed it has: the PLC's last set values
 * are stale (they stopped coming), its torque_load was for another acceleration. */
static void quick_stop_begin(AcoposDrive *d)
{
    d->qs_active = 1;
    d->switching_off = 0;
    d->qs_speed = d->v_act;
    /* The ramp's first position sample adds qs_speed T to s_set: start it one sample back, so
     * the set position of that sample is where the axis is (no lead, no torque step). */
    d->s_set = d->s_set_prev = d->s_act - d->qs_speed * TS_POSITION;
    d->v_feed = d->v_ff = d->v_ff_f = d->v_act; /* no acceleration spike at the ramp's first sample */
    d->torque_load = 0;
}

/* The controller went off at the end of a quick stop: a new switch-on needs QUICKSTOP low and an
 * ENABLE edge. */
static void quick_stop_end(AcoposDrive *d)
{
    d->qs_active = 0;
    d->qs_done = 1;
    d->enable_blocked = 1;
}

/* One position sample of the ramp: the set speed towards 0 by quickstop_decel (0 or less: at once),
 * the set position integrated; at standstill the brake closes and the controller goes off. */
static double quick_stop_ramp(AcoposDrive *d)
{
    double dv = d->p.quickstop_decel > 0 ? d->p.quickstop_decel * TS_POSITION : INFINITY;
    if (d->qs_speed == 0) {
        if (d->brake_open)
            d->switching_off = 1; /* hold here until the brake has closed, then off (brake()) */
        else {
            d->enabled = 0;
            d->i_ctrl = d->i_feed = 0;
            quick_stop_end(d);
        }
        return d->s_set;
    }
    if (fabs(d->qs_speed) <= dv)
        d->qs_speed = 0;
    else
        d->qs_speed -= d->qs_speed > 0 ? dv : -dv;
    return d->s_set + d->qs_speed * TS_POSITION;
}

/* The parameters the channel knows, with the drive table's ranges for those it may write
 * (drive_params.c: ff_torque_neg is added while v_feed < 0, so it is <= 0); *writable 0: read
 * only (the quick-stop deceleration: the drive table's, the PLC reads it for its stop rule). */
static double *par_field(AcoposDrive *d, int32_t id, double *lo, double *hi, int *writable)
{
    *writable = 1;
    switch (id) {
    case DRIVE_PAR_FF_KV_TORQUE: *lo = 0, *hi = 1; return &d->p.ff_kv_torque;
    case DRIVE_PAR_FF_INERTIA: *lo = 0, *hi = 1; return &d->p.ff_inertia;
    case DRIVE_PAR_FF_TORQUE_POS: *lo = 0, *hi = 100; return &d->p.ff_torque_pos;
    case DRIVE_PAR_FF_TORQUE_NEG: *lo = -100, *hi = 0; return &d->p.ff_torque_neg;
    case DRIVE_PAR_QUICKSTOP_DECEL: *writable = 0; return &d->p.quickstop_decel;
    default: return NULL;
    }
}

/* One request of the parameter channel, answered at once: a refused value leaves the old one;
 * a read (DRIVE_PAR_READ) reports the value in force. */
static void parameter_channel(AcoposDrive *d, const DriveCommand *cmd)
{
    double lo = 0, hi = 0, *f;
    int writable;
    if (cmd->par_seq == 0 || cmd->par_seq == d->par_seq)
        return;
    d->par_seq = cmd->par_seq;
    f = par_field(d, cmd->par_id & ~DRIVE_PAR_READ, &lo, &hi, &writable);
    if (!f) {
        d->par_result = DRIVE_PAR_UNKNOWN_ID;
        d->par_value = 0;
        return;
    }
    if (cmd->par_id & DRIVE_PAR_READ) {
        d->par_result = DRIVE_PAR_OK;
    } else if (!writable) {
        d->par_result = DRIVE_PAR_READ_ONLY;
    } else if (isfinite(cmd->par_value) && cmd->par_value >= lo && cmd->par_value <= hi) {
        *f = cmd->par_value;
        d->par_result = DRIVE_PAR_OK;
    } else {
        d->par_result = DRIVE_PAR_OUT_OF_RANGE;
    }
    d->par_value = *f;
}

/* ENABLE, FAULT_RESET, SET_HOME, QUICKSTOP and the switch-off sequence, once per sample. */
static void state_machine(AcoposDrive *d, const DriveCommand *cmd, double theta)
{
    uint32_t rise = cmd->control & ~d->control_prev;
    int enable = (cmd->control & DRIVE_CTRL_ENABLE) != 0;
    int quickstop = (cmd->control & DRIVE_CTRL_QUICKSTOP) != 0;

    if ((rise & DRIVE_CTRL_FAULT_RESET) && d->fault && d->cause_samples == 0 && !d->input_bad &&
        fabs(d->v_act) <= d->p.speed_max)
        d->fault = DRIVE_ERR_NONE;
    if ((rise & DRIVE_CTRL_SET_HOME) && !d->input_bad && cmd->home_mode == DRIVE_HOME_RESTORE) {
        restore_position(d);
    } else if ((rise & DRIVE_CTRL_SET_HOME) && !d->input_bad) {
        double before = d->s_act;
        set_home(d, theta, cmd->home_position);
        if (d->enabled) { /* the loops' memories move with the counter */
            d->s_set_prev = isfinite(cmd->s_set) ? cmd->s_set : d->s_set_prev + (d->s_act - before);
            d->s_set = d->s_set_prev;
        }
    }
    if (!enable) {
        d->enable_blocked = 0;
        if (!quickstop)
            d->qs_done = 0; /* QUICKSTOP low and ENABLE seen low: a new switch-on may follow */
    }
    if (quickstop && d->enabled && !d->fault && !d->qs_active)
        quick_stop_begin(d);
    if (d->qs_active) {
        /* a quick stop runs to its end whatever ENABLE does (it is the safe reaction) */
    } else if (enable && !d->fault && !d->enable_blocked && !quickstop && !d->qs_done) {
        if (!d->enabled)
            switch_on(d, cmd);
        else if (d->switching_off) {
            d->switching_off = 0;
            d->s_set_prev = isfinite(cmd->s_set) ? cmd->s_set : d->s_set;
        }
    } else if (d->enabled && !d->fault) {
        if (d->brake_open)
            d->switching_off = 1; /* hold until the brake has closed */
        else {
            d->enabled = 0;
            d->switching_off = 0;
        }
    }
    d->control_prev = cmd->control;
}

/* The brake follows its command brake_delay later; a change of mind restarts the count. */
static void brake(AcoposDrive *d, const DriveCommand *cmd)
{
    int want_open = d->enabled && !d->switching_off && (cmd->control & DRIVE_CTRL_BRAKE_RELEASE);
    if (want_open == d->brake_open) {
        d->brake_count = 0;
        return;
    }
    if (++d->brake_count >= d->brake_samples) {
        d->brake_open = want_open;
        d->brake_count = 0;
        if (!d->brake_open && d->switching_off) { /* closed: now the controller may go off */
            d->enabled = 0;
            d->switching_off = 0;
            d->i_ctrl = d->i_feed = 0;
            if (d->qs_active)
                quick_stop_end(d);
        }
    }
}

/* Position controller and feed-forward of Figs. 6.2 and 6.4, every 400 us. */
static void position_loop(AcoposDrive *d, const DriveCommand *cmd)
{
    const AcoposParams *p = &d->p;
    double s_set = d->s_set, v_feed, e;

    if (d->qs_active && !d->switching_off)
        s_set = quick_stop_ramp(d); /* the drive's own set values, the PLC's ignored */
    else if (!d->switching_off && !d->qs_active && isfinite(cmd->s_set))
        s_set = cmd->s_set; /* switching off, or a bad value: hold the last set position */
    if (isfinite(cmd->torque_load) && !d->switching_off && !d->qs_active)
        d->torque_load = cmd->torque_load;
    if (!d->enabled)
        return; /* the quick stop ended with the brake already closed */
    v_feed = (s_set - d->s_set_prev) / TS_POSITION;
    d->a_feed = (v_feed - d->v_feed) / TS_POSITION;
    d->v_feed = v_feed;
    if (d->switching_off) /* holding: no set speed, and no prediction from its stop */
        d->v_feed = d->a_feed = v_feed = 0;
    d->s_set_prev = d->s_set = s_set;

    e = s_set - d->s_act;
    d->lag_error = e;
    if (fabs(e) > p->lag_limit) {
        latch_fault(d, DRIVE_ERR_LAG);
        return;
    }
    if (p->pos_tn > 0 && !(d->clamp_mask & 0xFEu)) /* no wind-up while the set speed is clamped */
        d->pos_int += e * TS_POSITION / p->pos_tn;
    d->v_pos = p->pos_kv * (e + d->pos_int);
    /* The speed feed-forward as of the instant the measured speed describes (half a speed sample
     * ago): v_feed is the mean speed over the last position sample, half of it ago. */
    d->v_ff = v_feed + d->a_feed * 0.5 * (TS_POSITION - TS_SPEED);

    d->torque_feed = d->torque_load + p->ff_kv_torque * v_feed + p->ff_inertia * d->a_feed +
                     (v_feed > 0 ? p->ff_torque_pos : v_feed < 0 ? p->ff_torque_neg : 0.0);
    d->i_feed = d->torque_feed * d->kt_inv;
}

/* Speed measurement (always) and the PI speed controller of Fig. 6.3, every 200 us. */
static void speed_loop(AcoposDrive *d, int control)
{
    const AcoposParams *p = &d->p;
    double v_raw = (d->s_act - d->s_speed_prev) / TS_SPEED, e, i;
    int clamped = 0;
    d->s_speed_prev = d->s_act;
    d->v_act += d->v_coeff * (v_raw - d->v_act);
    if (fabs(d->v_act) > ACOPOS_OVERSPEED_FACTOR * p->speed_max) {
        latch_fault(d, DRIVE_ERR_OVERSPEED);
        return;
    }
    /* The speed feed-forward through the measurement's own filter: a drive that follows its set
     * values exactly sees no speed error from the measurement's delay. */
    /* Between position samples the set speed moves on at a_feed (the second speed sample of a
     * position sample is 200 us later than the v_ff it was computed for). */
    d->v_ff_f += d->v_coeff * (d->v_ff + (d->k != 0 ? d->a_feed * TS_SPEED : 0.0) - d->v_ff_f);
    if (!control)
        return;
    d->v_set = clampd(d->v_pos + d->v_ff_f, p->speed_max, &clamped);
    d->clamp_mask |= (uint32_t)clamped;
    e = d->v_set - d->v_act;
    i = p->speed_kv * (e + d->speed_int);
    /* Anti-wind-up: integrate only while the output (with the feed-forward) is inside the limit
     * or the error pulls it back in. */
    if (p->speed_tn > 0) {
        double total = i + d->i_feed;
        if (fabs(total) < d->i_lim || (total > 0) != (e > 0))
            d->speed_int += e * TS_SPEED / p->speed_tn;
    }
    d->i_ctrl = i;
}

double acopos_sample(AcoposDrive *d, const DriveCommand *cmd, double theta_m_true, double omega_m_true,
                     int *brake_closed)
{
    int position_sample = d->k == 0, speed_sample = d->k % ACOPOS_SPEED_DIV == 0;
    int torque_mode = cmd->mode == DRIVE_MODE_TORQUE, clipped = 0;
    double i_ref = 0;

    d->limit_mask = (d->limit_mask << 1) & 0xFFu;
    d->clamp_mask = (d->clamp_mask << 1) & 0xFFu;
    if (d->cause_samples > 0)
        d->cause_samples--;
    d->input_bad = !isfinite(theta_m_true) || !isfinite(omega_m_true);
    if (d->input_bad) {
        latch_fault(d, DRIVE_ERR_ENCODER);
        watch_outage(d);
    } else {
        d->s_act = read_resolver(d, theta_m_true);
    }
    if (!d->measured && !d->input_bad) {
        /* The first reading: the speed difference starts from it, not from 0, so a drive
         * powered up at any pose does not see the jump 0 -> s_act as a speed. */
        d->s_speed_prev = d->s_act;
        d->measured = 1;
    }

    parameter_channel(d, cmd);
    state_machine(d, cmd, theta_m_true);
    brake(d, cmd);
    torque_mode = torque_mode && !d->qs_active; /* a quick stop is a position-mode ramp */
    if (d->enabled && torque_mode) {
        d->lag_error = 0; /* no position control: nothing to monitor */
        d->v_feed = d->a_feed = d->v_ff = d->v_ff_f = d->v_pos = 0;
        d->pos_int = d->speed_int = d->i_ctrl = 0;
        d->v_set = 0;
        if (isfinite(cmd->torque_load))
            d->torque_load = cmd->torque_load;
        d->torque_feed = d->torque_load;
        d->i_feed = d->torque_load * d->kt_inv;
        d->s_set = d->s_set_prev = d->s_act; /* position mode resumes from here */
    } else if (d->enabled && position_sample) {
        position_loop(d, cmd);
    }
    if (speed_sample && !d->input_bad)
        speed_loop(d, d->enabled && !torque_mode);

    if (d->enabled) {
        i_ref = clampd(d->i_ctrl + d->i_feed, d->i_lim, &clipped);
        d->i_act += d->i_coeff * (i_ref - d->i_act);
    } else {
        d->i_act = 0; /* power stage off */
    }
    d->limit_mask |= (uint32_t)clipped;
    d->k = (d->k + 1) % ACOPOS_POSITION_DIV;
    if (brake_closed)
        *brake_closed = !d->brake_open;
    return d->i_act;
}

void acopos_status(const AcoposDrive *d, DriveStatus *st)
{
    uint32_t s = 0;
    if (!d->fault)
        s |= DRIVE_ST_READY;
    else
        s |= DRIVE_ST_FAULT;
    if (d->enabled)
        s |= DRIVE_ST_ENABLED;
    if (d->brake_open)
        s |= DRIVE_ST_BRAKE_OPEN;
    if (d->limit_mask)
        s |= DRIVE_ST_TORQUE_LIMIT | DRIVE_ST_WARNING;
    if (d->clamp_mask)
        s |= DRIVE_ST_WARNING;
    if (d->homed)
        s |= DRIVE_ST_HOMED;
    if (d->qs_active || d->qs_done)
        s |= DRIVE_ST_QUICKSTOP;
    if (d->home_refused)
        s |= DRIVE_ST_HOME_REFUSED;
    if (d->ref_valid)
        s |= DRIVE_ST_REF_KEPT;
    st->status = s;
    st->error_id = d->fault;
    st->s_act = d->s_act;
    st->v_act = d->v_act;
    st->torque_act = d->p.torque_constant * d->i_act;
    st->lag_error = d->lag_error;
    st->torque_feed = d->torque_feed;
    st->par_ack = d->par_seq;
    st->par_result = d->par_result;
    st->par_value = d->par_value;
}
