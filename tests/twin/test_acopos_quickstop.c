/* test_acopos_quickstop.c -- the drive's quick stop (DRIVE_CTRL_QUICKSTOP) on its rigid-axis
 * plant (MODEL.md's axis 1 at home with gravity and friction, tests/twin/acopos_axis.h): from
 * 300 rad/s the axis decelerates monotonically with quickstop_decel, inside the torque the ramp
 * needs, without a lag fault; it holds, the brake closes, the drive switches off, and it needs
 * QUICKSTOP low and a new ENABLE edge to switch on again (at its actual position, no jump).
 * Also: the set values frozen for two bus cycles before the bit arrives (what service mode gives),
 * a quick stop in torque mode, and one while disabled. Parameters: twin/acopos.params. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>
#include "twin/drive_params.h"
#include "tests/twin/acopos_axis.h"

#define TS (ACOPOS_CURRENT_SAMPLE_NS * 1e-9)
#define TP (ACOPOS_POSITION_SAMPLE_NS * 1e-9)
#define ON (DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE)
#define V0 300.0     /* rad/s motor side: the order of a 9.6 move's peak (MODEL.md 100 m/s^2) */
#define ACC0 3000.0  /* rad/s^2: the run-up to V0 (1.6 N m at J = 5.2e-4) */

static AcoposParams P;
static AxisPlant PL;

static int setup(void **state)
{
    (void)state;
    if (acopos_axis1_load(&P, &PL) != 0)
        return -1;
    return PL.J > 0 && P.quickstop_decel > 0 ? 0 : -1;
}

static DriveStatus status_of(const AcoposDrive *d)
{
    DriveStatus st;
    acopos_status(d, &st);
    return st;
}

/* Enabled, brake open, then a constant-acceleration run-up to V0 and 20 ms at V0, the PLC sending
 * the set position and the exact torque_load each bus cycle (8 samples). */
static void run_up(AcoposDrive *d, AxisPlant *pl, DriveCommand *c, double *s)
{
    *pl = PL;
    acopos_init(d, &P);
    memset(c, 0, sizeof *c);
    c->control = ON;
    c->torque_load = -pl->tau_ext;
    for (int k = 0; k < ((int)(P.brake_delay / TS) / 8 + 50) * 8; k++)
        axis_sample(d, pl, c);
    double v = 0;
    *s = 0;
    for (int n = 0; v < V0 || n < (int)(V0 / ACC0 / TP) + 50; n++) {
        double a = v < V0 ? ACC0 : 0;
        v += a * TP;
        *s += v * TP;
        c->s_set = *s;
        c->torque_load = PL.J * a + PL.fc + PL.b * v - pl->tau_ext;
        for (int j = 0; j < 8; j++)
            axis_sample(d, pl, c);
    }
}

typedef struct StopFigures {
    double peak_torque;      /* N m, |torque_act| from the bit on */
    double max_rise;         /* rad/s: the largest increase of omega from one sample to the next */
    double t_stop;           /* s: QUICKSTOP to |omega| < 1 rad/s (the ramp's end; the hold is
                              * the position loop's ~count ripple until the brake sticks it) */
    double t_off;            /* s: QUICKSTOP to the drive off */
    double max_lag;          /* rad */
    int faults;
} StopFigures;

/* QUICKSTOP set (after `stall` bus cycles of frozen set values), up to 0.3 s. */
static void quick_stop(AcoposDrive *d, AxisPlant *pl, DriveCommand *c, int stall, StopFigures *f)
{
    memset(f, 0, sizeof *f);
    f->t_stop = f->t_off = -1;
    for (int j = 0; j < stall * 8; j++)
        axis_sample(d, pl, c); /* the PLC stopped: the last frame repeated */
    c->control |= DRIVE_CTRL_QUICKSTOP;
    double w_prev = pl->omega;
    for (int k = 0; k < (int)(0.3 / TS); k++) {
        axis_sample(d, pl, c);
        DriveStatus st = status_of(d);
        if (fabs(st.torque_act) > f->peak_torque)
            f->peak_torque = fabs(st.torque_act);
        if (pl->omega - w_prev > f->max_rise)
            f->max_rise = pl->omega - w_prev;
        if (fabs(st.lag_error) > f->max_lag)
            f->max_lag = fabs(st.lag_error);
        w_prev = pl->omega;
        if (f->t_stop < 0 && fabs(pl->omega) < 1.0)
            f->t_stop = (k + 1) * TS;
        if (f->t_off < 0 && !(st.status & DRIVE_ST_ENABLED))
            f->t_off = (k + 1) * TS;
        f->faults |= st.error_id != 0;
    }
}

