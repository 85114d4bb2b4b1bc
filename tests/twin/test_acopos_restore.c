/* test_acopos_restore.c -- the drive's restore-position homing (DRIVE_HOME_RESTORE, B&R's
 * ncRESTORE_POS) after a resolver outage on the rigid-axis plant of acopos_axis.h (axis 1 at
 * home, gravity, friction, brake): the count restored to the plant's true angle within one
 * resolver count, a restore after half a revolution refused, none without a count to restore.
 * Parameters: twin/acopos.params, axis 1. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>
#include "twin/drive_params.h"
#include "tests/twin/acopos_axis.h"

#define TS (ACOPOS_CURRENT_SAMPLE_NS * 1e-9)
#define PI 3.141592653589793
#define ON (DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE)
#define OUTAGE_SAMPLES 200 /* 10 ms: the soak's longest resolver fault, 25 bus cycles */

static AcoposParams P;  /* axis 1 of the file */
static AxisPlant PL;    /* axis 1 at home, with gravity */
static double Q;        /* rad: one resolver count, 2 pi / resolver_counts */
static double v_jog;    /* rad/s: the set speed of jog() now */

static int setup(void **state)
{
    (void)state;
    if (acopos_axis1_load(&P, &PL) != 0)
        return -1;
    Q = 2 * PI / P.resolver_counts;
    return PL.J > 0 ? 0 : -1;
}

static DriveStatus status(const AcoposDrive *d)
{
    DriveStatus st;
    acopos_status(d, &st);
    return st;
}

/* One sample; theta_read: the plant's angle the drive read in it (the plant moves on after). */
static double theta_read;
static void sample(AcoposDrive *d, AxisPlant *pl, const DriveCommand *c)
{
    theta_read = pl->theta;
    axis_sample(d, pl, c);
}

static void run(AcoposDrive *d, AxisPlant *pl, const DriveCommand *c, int n)
{
    for (int k = 0; k < n; k++)
        sample(d, pl, c);
}

/* The count against the plant's true angle from the home pose, at the last reading. */
static double count_error(const AcoposDrive *d, double theta_home)
{
    return status(d).s_act - (theta_read - theta_home);
}

/* One sample with the resolver out: the drive reads NaN, the plant moves on. */
static void run_blind(AcoposDrive *d, AxisPlant *pl, const DriveCommand *c, int n)
{
    for (int k = 0; k < n; k++) {
        int brake_closed = 1;
        double i = acopos_sample(d, c, NAN, pl->omega, &brake_closed);
        axis_step(pl, i, brake_closed, TS);
    }
}

/* Enabled, brake open, homed directly at the pose the plant holds; *theta_home: the plant's
 * true angle there, the zero of the count. */
static void start_homed(AcoposDrive *d, AxisPlant *pl, DriveCommand *c, double *theta_home)
{
    *pl = PL;
    acopos_init(d, &P);
    memset(c, 0, sizeof *c);
    c->control = ON;
    c->torque_load = -pl->tau_ext;
    run(d, pl, c, ((int)(P.brake_delay / TS) / 8 + 100) * 8);
    *theta_home = pl->theta;
    v_jog = 0.0;
    c->control = ON | DRIVE_CTRL_SET_HOME;
    c->home_mode = DRIVE_HOME_DIRECT;
    c->home_position = 0.0;
    c->s_set = 0.0;
    run(d, pl, c, 8);
    c->control = ON;
    assert_true(status(d).status & DRIVE_ST_HOMED);
}

/* Jogs towards v [rad/s] for n samples: the set speed ramps at JOG_ACC, the set position follows
 * (set values each 400 us), torque_load the ramp's torque J a and gravity (as Main1's model would
 * send it), so the drive follows within its lag limit. */
#define JOG_ACC 5000.0 /* rad/s^2: J a = 2.6 N m, inside the 8 N m */
static void jog(AcoposDrive *d, AxisPlant *pl, DriveCommand *c, double v, int n)
{
    const double tp = ACOPOS_POSITION_DIV * TS;
    for (int k = 0; k < n; k++) {
        if (k % ACOPOS_POSITION_DIV == 0) {
            double dv = v - v_jog, a = fabs(dv) <= JOG_ACC * tp ? dv / tp : copysign(JOG_ACC, dv);
            v_jog += a * tp;
            c->s_set += v_jog * tp;
            c->torque_load = pl->J * a - pl->tau_ext;
        }
        sample(d, pl, c);
    }
    assert_int_equal(status(d).status & DRIVE_ST_FAULT, 0);
}

