/* test_main1_home.c -- Main1.status.at_home is the robot's own "in the home position" (8.3),
 * from the axes' actual positions, not the set pose: a HOME a STOP came too late to cut
 * short reports at_home only once the delayed set values brought the arms there (soak seed 4,
 * fault mean 3 s, 47.37 s); a HOME a STOP cut short within the home tolerance is at home (an
 * unhomed axis starts there), one cut short far away is not (and an unhomed axis does not). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "robot/kinematics.h"
#include "tasks/AxisConfig.h"
#include "tests/main1/main1_harness.h"

static const double away[3] = {0.2, -0.85, 0.1};   /* m: inside the cylinder, 0.33 m from home */
#define ACC 50.0                                      /* m/s^2 */
#define STAND_SPEED 1.0   /* rad/s motor: "standing" (Main1.c, the soak's rule) */

/* The axis states Main1 read in the cycle just run: Axis_0i runs after Main1 in class #1, so
 * Main1 sees the states the previous cycle published. */
static AxisState seen[AXIS_COUNT], latest[AXIS_COUNT];

static void cycle(void)
{
    memcpy(seen, latest, sizeof seen);
    h_cycle();
    for (int i = 0; i < AXIS_COUNT; i++)
        latest[i] = h_axis(i);
}

static void start(const char *table, int32_t ff)
{
    h_start(table);
    h_motors_on(ff);
    for (int i = 0; i < AXIS_COUNT; i++)
        latest[i] = h_axis(i);
    cycle();
}

/* 8.3's home position from the specification, not from Axis_0i.config: home is every theta = 0
 * (MODEL.md), the tolerance AXIS_HOME_TOLERANCE_ARM on the arm side (AxisConfig.h). */
static double gear(int i)
{
    RobotParameter P;
    robot_param_default(&P);
    return i < 3 ? P.GearRatio : P.GearRatioAxis4;
}

static int stands_at_home(const AxisState st[AXIS_COUNT])
{
    for (int i = 0; i < AXIS_COUNT; i++)
        if (!(fabs(st[i].s_act / gear(i)) <= AXIS_HOME_TOLERANCE_ARM) ||
            !(fabs(st[i].v_act) <= STAND_SPEED))
            return 0;
    return 1;
}

/* One cycle; at_home may only be set with the axes standing at home as Main1 saw them. */
static MainStatus checked_cycle(void)
{
    cycle();
    MainStatus s = h_status();
    if (s.at_home && !stands_at_home(seen))
        fail_msg("at_home with an axis away from home or moving (arm 1 %.6f rad, %.3f rad/s "
                 "motor)", seen[0].s_act / gear(0), seen[0].v_act);
    return s;
}

static MainStatus until_state(int state, int max)
{
    for (int k = 0; k < max; k++) {
        MainStatus s = checked_cycle();
        if (s.state == state)
            return s;
    }
    fail_msg("state %s not reached in %d cycles", main_state_name(state), max);
    return h_status();
}

