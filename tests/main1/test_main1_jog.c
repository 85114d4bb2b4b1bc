/* test_main1_jog.c -- Main1's jogging state machine (thesis 7.2) under the runtime with the
 * real axis layer and ideal drives (main1_harness.h): STATE_WAIT -> STATE_REF_CHANGE ->
 * STATE_JOGGING along a line with a speed change and a stop (cubic and jerk-continuous
 * profiles, path.h), the circle of MODEL.md stopping after one full turn where it started,
 * a circle out of the workspace refused before anything moves. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "robot/path.h"
#include "tests/main1/main1_harness.h"

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

static void move_to(double x, double y, double z)
{
    assert_true(h_move(x, y, z, 50.0).accepted);
    h_until_state(STATE_WAIT, 20000);
    assert_false(h_status().refused);
}

/* Cycles until |v_set| is vf exactly (at most max): how many. */
static int cycles_to_speed(double vf, int max)
{
    for (int k = 1; k <= max; k++) {
        h_cycle();
        if (fabs(norm3(h_status().v_set) - vf) < 1e-12)
            return k;
    }
    fail_msg("speed %g not reached in %d cycles (at %g)", vf, max, norm3(h_status().v_set));
    return -1;
}

/* Line jog from rest, a speed change, a stop: each through STATE_REF_CHANGE; the ramps take
 * the profile's time (cubic: tf = 3 dv / (2 acc), path.h / thesis 5.2), the plate moves
 * along the direction only, at rest the state is STATE_WAIT. */
static void jog_line(PathProfile profile, double ramp_factor)
{
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    move_to(-0.1, -0.75, 0.0);
    MainStatus s0 = h_status();
    const double acc = 2.0;
    MainReply r = h_send((MainCommand){.code = CMD_JOG_LINE, .dir = {2, 0, 0}, .speed = 0.2,
                                       .acc = acc, .profile = profile}, 10);
    assert_true(r.accepted);
    assert_int_equal(h_status().state, STATE_REF_CHANGE);
    h_cycle();
    assert_int_equal(h_status().state, STATE_JOGGING);
    /* +1: the first sample is at t = T; +1 for the ramp's last sample at or past tf */
    int n = 1 + cycles_to_speed(0.2, 2000);
    int expect = (int)ceil(ramp_factor * 0.2 / acc / H_T - 1e-9);
    assert_true(n >= expect && n <= expect + 1);
    h_cycles(20);
    assert_int_equal(h_status().state, STATE_JOGGING);
    r = h_send((MainCommand){.code = CMD_JOG_SPEED, .speed = 0.4, .acc = acc}, 10);
    assert_true(r.accepted);
    assert_int_equal(h_status().state, STATE_REF_CHANGE);
    n = cycles_to_speed(0.4, 2000);
    expect = (int)ceil(ramp_factor * 0.2 / acc / H_T - 1e-9);
    assert_true(n >= expect && n <= expect + 1);
    r = h_code(CMD_STOP);
    assert_true(r.accepted);
    assert_int_equal(h_status().state, STATE_REF_CHANGE);
    h_until_state(STATE_WAIT, 5000);
    MainStatus s = h_status();
    assert_true(norm3(s.v_set) == 0.0);
    assert_true(s.p_set[0] > s0.p_set[0] + 0.05);
    /* along x only: 1e-12 m */
    assert_true(fabs(s.p_set[1] - s0.p_set[1]) < 1e-12 && fabs(s.p_set[2] - s0.p_set[2]) < 1e-12);
    r = h_send((MainCommand){.code = CMD_JOG_SPEED, .speed = 0.1, .acc = acc}, 10);
    assert_false(r.accepted);
    assert_string_equal(r.reason, "jog speed: not jogging");
    h_finish();
}

static void test_line_jog_cubic(void **state)
{
    (void)state;
    jog_line(PATH_PROFILE_CUBIC, 1.5);        /* tf = 3 dv / (2 acc) */
}

static void test_line_jog_quintic(void **state)
{
    (void)state;
    jog_line(PATH_PROFILE_QUINTIC, 15.0 / 8.0);   /* tf = 15 dv / (8 acc) */
}

/* MODEL.md's circle: around (0, -0.7, 0), radius 0.2, 16 rad/s, 800 rad/s^2. The whole
 * circle is checked first (STATE_CHECK_WORKSPACE), then REF_CHANGE, JOGGING; it stops by
 * itself after one full turn, where it started. */
static void test_circle_stops_after_full_turn(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    move_to(0.0, -0.7, 0.2);
    MainStatus s0 = h_status();
    MainReply r = h_send((MainCommand){.code = CMD_JOG_CIRCLE, .centre = {0.0, 0.0, 0.0},
                                       .speed = 16.0, .acc = 800.0}, 10);
    assert_true(r.accepted);
    assert_int_equal(h_status().state, STATE_CHECK_WORKSPACE);
    h_until_state(STATE_REF_CHANGE, 100);
    h_until_state(STATE_JOGGING, 2);
    /* on the circle all the way: |p - c| = r within 1e-9 m */
    int saw_ref_change = 0, k = 0;
    while (h_status().state != STATE_WAIT && k++ < 5000) {
        h_cycle();
        MainStatus s = h_status();
        double dx = s.p_set[0], dz = s.p_set[2];
        assert_true(fabs(sqrt(dx * dx + dz * dz) - 0.2) < 1e-9);
        assert_true(fabs(s.p_set[1] - s0.p_set[1]) < 1e-12);
        saw_ref_change |= s.state == STATE_REF_CHANGE;   /* the stop of 7.2 */
    }
    MainStatus s = h_status();
    assert_int_equal(s.state, STATE_WAIT);
    assert_true(saw_ref_change);
    /* one turn: the stop starts at the time that makes it end at 2 pi (1e-9 rad: the
     * angle's rounding over ~1000 steps) */
    assert_true(fabs(s.phi_done - 6.283185307179586) < 1e-9);
    double d[3] = {s.p_set[0] - s0.p_set[0], s.p_set[1] - s0.p_set[1], s.p_set[2] - s0.p_set[2]};
    assert_true(norm3(d) < 2e-10);   /* r x 1e-9 rad */
    assert_true(norm3(s.v_set) == 0.0);
    h_finish();
}

/* A circle that leaves the workspace cylinder: refused before any axis moves. */
static void test_circle_outside_refused(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    move_to(0.0, -0.7, 0.3);
    h_cycles(100);   /* the drives settle: 40 time constants */
    double pos[3] = {H.drv[0].pos, H.drv[1].pos, H.drv[2].pos};
    MainReply r = h_send((MainCommand){.code = CMD_JOG_CIRCLE, .centre = {0.0, 0.0, -0.1},
                                       .speed = 4.0, .acc = 100.0}, 10);   /* r = 0.4: reaches z = -0.5 */
    assert_true(r.accepted);
    h_until_state(STATE_WAIT, 100);
    MainStatus s = h_status();
    assert_true(s.refused);
    assert_non_null(strstr(s.message, "outside"));
    for (int i = 0; i < 3; i++)   /* 1e-12 rad: what is left of the settling, e^-40 */
        assert_true(fabs(H.drv[i].pos - pos[i]) < 1e-12);
    h_finish();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_line_jog_cubic),
        cmocka_unit_test(test_line_jog_quintic),
        cmocka_unit_test(test_circle_stops_after_full_turn),
        cmocka_unit_test(test_circle_outside_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
