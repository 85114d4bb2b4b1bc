/* test_main1_move.c -- Main1's move-to-position state machine (thesis 7.1) under the runtime
 * with the real axis layer and ideal drives (main1_harness.h): motors on in the order of 8.3,
 * STATE_WAIT -> STATE_CHECK_WORKSPACE -> STATE_MOVING -> STATE_WAIT reaching the target at
 * tf, a workspace refusal that moves nothing and needs a reset, homing, a stop, a command
 * while moving refused with its reason. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "robot/kinematics.h"
#include "tests/main1/main1_harness.h"

/* 9.6.1's target and acceleration (MODEL.md reference move thesis-80). */
static const double target[3] = {-0.1, -0.75, 0.3};
#define ACC 80.0

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

static void home_pose(double p[3])
{
    RobotParameter P;
    robot_param_default(&P);
    const double zero[3] = {0.0, 0.0, 0.0};
    KinInfo info;
    assert_int_equal(kin_forward(&P, zero, p, &info), KIN_OK);
}

/* 8.3 through the axis layer: axis 1 powered before the others; every axis homed, cyclic. */
static void test_motors_on_axis_1_first(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    uint64_t first_on[AXIS_COUNT] = {0};
    MainReply r = h_code(CMD_MOTORS_ON);
    assert_true(r.accepted);
    for (int k = 0; k < 2500 && !h_status().motors_on; k++) {
        h_cycle();
        for (int i = 0; i < AXIS_COUNT; i++)
            if (!first_on[i] && h_axis(i).power_on)
                first_on[i] = H.cycle;
    }
    assert_true(h_status().motors_on);
    for (int i = 1; i < AXIS_COUNT; i++)
        assert_true(first_on[0] < first_on[i]);
    for (int i = 0; i < AXIS_COUNT; i++) {
        AxisState s = h_axis(i);
        assert_true(s.homed && s.cyclic_active && !s.error);
    }
    assert_int_equal(h_errors().count, 0);   /* no start refusal on the way */
    h_finish();
}

/* A move: every point checked before any axis moves (the set positions stay at home during
 * STATE_CHECK_WORKSPACE), STATE_MOVING for ceil(tf / T) cycles with tf of 5.1, the set TCP
 * exactly the target at tf, the actual TCP from FK of the drives' angles on it after the
 * drives settle. */
static void test_move_reaches_target_at_tf(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    double home[3];
    home_pose(home);
    MainReply r = h_move(target[0], target[1], target[2], ACC);
    assert_true(r.accepted);
    assert_string_equal(r.reason, "");
    assert_int_equal(h_status().state, STATE_CHECK_WORKSPACE);
    int checking = 0;
    while (h_status().state == STATE_CHECK_WORKSPACE) {
        for (int i = 0; i < 3; i++)
            assert_true(H.drv[i].pos == 0.0);    /* nothing moves while checking */
        h_cycle();
        checking++;
    }
    assert_true(checking >= 1);
    assert_int_equal(h_status().state, STATE_MOVING);
    double d = dist3(home, target);
    double tf = sqrt(10.0 * d * sqrt(3.0) / (3.0 * ACC));   /* thesis 5.1 */
    /* one set value per cycle at t = T, 2T, ..., the last at tf: ceil(tf / T) of them, the
     * last in the cycle that returns to STATE_WAIT */
    int samples = h_until_state(STATE_WAIT, 10000);
    assert_int_equal(samples, (int)ceil(tf / H_T - 1e-9));
    MainStatus s = h_status();
    assert_true(fabs(s.t_path - tf) < 1e-12);
    /* 1e-9 m: the quintic ends exactly at p1; IK then FK of the set angles round-trip */
    assert_true(dist3(s.p_set, target) < 1e-9);
    h_cycles(50);   /* 20 ms = 20 drive time constants + 2 bus delays */
    s = h_status();
    /* 1e-7 m: the drives' lag after 20 tau is e^-20 ~ 2e-9 of a last step of < 0.1 mm */
    assert_true(dist3(s.p_act, target) < 1e-7);
    assert_true(s.pos_error < 1e-7);
    assert_false(s.at_home);
    h_finish();
}

/* A path out of the workspace: refused in STATE_CHECK_WORKSPACE before any axis moves, a
 * message (status, error list) that needs a reset; then a valid move is taken. */