static void home_pose(double p[3])
{
    RobotParameter P;
    robot_param_default(&P);
    const double zero[3] = {0.0, 0.0, 0.0};
    KinInfo info;
    assert_int_equal(kin_forward(&P, zero, p, &info), KIN_OK);
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* From rest at `away`: HOME, and a STOP when a fraction `left` of the move's time tf is left
 * (thesis 5.1: tf = sqrt(10 d sqrt(3) / (3 acc))). Returns the state after the STOP. */
static int home_then_stop(double left)
{
    double home[3];
    home_pose(home);
    MainStatus s = h_status();
    double tf = sqrt(10.0 * dist3(s.p_set, home) * sqrt(3.0) / (3.0 * ACC));
    assert_true(h_send((MainCommand){.code = CMD_HOME, .acc = ACC}, 10).accepted);
    until_state(STATE_MOVING, 1000);
    while (h_status().t_path < (1.0 - left) * tf)
        checked_cycle();
    assert_true(h_code(CMD_STOP).accepted);
    return h_status().state;
}

static void move_away(void)
{
    assert_true(h_move(away[0], away[1], away[2], ACC).accepted);
    until_state(STATE_MOVING, 1000);
    until_state(STATE_WAIT, 20000);
    for (int k = 0; k < 400; k++)   /* at rest away from home: DynModel2 (D = 157) with dm */
        assert_false(checked_cycle().at_home);
}

/* Soak seed 4 (fault mean 3 s), 47.14-47.37 s: with ff = dm a slow line jog (DynModel2,
 * D = 157) stopped, HOME at once, a STOP 66 cycles before that move's end, which is accepted
 * but the move's own end comes first (STATE_MOVING -> STATE_WAIT at home, no
 * STATE_STOPPING). Main1 reported at_home in that cycle, the arms still running on the
 * delayed set values (D shrinks only over identical rest entries, delay_align.h: the jog's
 * braking ramp was still in the line), and the soak's resolver fault there left axis 2
 * unhomed outside the home tolerance, every MOTORS_ON after it refused. */
static void test_home_arrival_waits_for_the_axes(void **state)
{
    (void)state;
    start(h_table_dm, MODEL_FF_DM);
    move_away();
    /* 0.2 m/s <= switchspeed (0.5 m/s): DynModel2 while jogging; towards the cylinder's axis */
    assert_true(h_send((MainCommand){.code = CMD_JOG_LINE, .dir = {-0.2, 0.0, -0.1},
                                     .speed = 0.2, .acc = 2.0}, 10).accepted);
    for (int k = 0; k < 500; k++)   /* 0.2 s */
        checked_cycle();
    assert_int_equal(h_status().model, MODEL_DM2);
    assert_true(h_code(CMD_STOP).accepted);
    until_state(STATE_WAIT, 5000);
    /* 15 % of tf left: the cubic stop at the move's acc needs more than the ~3.7 % of the way
     * the quintic has left then (10 e^3 - 15 e^4 + 6 e^5 of it, e = 0.15), so the move ends
     * by itself */
    assert_int_equal(home_then_stop(0.15), STATE_MOVING);
    MainStatus s = until_state(STATE_WAIT, 2000);
    double home[3];
    home_pose(home);
    assert_true(dist3(s.p_set, home) < 1e-9);   /* the set pose is home (1e-9 m: p1 exactly) */
    assert_int_equal(s.model, MODEL_NONE);     /* 7.1's "none at home": of the set values */
    double worst = 0.0;                        /* the arms are still on their way: */
    for (int i = 0; i < 3; i++)                /* farther than the home tolerance, the fault */
        worst = fmax(worst, fabs(seen[i].s_act / gear(i)));   /* there is seed 4's */
    assert_true(worst > AXIS_HOME_TOLERANCE_ARM);
    assert_false(s.at_home);
    /* the rest pose reaches the axes within D = 157 cycles, then the ideal drives' lag
     * (20 tau = 50 cycles) */
    int k = 0;
    for (; k < 157 + 50 && !s.at_home; k++)
        s = checked_cycle();
    assert_true(s.at_home);
    print_message("home arrival: arms up to %.4f rad from home, at_home %d cycles later\n",
                  worst, k);
    for (int j = 0; j < 100; j++)   /* and it stays */
        assert_true(checked_cycle().at_home);
    h_finish();
}

/* MOTORS_OFF, and the cycles until the motors are off (1 s at most, the 8.3 sequence). */
static void motors_off(void)
{
    assert_true(h_code(CMD_MOTORS_OFF).accepted);
    for (int k = 0; k < 2500 && h_status().motors_on; k++)
        checked_cycle();
    assert_false(h_status().motors_on);
}

/* The STOP near the end of the HOME move is taken (the move's remaining 10 e^3 of its way,
 * e = 0.03, is more than the cubic stop needs): the set pose ends short of home, within 8.3's
 * home tolerance. The robot stands in the home position: at_home, and an axis that lost its
 * reference starts there (axis_start.c's rule); 7.1's choice is that of a pose away from
 * home (the set pose is not home). */
static void test_home_cut_short_within_tolerance(void **state)
{
    (void)state;
    start(h_table_no_dm, MODEL_FF_EXACT);
    move_away();
    assert_int_equal(home_then_stop(0.03), STATE_STOPPING);
    MainStatus s = until_state(STATE_WAIT, 2000);
    double home[3];
    home_pose(home);
    assert_true(dist3(s.p_set, home) > 1e-9);   /* cut short ... */
    for (int i = 0; i < 3; i++)                  /* ... within the tolerance */
        assert_true(fabs(s.theta[i]) < AXIS_HOME_TOLERANCE_ARM);
    for (int k = 0; k < 50 && !s.at_home; k++)   /* the drives' lag: 20 tau */
        s = checked_cycle();
    assert_true(s.at_home);
    motors_off();
    for (int i = 0; i < AXIS_COUNT; i++) {      /* every reference lost, no count kept to */
        H.drv[i].homed = 0;                      /* restore (a drive power cycle): the start */
        H.drv[i].had_home = 0;                   /* rule's "in the home position" decides */
    }
    h_cycles(5);
    assert_true(h_status().at_home);             /* the robot has not moved */
    h_motors_on(MODEL_FF_EXACT);                 /* fails the test if an axis does not start */
    h_finish();
}

/* A STOP early in the HOME move leaves the robot far from home: never at_home, and an axis
 * without its reference and without a count to restore (restore-position homing, 8.3's start
 * rule) is refused there ("motors start only in the home position"). */
static void test_home_cut_short_far_away(void **state)
{
    (void)state;
    start(h_table_no_dm, MODEL_FF_EXACT);
    move_away();
    assert_int_equal(home_then_stop(0.6), STATE_STOPPING);
    until_state(STATE_WAIT, 5000);
    for (int k = 0; k < 200; k++)
        assert_false(checked_cycle().at_home);
    motors_off();
    H.drv[1].homed = 0;                          /* axis 2 lost its reference, and its drive */
    H.drv[1].had_home = 0;                       /* keeps no count to restore (a power cycle) */
    assert_true(h_code(CMD_MOTORS_ON).accepted);
    for (int k = 0; k < 2500; k++)               /* 1 s: the 8.3 sequence's bound */
        assert_false(checked_cycle().motors_on);
    assert_non_null(strstr(h_status().message, "motors start only in the home position"));
    assert_false(h_status().at_home);
    h_finish();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_home_arrival_waits_for_the_axes),
        cmocka_unit_test(test_home_cut_short_within_tolerance),
        cmocka_unit_test(test_home_cut_short_far_away),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
