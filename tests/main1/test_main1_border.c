/* test_main1_border.c -- a line jog's own stop at the workspace border (thesis 7.2, the
 * state machine of tasks/main/state_machine.c on its own): the stop ends at or before the
 * border whatever the speed, ramp and profile, every jog is checked (also after an earlier
 * border stop), a JOG_SPEED cannot cancel the border stop, a second STOP does not restart
 * a stop ramp (the defects 1-4 of tests/soak/README.md). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "generated/delta_param.h"
#include "tasks/main/state_machine.h"

#define T_S 0.4e-3   /* class #1 */
/* The border is a plane or a cylinder of the parameter set; the set TCP is computed in
 * doubles from it, so "at or before" holds to rounding: 1e-12 m. */
#define ROUND_M 1e-12

static RobotParameter P;
static MainCore C;

static void cycle_until_wait(int max)
{
    for (int k = 0; k < max; k++) {
        main_core_step(&C);
        if (C.state == STATE_WAIT)
            return;
        assert_int_not_equal(C.state, STATE_ERROR);
    }
    fail_msg("not at rest after %d cycles (state %s)", max, main_state_name(C.state));
}

/* rad/s^2 motor: the safe stop's deceleration Main1 reads from the drives (the shipped drive
 * table's quickstop_decel, test_main1_stopmargin) */
#define QS_DECEL 4000.0

static void start_at(double x, double y, double z)
{
    robot_param_default(&P);
    assert_int_equal(main_core_init(&C, &P, T_S), 0);
    C.stop_decel = QS_DECEL;
    MainCommand m = {.code = CMD_MOVE, .target = {x, y, z}, .acc = 20.0};
    assert_null(main_core_command(&C, &m));
    cycle_until_wait(20000);
    assert_false(C.refused);
}

static const char *jog(double dx, double dy, double dz, double v, double acc, int profile)
{
    MainCommand j = {.code = CMD_JOG_LINE, .dir = {dx, dy, dz}, .speed = v, .acc = acc,
                     .profile = profile};
    return main_core_command(&C, &j);
}

static void assert_inside(void)
{
    double r = hypot(C.smp.p[0], C.smp.p[2]);
    assert_true(C.smp.p[1] >= P.WorkspaceYMin - ROUND_M);
    assert_true(C.smp.p[1] <= P.WorkspaceYMax + ROUND_M);
    assert_true(r <= P.WorkspaceRadius + ROUND_M);
}

/* Down to WorkspaceYMin and out to the cylinder, at constant speed and still ramping up,
 * cubic and quintic: the stop ends inside, and no more than two cycles' travel plus the
 * extra stopping distance of one cycle's speed gain early (the stop begins at the last
 * sample from which it still ends inside): 2 v T + 0.5 mm is generous for v <= 1 m/s. */
static void test_border_stop_ends_inside(void **state)
{
    (void)state;
    const double v[] = {0.2, 0.5, 1.0}, acc[] = {2.0, 5.0, 20.0};
    for (int prof = 0; prof <= 1; prof++)
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) {
                start_at(0.0, -0.75, 0.0);
                assert_null(jog(0, -1, 0, v[i], acc[k], prof));
                cycle_until_wait(20000);
                assert_string_equal(C.message, "jog stopped at the workspace border");
                assert_inside();
                assert_true(C.smp.p[1] < P.WorkspaceYMin + 2 * v[i] * T_S + 5e-4);
                start_at(0.0, -0.75, 0.0);
                assert_null(jog(1, 0, 0.3, v[i], acc[k], prof));
                cycle_until_wait(20000);
                assert_inside();
                assert_true(hypot(C.smp.p[0], C.smp.p[2]) >
                            P.WorkspaceRadius - 2 * v[i] * T_S - 5e-4);
            }
}

/* Started 3 cm above the floor at 1 m/s and 2 m/s^2: stopped in mid-ramp. */
static void test_border_stop_in_ramp_ends_inside(void **state)
{
    (void)state;
    for (int prof = 0; prof <= 1; prof++) {
        start_at(0.1, P.WorkspaceYMin + 0.03, 0.0);
        assert_null(jog(0, -1, 0, 1.0, 2.0, prof));
        cycle_until_wait(20000);
        assert_inside();
    }
}

/* A border stop, a jog away, a jog back towards the same border: checked again. */
static void test_jog_after_border_stop_checked(void **state)
{
    (void)state;
    start_at(0.0, -0.75, 0.0);
    assert_null(jog(0, -1, 0, 0.5, 5.0, 0));
    cycle_until_wait(20000);
    assert_inside();
    assert_null(jog(0, 1, 0, 0.2, 5.0, 0));
    for (int k = 0; k < 250; k++)
        main_core_step(&C);
    assert_null(main_core_command(&C, &(MainCommand){.code = CMD_STOP}));
    cycle_until_wait(20000);
    assert_true(C.smp.p[1] > P.WorkspaceYMin + 0.01);
    assert_null(jog(0, -1, 0, 0.5, 5.0, 0));
    cycle_until_wait(20000);
    assert_string_equal(C.message, "jog stopped at the workspace border");
    assert_inside();
}