/* The fault and its reset as Main1's restart does it: the resolver out for OUTAGE_SAMPLES,
 * ENABLE low until the axis rests on its brake, FAULT_RESET, switched on at s_act, then the
 * SET_HOME edge in mode RESTORE. */
static void outage_reset_restore(AcoposDrive *d, AxisPlant *pl, DriveCommand *c)
{
    run_blind(d, pl, c, OUTAGE_SAMPLES);
    c->control = 0;
    run(d, pl, c, 4000); /* 0.2 s: the brake (25 ms) holds, the axis rests */
    assert_true(pl->omega == 0.0);
    c->control = DRIVE_CTRL_FAULT_RESET;
    run(d, pl, c, 8);
    assert_int_equal(status(d).status & DRIVE_ST_FAULT, 0);
    c->control = ON;
    c->s_set = status(d).s_act;
    c->torque_load = -pl->tau_ext;
    run(d, pl, c, ((int)(P.brake_delay / TS) / 8 + 10) * 8);
    assert_int_equal(status(d).status & (DRIVE_ST_ENABLED | DRIVE_ST_BRAKE_OPEN | DRIVE_ST_HOMED),
                     DRIVE_ST_ENABLED | DRIVE_ST_BRAKE_OPEN);
    c->control = ON | DRIVE_CTRL_SET_HOME;
    c->home_mode = DRIVE_HOME_RESTORE;
    c->home_position = 0.0; /* not used by a restore */
    run(d, pl, c, 8);
    c->control = ON;
}

/* Several turns out (the count's turns matter), then back towards home at 60 rad/s motor
 * (2.7 rad/s arm, a slow jog) when the resolver goes: the drive switches off, the axis coasts
 * on gravity until the brake holds. After the restore the count is the plant's angle from
 * the home pose: the count is floor(theta / Q) Q less the same at home, so it is within one
 * count Q (9.6e-5 rad motor, 4.4e-6 rad arm) of the true angle, as it was before the fault.
 * The motion while the reference was lost is well off home: a direct homing there would put
 * the count that far off (finding 9: 0.147 rad motor). */
static void test_restore_after_outage_while_moving(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    double th0, th_loss;
    (void)state;
    start_homed(&d, &pl, &c, &th0);
    jog(&d, &pl, &c, 200.0, 1600); /* 16 rad out: turns */
    jog(&d, &pl, &c, 0.0, 800);
    assert_true(fabs(count_error(&d, th0)) < Q); /* at rest: the count is right */
    jog(&d, &pl, &c, -60.0, 400);  /* coming back */
    th_loss = pl.theta;
    outage_reset_restore(&d, &pl, &c);
    DriveStatus st = status(&d);
    assert_true(fabs(pl.theta - th_loss) > 1000 * Q); /* it moved while unseen (0.1 rad and more) */
    assert_true(st.status & DRIVE_ST_HOMED);
    assert_false(st.status & DRIVE_ST_HOME_REFUSED);
    assert_true(fabs(count_error(&d, th0)) < Q);
    assert_true(fabs(st.s_act) > 2 * PI); /* the turns came back with it */
    /* and the count goes on: a move after the restore is counted as before */
    jog(&d, &pl, &c, -100.0, 800);
    jog(&d, &pl, &c, 0.0, 800);
    assert_true(fabs(count_error(&d, th0)) < Q);
    assert_int_equal(status(&d).status & DRIVE_ST_FAULT, 0);
}

/* At 628 rad/s (speed_max) the 10 ms outage alone is 6.3 rad, a whole turn: the single-turn
 * angle cannot tell it. The restore is refused (HOME_REFUSED, not homed), a second one too
 * (the valid count is dropped); a direct homing is the way back, and clears the refusal. */