static void test_workspace_refusal_needs_reset(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    MainReply r = h_move(0.0, -1.2, 0.0, ACC);   /* far below WorkspaceYMin */
    assert_true(r.accepted);                     /* the check runs after the handshake */
    h_until_state(STATE_WAIT, 1000);
    MainStatus s = h_status();
    assert_true(s.refused);
    assert_non_null(strstr(s.message, "path outside the workspace"));
    for (int i = 0; i < AXIS_COUNT; i++)
        assert_true(H.drv[i].pos == 0.0);        /* nothing moved */
    h_cycles(2);
    ErrorList l = h_errors();
    assert_true(l.count >= 1);
    assert_non_null(strstr(l.entry[0].text, "path outside the workspace"));
    assert_string_equal(l.entry[0].source, "Main1");
    r = h_move(target[0], target[1], target[2], ACC);
    assert_false(r.accepted);
    assert_string_equal(r.reason, "the last path left the workspace: reset first");
    r = h_code(CMD_RESET);
    assert_true(r.accepted);
    assert_false(h_status().refused);
    r = h_move(target[0], target[1], target[2], ACC);
    assert_true(r.accepted);
    h_until_state(STATE_MOVING, 1000);
    h_until_state(STATE_WAIT, 10000);
    assert_true(dist3(h_status().p_set, target) < 1e-9);
    h_finish();
}

/* Homing is a move to the home pose (theta = 0): it ends there with at_home set. */
static void test_homing(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    assert_true(h_status().at_home);
    assert_true(h_move(target[0], target[1], target[2], ACC).accepted);
    h_until_state(STATE_WAIT, 10000);
    assert_false(h_status().at_home);
    MainReply r = h_send((MainCommand){.code = CMD_HOME, .acc = 50.0}, 10);
    assert_true(r.accepted);
    assert_int_equal(h_status().state, STATE_CHECK_WORKSPACE);
    h_until_state(STATE_MOVING, 1000);
    h_until_state(STATE_WAIT, 10000);
    MainStatus s = h_status();
    assert_true(s.at_home);
    for (int i = 0; i < 3; i++)
        assert_true(fabs(s.theta[i]) < 1e-9);   /* IK of FK(0): 1e-9 rad */
    h_finish();
}

/* A command while moving is refused with its reason and changes nothing; a stop ends the
 * move along its line (STATE_STOPPING) short of the target, the speed continuous. */
static void test_busy_refusal_and_stop(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    double home[3];
    home_pose(home);
    assert_true(h_move(target[0], target[1], target[2], ACC).accepted);
    h_until_state(STATE_MOVING, 1000);
    h_cycles(60);   /* 24 ms into a ~110 ms move: near its peak speed */
    MainReply r = h_move(0.0, -0.8, 0.0, ACC);
    assert_false(r.accepted);
    assert_string_equal(r.reason, "busy in STATE_MOVING: stop first");
    r = h_send((MainCommand){.code = CMD_JOG_LINE, .dir = {1, 0, 0}, .speed = 0.1, .acc = 1.0}, 10);
    assert_false(r.accepted);
    MainStatus before = h_status();
    double v0 = sqrt(before.v_set[0] * before.v_set[0] + before.v_set[1] * before.v_set[1] +
                     before.v_set[2] * before.v_set[2]);
    r = h_code(CMD_STOP);
    assert_true(r.accepted);
    MainStatus s = h_status();
    assert_int_equal(s.state, STATE_STOPPING);
    double v1 = sqrt(s.v_set[0] * s.v_set[0] + s.v_set[1] * s.v_set[1] + s.v_set[2] * s.v_set[2]);
    /* one cycle of at most ACC: the speed changes by <= ACC T (the stop keeps it continuous) */
    assert_true(fabs(v1 - v0) <= ACC * H_T + 1e-12);
    h_until_state(STATE_WAIT, 10000);
    s = h_status();
    assert_true(dist3(s.p_set, target) > 0.01);          /* stopped short */
    /* on the line home -> target: distance to it below 1e-9 m */
    double e[3], w[3], t = 0.0, dd = dist3(home, target);
    for (int i = 0; i < 3; i++) {
        e[i] = (target[i] - home[i]) / dd;
        t += (s.p_set[i] - home[i]) * e[i];
    }
    for (int i = 0; i < 3; i++)
        w[i] = home[i] + t * e[i];
    assert_true(dist3(w, s.p_set) < 1e-9);
    assert_true(h_move(target[0], target[1], target[2], ACC).accepted);   /* takes again */
    h_finish();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_motors_on_axis_1_first),
        cmocka_unit_test(test_move_reaches_target_at_tf),
        cmocka_unit_test(test_workspace_refusal_needs_reset),
        cmocka_unit_test(test_homing),
        cmocka_unit_test(test_busy_refusal_and_stop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