static void test_quick_stop_from_speed(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    StopFigures f;
    double s;
    (void)state;
    run_up(&d, &pl, &c, &s);
    assert_true(fabs(pl.omega - V0) < 5.0); /* at speed: the drive follows (lag ~1 count) */
    double theta0 = pl.theta;
    quick_stop(&d, &pl, &c, 0, &f);
    double t_ramp = V0 / P.quickstop_decel; /* 75 ms */
    printf("  quick stop from %.0f rad/s: stop after %.1f ms (ramp %.1f ms), off after %.1f ms, "
           "distance %.3f rad (ramp %.3f), peak torque %.2f N m, max lag %.2e rad, max rise %.3f rad/s\n",
           V0, f.t_stop * 1e3, t_ramp * 1e3, f.t_off * 1e3, pl.theta - theta0,
           V0 * V0 / (2 * P.quickstop_decel), f.peak_torque, f.max_lag, f.max_rise);
    assert_int_equal(f.faults, 0);
    /* Monotonic: the true speed never rises by more than the speed loop's ripple around the ramp;
     * 0.5 rad/s = one resolver count in 200 us (the loop's noise floor, README "speed"). */
    assert_true(f.max_rise < 0.5);
    /* Stops within the ramp's time plus the loops' lag (pos_kv 74/s: 1/kv = 14 ms) */
    assert_true(f.t_stop > 0 && f.t_stop < t_ramp + 0.015);
    assert_true(f.t_stop > 0.9 * t_ramp); /* and not faster: the ramp, not a crash stop */
    /* distance v0^2/(2a) within the loop's lag: kv lag of the ramp start, v0/kv = 4 rad */
    assert_true(fabs((pl.theta - theta0) - V0 * V0 / (2 * P.quickstop_decel)) < V0 / P.pos_kv);
    /* Torque: J a + friction + gravity is what the ramp needs (2.1 + 0.4 + 0.14 N m). The drive
     * has no acceleration feed-forward of its own (ff_inertia = 0 in the table: the PLC's
     * torque_load carried it), so the PI speed loop takes the ramp's deceleration step on its
     * error: a symmetric-optimum loop answers a step with ~43 % overshoot (README, Tuning):
     * 1.5x the need bounds it. */
    double need = PL.J * P.quickstop_decel + PL.fc + PL.b * V0 + fabs(PL.tau_ext);
    assert_true(f.peak_torque < 1.5 * need);
    /* the ramp starts where the axis is: the lag stays that of a 4000 rad/s^2 ramp through
     * the speed loop (well under a tenth of lag_limit) */
    assert_true(f.max_lag < 0.1 * P.lag_limit);
    assert_true(f.peak_torque < P.torque_max);
    assert_true(f.max_lag < P.lag_limit);
    /* holds, brake closed, off, the quick stop reported */
    DriveStatus st = status_of(&d);
    assert_true(f.t_off > f.t_stop && f.t_off < f.t_stop + P.brake_delay + 0.005);
    assert_false(st.status & DRIVE_ST_ENABLED);
    assert_false(st.status & DRIVE_ST_BRAKE_OPEN);
    assert_true(st.status & DRIVE_ST_QUICKSTOP);
    assert_true(st.status & DRIVE_ST_READY);
    double theta_hold = pl.theta;
    for (int k = 0; k < 2000; k++)
        axis_sample(&d, &pl, &c);
    assert_true(pl.theta == theta_hold); /* the brake holds it (stuck: bit for bit) */

    /* Recovery: QUICKSTOP low alone does not switch on (ENABLE still high: stale) ... */
    c.control &= ~DRIVE_CTRL_QUICKSTOP;
    for (int k = 0; k < 80; k++)
        axis_sample(&d, &pl, &c);
    assert_false(status_of(&d).status & DRIVE_ST_ENABLED);
    assert_true(status_of(&d).status & DRIVE_ST_QUICKSTOP);
    /* ... ENABLE low clears the quick stop, a rising edge switches on at the actual position */
    c.control = 0;
    for (int k = 0; k < 8; k++)
        axis_sample(&d, &pl, &c);
    assert_false(status_of(&d).status & DRIVE_ST_QUICKSTOP);
    c.control = ON;
    c.s_set = status_of(&d).s_act; /* the axis layer restarts from the actual position */
    c.torque_load = -PL.tau_ext;
    for (int k = 0; k < (int)((P.brake_delay + 0.05) / TS); k++)
        axis_sample(&d, &pl, &c);
    st = status_of(&d);
    assert_true(st.status & DRIVE_ST_ENABLED);
    assert_true(st.status & DRIVE_ST_BRAKE_OPEN);
    assert_true(fabs(pl.theta - theta_hold) < 3 * 6.283185307179586 / P.resolver_counts); /* no jump */
}