/* During the border stop a JOG_SPEED is refused and the stop goes on to rest inside. */
static void test_jog_speed_refused_in_border_stop(void **state)
{
    (void)state;
    start_at(0.0, -0.75, 0.0);
    assert_null(jog(0, -1, 0, 0.5, 5.0, 0));
    int k = 0;
    while (!C.stop_scheduled && k++ < 20000)
        main_core_step(&C);
    main_core_step(&C);   /* STATE_REF_CHANGE -> STATE_JOGGING on the stop ramp */
    assert_int_equal(C.state, STATE_JOGGING);
    MainCommand s = {.code = CMD_JOG_SPEED, .speed = 1.0, .acc = 5.0};
    assert_string_equal(main_core_command(&C, &s),
                        "jog speed: the jog is stopping at the workspace border");
    assert_null(main_core_command(&C, &(MainCommand){.code = CMD_STOP}));
    cycle_until_wait(20000);
    assert_inside();
}

/* A JOG_SPEED with a softer acceleration needs a longer stop: refused where that stop would
 * leave the workspace (seed 1 with --no-avoid at t = 44.33 s: 0.52 m/s at 15.6 m/s^2, then
 * 0.2 m/s at 2.98 m/s^2, 1.7 mm below the floor), accepted with room, the stop inside. */
static void test_soft_jog_speed_near_border(void **state)
{
    (void)state;
    start_at(0.0, P.WorkspaceYMin + 0.06, 0.0);
    assert_null(jog(0, -1, 0, 0.5, 20.0, 0));
    for (int k = 0; k < 100; k++)   /* 40 ms: 0.5 m/s after the 37.5 ms ramp, 1.3 cm down */
        main_core_step(&C);
    assert_int_equal(C.state, STATE_JOGGING);
    /* the cubic stop from 0.5 m/s at 1 m/s^2 needs 3 v^2 / (4 a) = 0.19 m: more than is left */
    MainCommand soft = {.code = CMD_JOG_SPEED, .speed = 0.45, .acc = 1.0};
    assert_string_equal(main_core_command(&C, &soft),
                        "jog speed: its stop at this acc would leave the workspace");
    MainCommand ok = {.code = CMD_JOG_SPEED, .speed = 0.2, .acc = 15.0};
    assert_null(main_core_command(&C, &ok));
    cycle_until_wait(20000);
    assert_inside();
    start_at(0.0, -0.75, 0.0);   /* with room: a soft change is taken */
    assert_null(jog(0, -1, 0, 0.3, 20.0, 0));
    for (int k = 0; k < 100; k++)
        main_core_step(&C);
    MainCommand room = {.code = CMD_JOG_SPEED, .speed = 0.2, .acc = 2.0};
    assert_null(main_core_command(&C, &room));
    cycle_until_wait(20000);
    assert_inside();
}

/* A second STOP during the stop ramp: the robot stops where the first STOP would have
 * stopped it (the same ramp, to rounding). */
static void stop_along_x(int second_stop_after, double end[3])
{
    start_at(-0.3, -0.75, 0.0);
    assert_null(jog(1, 0, 0, 0.3, 2.0, 0));
    for (int k = 0; k < 1000; k++)   /* 0.4 s: at 0.3 m/s (the cubic ramp 3 v / (2 a) = 0.225 s) */
        main_core_step(&C);
    assert_null(main_core_command(&C, &(MainCommand){.code = CMD_STOP}));
    for (int k = 0; k < second_stop_after; k++)
        main_core_step(&C);
    if (second_stop_after)
        assert_null(main_core_command(&C, &(MainCommand){.code = CMD_STOP}));
    cycle_until_wait(20000);
    for (int i = 0; i < 3; i++)
        end[i] = C.smp.p[i];
}

static void test_second_stop_keeps_the_ramp(void **state)
{
    (void)state;
    double once[3], twice[3], early[3];
    stop_along_x(0, once);
    stop_along_x(100, twice);
    stop_along_x(1, early);
    for (int i = 0; i < 3; i++) {
        assert_true(fabs(twice[i] - once[i]) < ROUND_M);
        assert_true(fabs(early[i] - once[i]) < ROUND_M);
    }
}

/* A line jog that begins outside the workspace (after a safe stop's per-axis ramps, soak
 * seed 1: 9 mm above the top): outward it stops at once, inward it runs back in and then
 * stops at the far border like any jog (before, every jog stopped at once: no way back). */
static void test_jog_back_in_from_outside(void **state)
{
    (void)state;
    start_at(0.0, -0.65, 0.0);
    static RobotParameter Q;
    Q = P;
    Q.WorkspaceYMax = -0.66;   /* the top 1 cm below the TCP */
    assert_int_equal(main_core_set_params(&C, &Q), 0);
    assert_null(jog(0, 1, 0, 0.1, 5.0, 0));
    cycle_until_wait(20000);
    assert_string_equal(C.message, "jog stopped at the workspace border");
    assert_true(C.smp.p[1] < -0.65 + 1e-4);   /* one sample's travel at most */
    assert_null(jog(0, -1, 0, 0.2, 5.0, 0));
    cycle_until_wait(40000);
    assert_true(C.smp.p[1] >= Q.WorkspaceYMin - ROUND_M);
    assert_true(C.smp.p[1] < Q.WorkspaceYMin + 2 * 0.2 * T_S + 5e-4);   /* as any border stop */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jog_back_in_from_outside),
        cmocka_unit_test(test_border_stop_ends_inside),
        cmocka_unit_test(test_border_stop_in_ramp_ends_inside),
        cmocka_unit_test(test_jog_after_border_stop_checked),
        cmocka_unit_test(test_jog_speed_refused_in_border_stop),
        cmocka_unit_test(test_second_stop_keeps_the_ramp),
        cmocka_unit_test(test_soft_jog_speed_near_border),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
