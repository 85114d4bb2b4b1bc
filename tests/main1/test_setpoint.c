/* test_setpoint.c -- Main1's set values (tasks/main/setpoint.h) against the robot library's
 * own inverse kinematics (kin_joint_acceleration): the same angles, rates and accelerations
 * on every sample of the four MODEL.md reference moves, the limits refused, the rest set
 * consistent, and the cos/sin form of the rates refusing bad input. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "robot/kinematics.h"
#include "robot/path.h"
#include "robot/path_workspace.h"
#include "tasks/main/setpoint.h"
#include "tests/support/dynmodel_moves.h"
#include "tests/support/reference.h"

/* Both compute the arm angle from the same p in ~20 roundings of quantities of order 1
 * (setpoint: algebraic cos/sin, then atan2; kin_inverse: atan2, asin, cos, sin, atan2): each
 * to ~1e-16 rad, so 1e-13 rad is a factor ~100 above the sum of their errors and far below
 * anything physical (a motor count is 9.6e-5 rad). The rates divide by s . E', which at
 * the reference poses is no smaller than ~1e-2 of its scale: relative 1e-11 of each vector's
 * largest value. */
#define THETA_TOL_RAD 1e-13
#define RATE_RTOL 1e-11

static double max_abs3(const double v[3])
{
    return fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));
}

static void expect_same_set(const RobotParameter *P, PathWsFast *f, ArmCsMemo *m,
                            const PathSample *s, double *worst_theta)
{
    double th[3], dth[3], ddth[3];
    KinInfo info;
    JointSet js;
    assert_int_equal(kin_joint_acceleration(P, s->p, s->v, s->a, th, dth, ddth, &info), KIN_OK);
    assert_int_equal(setpoint_from_sample(f, m, s, 0.25, &js), KIN_OK);
    double vs = fmax(max_abs3(dth), 1e-300), as = fmax(max_abs3(ddth), 1e-300);
    for (int i = 0; i < 3; i++) {
        *worst_theta = fmax(*worst_theta, fabs(js.theta[i] - th[i]));
        assert_true(fabs(js.theta[i] - th[i]) <= THETA_TOL_RAD);
        assert_true(fabs(js.dtheta[i] - dth[i]) <= RATE_RTOL * vs);
        assert_true(fabs(js.ddtheta[i] - ddth[i]) <= RATE_RTOL * as);
        /* the cos/sin kept for the exact model are those of the angle */
        assert_true(fabs(js.cs[i] - cos(js.theta[i])) <= 1e-15);
        assert_true(fabs(js.sn[i] - sin(js.theta[i])) <= 1e-15);
    }
    assert_true(js.theta[3] == 0.25 && js.dtheta[3] == 0.0 && js.ddtheta[3] == 0.0);
}

/* The default set, its fast test and an empty memo, as MainCore holds them. */
typedef struct Rig {
    RobotParameter P;
    PathWsFast f;
    ArmCsMemo m;
} Rig;

static void rig_init(Rig *r)
{
    robot_param_default(&r->P);
    path_ws_fast_init(&r->f, &r->P);
    setpoint_memo_clear(&r->m);
}

static void test_reference_moves(void **state)
{
    static const DynMoveId moves[] = {DYN_MOVE_PTP80, DYN_MOVE_PTP100, DYN_MOVE_PTP160,
                                      DYN_MOVE_CIRCLE};
    (void)state;
    Rig r;
    rig_init(&r);
    for (size_t k = 0; k < sizeof moves / sizeof moves[0]; k++) {
        DynMove mv;
        double worst = 0.0;
        int n = 0;
        assert_int_equal(dynmodel_move_init(&mv, moves[k], &r.P, 0.0), 0);
        for (double t = 0.0; t <= mv.t_end; t += REF_CYCLE_S, n++) {
            PathSample s;
            assert_int_equal(path_eval(&mv.seg, t, &s), PATH_OK);
            expect_same_set(&r.P, &r.f, &r.m, &s, &worst);
        }
        print_message("%-40s %5d samples, max |dtheta| %.1e rad\n", dynmodel_move_name(moves[k]),
                      n, worst);
        assert_true(n > 100);
    }
}