/* Service mode freezes the PLC's outputs before the bit reaches the drive (the violation is
 * detected at the deadline, then one bus cycle of delay): two frozen frames. The drive holds
 * the frozen position for 0.8 ms at full torque (a step the loops cannot avoid: the set
 * position stopped), then ramps from the speed it has. Figures, not hidden: the peak is the
 * drive's limit torque_max, never over it, and no fault. */
static void test_quick_stop_after_frozen_frames(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    StopFigures f;
    double s;
    (void)state;
    run_up(&d, &pl, &c, &s);
    quick_stop(&d, &pl, &c, 2, &f);
    printf("  two frozen frames first: stop after %.1f ms, peak torque %.2f N m, max lag %.2e rad, "
           "max rise %.3f rad/s\n", f.t_stop * 1e3, f.peak_torque, f.max_lag, f.max_rise);
    assert_int_equal(f.faults, 0);
    assert_true(f.peak_torque <= P.torque_max + 1e-9);
    assert_true(f.t_stop > 0 && f.t_stop < V0 / P.quickstop_decel + 0.015);
    /* The ramp starts at the measured speed v_act, which lags the true one by half a speed
     * sample and the filter (0.1 + 0.2 ms) while the axis brakes at torque_max / J: the ramp's
     * start may lie above the true speed by that much, the one rise allowed. */
    assert_true(f.max_rise < P.torque_max / PL.J * (0.1e-3 + ACOPOS_SPEED_FILTER_TAU));
    assert_true(status_of(&d).status & DRIVE_ST_QUICKSTOP);
    assert_false(status_of(&d).status & DRIVE_ST_ENABLED);
}

/* Torque mode (9.1) has no set position: the quick stop is a position-mode ramp all the same. */
static void test_quick_stop_in_torque_mode(void **state)
{
    AcoposDrive d;
    AxisPlant pl = PL;
    DriveCommand c;
    (void)state;
    acopos_init(&d, &P);
    memset(&c, 0, sizeof c);
    c.control = ON;
    c.mode = DRIVE_MODE_TORQUE;
    c.torque_load = -PL.tau_ext;
    for (int k = 0; k < (int)((P.brake_delay + 0.01) / TS); k++)
        axis_sample(&d, &pl, &c);
    c.torque_load = 1.0 - PL.tau_ext; /* 1 N m net: accelerates at ~1900 rad/s^2 */
    for (int k = 0; k < (int)(0.05 / TS); k++)
        axis_sample(&d, &pl, &c);
    double w0 = pl.omega;
    assert_true(w0 > 50);
    c.control |= DRIVE_CTRL_QUICKSTOP;
    int k;
    for (k = 0; k < (int)(0.3 / TS) && fabs(pl.omega) >= 1.0; k++)
        axis_sample(&d, &pl, &c);
    assert_true(fabs(pl.omega) < 1.0);
    assert_true(k * TS < w0 / P.quickstop_decel + 0.015);
    for (k = 0; k < (int)((P.brake_delay + 0.01) / TS); k++)
        axis_sample(&d, &pl, &c);
    assert_int_equal(status_of(&d).error_id, DRIVE_ERR_NONE);
    assert_false(status_of(&d).status & DRIVE_ST_ENABLED);
}

/* A quick stop while disabled: the drive stays off, an ENABLE edge under it is refused. */
static void test_quick_stop_while_disabled(void **state)
{
    AcoposDrive d;
    AxisPlant pl = PL;
    DriveCommand c;
    (void)state;
    acopos_init(&d, &P);
    memset(&c, 0, sizeof c);
    c.control = DRIVE_CTRL_QUICKSTOP;
    for (int k = 0; k < 16; k++)
        axis_sample(&d, &pl, &c);
    c.control = DRIVE_CTRL_QUICKSTOP | ON;
    for (int k = 0; k < 80; k++)
        axis_sample(&d, &pl, &c);
    assert_false(status_of(&d).status & DRIVE_ST_ENABLED);
    c.control = 0;
    for (int k = 0; k < 8; k++)
        axis_sample(&d, &pl, &c);
    c.control = ON;
    for (int k = 0; k < 8; k++)
        axis_sample(&d, &pl, &c);
    assert_true(status_of(&d).status & DRIVE_ST_ENABLED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quick_stop_from_speed),
        cmocka_unit_test(test_quick_stop_after_frozen_frames),
        cmocka_unit_test(test_quick_stop_in_torque_mode),
        cmocka_unit_test(test_quick_stop_while_disabled),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