static void test_restore_refused_after_half_a_turn(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    double th0, th_loss;
    (void)state;
    start_homed(&d, &pl, &c, &th0);
    jog(&d, &pl, &c, 600.0, 800);
    th_loss = pl.theta;
    outage_reset_restore(&d, &pl, &c);
    assert_true(fabs(pl.theta - th_loss) > PI); /* the premise: more than half a turn unseen */
    DriveStatus st = status(&d);
    assert_true(st.status & DRIVE_ST_HOME_REFUSED);
    assert_false(st.status & DRIVE_ST_HOMED);
    c.control = ON | DRIVE_CTRL_SET_HOME; /* again: still refused */
    run(&d, &pl, &c, 8);
    c.control = ON;
    run(&d, &pl, &c, 8);
    assert_true(status(&d).status & DRIVE_ST_HOME_REFUSED);
    c.control = ON | DRIVE_CTRL_SET_HOME;
    c.home_mode = DRIVE_HOME_DIRECT;
    c.home_position = c.s_set = 1.0;
    run(&d, &pl, &c, 8);
    st = status(&d);
    assert_int_equal(st.status & (DRIVE_ST_HOMED | DRIVE_ST_HOME_REFUSED), DRIVE_ST_HOMED);
    assert_true(fabs(st.s_act - 1.0) < Q);
    /* the counter's jump is no speed: 5 rad/s is a few counts of noise, not a turn in 200 us */
    for (int k = 0; k < 80; k++) {
        sample(&d, &pl, &c);
        assert_true(fabs(status(&d).v_act) < 5.0);
        assert_int_equal(status(&d).status & DRIVE_ST_FAULT, 0);
    }
}

/* The motion seen with the resolver back counts too: an encoder fault reported by the twin
 * (no outage), then the axis jogged 2 rad before the restore: refused (more than the quarter
 * turn ACOPOS_RESTORE_MOVED_MAX accepts; the shown position is still right, it is within half
 * a turn of the last count). */
static void test_restore_refused_after_seen_motion(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    double th0;
    (void)state;
    start_homed(&d, &pl, &c, &th0);
    acopos_fault(&d, DRIVE_ERR_ENCODER);
    run(&d, &pl, &c, 80);
    c.control = DRIVE_CTRL_FAULT_RESET;
    run(&d, &pl, &c, 8);
    c.control = 0;
    run(&d, &pl, &c, 8);
    c.control = ON;
    c.s_set = status(&d).s_act;
    run(&d, &pl, &c, ((int)(P.brake_delay / TS) / 8 + 10) * 8);
    jog(&d, &pl, &c, 100.0, 400); /* up to 100 rad/s in 20 ms and down again: 2 rad */
    jog(&d, &pl, &c, 0.0, 800);
    assert_true(fabs(count_error(&d, th0)) < Q);
    assert_true(pl.theta - th0 > 1.9);
    c.control = ON | DRIVE_CTRL_SET_HOME;
    c.home_mode = DRIVE_HOME_RESTORE;
    run(&d, &pl, &c, 8);
    assert_true(status(&d).status & DRIVE_ST_HOME_REFUSED);
    assert_false(status(&d).status & DRIVE_ST_HOMED);
}

/* A restore on a homed axis changes nothing and is not refused. */
static void test_restore_while_homed_is_a_no_op(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    double th0;
    (void)state;
    start_homed(&d, &pl, &c, &th0);
    jog(&d, &pl, &c, 100.0, 400);
    jog(&d, &pl, &c, 0.0, 800);
    double s = status(&d).s_act;
    c.control = ON | DRIVE_CTRL_SET_HOME;
    c.home_mode = DRIVE_HOME_RESTORE;
    sample(&d, &pl, &c);
    assert_true(status(&d).s_act == s || fabs(status(&d).s_act - s) <= Q); /* one count of settling */
    assert_int_equal(status(&d).status & (DRIVE_ST_HOMED | DRIVE_ST_HOME_REFUSED), DRIVE_ST_HOMED);
    assert_true(fabs(count_error(&d, th0)) < Q);
}

/* Never homed since power-on: no count to restore. */
static void test_restore_needs_a_count(void **state)
{
    AcoposDrive d;
    AxisPlant pl = PL;
    DriveCommand c = {.control = ON, .home_mode = DRIVE_HOME_RESTORE};
    (void)state;
    acopos_init(&d, &P);
    run(&d, &pl, &c, 800);
    c.control = ON | DRIVE_CTRL_SET_HOME;
    run(&d, &pl, &c, 8);
    assert_int_equal(status(&d).status & (DRIVE_ST_HOMED | DRIVE_ST_HOME_REFUSED), DRIVE_ST_HOME_REFUSED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_restore_after_outage_while_moving),
        cmocka_unit_test(test_restore_refused_after_half_a_turn),
        cmocka_unit_test(test_restore_refused_after_seen_motion),
        cmocka_unit_test(test_restore_while_homed_is_a_no_op),
        cmocka_unit_test(test_restore_needs_a_count),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