/* A set value the border check's memo served is the same as one computed afresh. */
static void test_memo_gives_the_same_set(void **state)
{
    (void)state;
    Rig r;
    rig_init(&r);
    PathSample s = {0.0, {0.1, -0.8, -0.2}, {0.3, 0.1, -0.2}, {1.0, 2.0, 3.0}};
    JointSet a, b;
    assert_int_equal(setpoint_from_sample(&r.f, &r.m, &s, 0.0, &a), KIN_OK);
    double c[3], sn[3];
    assert_int_equal(setpoint_arm_cs(&r.f, &r.m, s.p, c, sn), KIN_OK);   /* the check keeps it */
    assert_int_equal(setpoint_from_sample(&r.f, &r.m, &s, 0.0, &b), KIN_OK);
    assert_memory_equal(&a, &b, sizeof a);
    /* a stale entry is not used for another point */
    PathSample s2 = s;
    s2.p[0] = 0.1000001;
    assert_int_equal(setpoint_from_sample(&r.f, &r.m, &s2, 0.0, &b), KIN_OK);
    assert_true(b.theta[0] != a.theta[0] || b.theta[1] != a.theta[1] ||
                b.theta[2] != a.theta[2]);
}

static void test_refusals_leave_the_set(void **state)
{
    (void)state;
    Rig r;
    rig_init(&r);
    JointSet js, before;
    memset(&js, 0x5a, sizeof js);
    before = js;
    PathSample far = {0.0, {3.0, -0.8, 0.0}, {0, 0, 0}, {0, 0, 0}};
    assert_int_equal(setpoint_from_sample(&r.f, &r.m, &far, 0.0, &js), KIN_UNREACHABLE);
    assert_memory_equal(&js, &before, sizeof js);
    /* inside the reach, but an arm beyond ThetaMax: narrow the limits around home */
    RobotParameter Q = r.P;
    Q.ThetaMin = -0.1;
    Q.ThetaMax = 0.1;
    path_ws_fast_init(&r.f, &Q);
    PathSample low = {0.0, {0.0, -1.0, 0.0}, {0, 0, 0}, {0, 0, 0}};
    assert_int_equal(setpoint_from_sample(&r.f, &r.m, &low, 0.0, &js), KIN_OUTSIDE_LIMITS);
    assert_memory_equal(&js, &before, sizeof js);
    PathSample nan = {0.0, {NAN, -0.8, 0.0}, {0, 0, 0}, {0, 0, 0}};
    assert_int_not_equal(setpoint_from_sample(&r.f, &r.m, &nan, 0.0, &js), KIN_OK);
    assert_memory_equal(&js, &before, sizeof js);
}

static void test_rest_set_and_rates_input(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    const double theta[4] = {0.3, -0.2, 0.1, 1.5};
    JointSet js;
    setpoint_at_rest(theta, &js);
    for (int i = 0; i < 3; i++) {
        assert_true(js.cs[i] == cos(theta[i]) && js.sn[i] == sin(theta[i]));
        assert_true(js.dtheta[i] == 0.0 && js.ddtheta[i] == 0.0);
    }
    assert_true(js.theta[3] == 1.5);
    double c[3] = {1, 1, 1}, s[3] = {0, 0, 0}, p[3], v[3] = {0.1, 0, 0}, a[3] = {0, 0, 0};
    double dth[3], ddth[3];
    KinInfo info;
    const double zero[3] = {0, 0, 0};
    assert_int_equal(kin_forward(&P, zero, p, &info), KIN_OK);
    assert_int_equal(kin_joint_acceleration_cs(&P, c, s, p, v, a, dth, ddth, &info), KIN_OK);
    v[1] = INFINITY;
    assert_int_equal(kin_joint_acceleration_cs(&P, c, s, p, v, a, dth, ddth, &info),
                     KIN_BAD_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_moves),
        cmocka_unit_test(test_memo_gives_the_same_set),
        cmocka_unit_test(test_refusals_leave_the_set),
        cmocka_unit_test(test_rest_set_and_rates_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
