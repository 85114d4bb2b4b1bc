/* test_initial.c -- Initial and Jacobian (generated/delta_initial.c, delta_jacobian.c via
 * robot/dynmodel.c): a consistent state at home and at any rest pose, checked against
 * the physics (symmetry, the principle of virtual work on the model's potential energy,
 * the static force balance of the plate) and against the hand-written kinematics; the
 * state after a parameter edit; every error status. */
#include "tests/dynmodel/dynmodel_check.h"
#include "generated/delta_model.h"
#include "generated/delta_jacobian.h"
#include "robot/kinematics.h"

/* |Phi| of a polished pose: Phi = |d|^2 - l3^2 with l3^2 = 0.64 m^2 has an ulp of 1.1e-16;
 * a handful of roundings in |d|^2 stay below 1e-15, 1e-14 leaves a decade of margin. */
#define RES_ROUNDING 1e-14

/* Potential energy V(theta) on the constraint manifold: p by closed-form kinematics. */
static double potential_at(const RobotParameter *P, const double th[4])
{
    double q[7], qd[7] = {0}, E[2];
    int i;
    for (i = 0; i < 4; i++)
        q[i] = th[i];
    assert_int_equal(kin_forward(P, th, q + 4, NULL), KIN_OK);
    delta_energy(P, q, qd, E);
    return E[1];
}

/* V(theta, p) off the manifold, for the force balance of the plate. */
static double potential_q(const RobotParameter *P, const double q[7])
{
    double qd[7] = {0}, E[2];
    delta_energy(P, q, qd, E);
    return E[1];
}

/* Virtual work at rest: the arm-side holding torque of axis j is dV/dtheta_j along the
 * constraint. Central differences with eps = 1e-6 rad: truncation eps^2 V'''/6 ~ 1e-11,
 * rounding |V| 1e-16 / eps ~ 1e-9 N m for |V| ~ 10 J, so 1e-7 N m arm side (holding
 * torques are ~3 N m arm side) is a safe bound that a wrong torque misses by far. */
static void check_virtual_work(const RobotParameter *P, const double th[4],
                               const DynModelOutput *o)
{
    const double eps = 1e-6;
    int j;
    for (j = 0; j < 4; j++) {
        double tp[4], tm[4], r = j < 3 ? P->GearRatio : P->GearRatioAxis4;
        memcpy(tp, th, sizeof(tp));
        memcpy(tm, th, sizeof(tm));
        tp[j] += eps;
        tm[j] -= eps;
        assert_close(o->tau[j] * r, (potential_at(P, tp) - potential_at(P, tm)) / (2 * eps),
                     1e-7);
    }
}

/* The plate rows at rest: Phi_p^T lambda = dV/dp (the forearm forces carry the weight the
 * plate side of the model sees). Same differencing budget as above, in N. */
static void check_plate_balance(const RobotParameter *P, const double th[4],
                                const DynModelState *s)
{
    const double eps = 1e-6;
    double q[7], phi[3], phi_q[21];
    int i, j;
    for (i = 0; i < 4; i++)
        q[i] = th[i];
    for (i = 0; i < 3; i++)
        q[4 + i] = s->p[i];
    delta_constraint(P, q, phi, phi_q);
    for (j = 0; j < 3; j++) {
        double qp[7], qm[7], force = 0.0;
        memcpy(qp, q, sizeof(qp));
        memcpy(qm, q, sizeof(qm));
        qp[4 + j] += eps;
        qm[4 + j] -= eps;
        for (i = 0; i < 3; i++)
            force += phi_q[7 * i + 4 + j] * s->lambda[i];
        assert_close(force, (potential_q(P, qp) - potential_q(P, qm)) / (2 * eps), 1e-7);
    }
}

static void test_home(void **state)
{
    RobotParameter P;
    DynModelState s;
    DynModelOutput o;
    double tau[4];
    int i;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_OK);
    assert_int_equal(s.initialised, 1);
    /* MODEL.md: home plate at (0, -0.6545, 0), given to 4 decimals. */
    assert_close(s.p[0], 0.0, 1e-15);
    assert_close(s.p[1], -0.6545, 5e-5);
    assert_close(s.p[2], 0.0, 1e-15);
    assert_below(o.residual, RES_ROUNDING);
    for (i = 0; i < 3; i++)
        assert_true(s.dp[i] == 0.0);
    /* Three-fold symmetry: equal forces and torques; MODEL.md: holding torques negative.
     * Gravity does no work on th4 (nothing's height depends on it): tau4 = 0. */
    assert_close(s.lambda[1], s.lambda[0], 1e-12 * fabs(s.lambda[0]));
    assert_close(s.lambda[2], s.lambda[0], 1e-12 * fabs(s.lambda[0]));
    assert_true(o.tau[0] < 0.0);
    assert_close(o.tau[1], o.tau[0], 1e-13);
    assert_close(o.tau[2], o.tau[0], 1e-13);
    assert_close(o.tau[3], 0.0, 1e-15);
    /* The exact model (closed-form kinematics, no integration) holds with the same torque:
     * two evaluations of one model, equal to rounding. */
    assert_int_equal(dyn_inverse_dynamics(&P, check_zero, check_zero, check_zero, 0, tau),
                     DYN_OK);
    for (i = 0; i < 4; i++)
        assert_close(o.tau[i], tau[i], 1e-12);
    check_virtual_work(&P, check_zero, &o);
    check_plate_balance(&P, check_zero, &s);
}

/* A grid over the joint box where the default geometry is reachable, th4 varied too. */
static void test_rest_poses(void **state)
{
    RobotParameter P;
    int a, b, c;
    (void)state;
    robot_param_default(&P);
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++)
            for (c = 0; c < 3; c++) {
                double th[4] = {-0.2 + 0.45 * a, -0.2 + 0.45 * b, 0.1 + 0.35 * c,
                                -1.0 + 0.9 * (a + b + c) / 3.0};
                double tau[4];
                DynModelState s;
                DynModelOutput o;
                int i;
                assert_int_equal(dynmodel_initial(&P, &s, th, check_zero, check_zero, &o),
                                 DYNMODEL_OK);
                assert_below(o.residual, RES_ROUNDING);
                assert_int_equal(dyn_inverse_dynamics(&P, th, check_zero, check_zero, 0, tau),
                                 DYN_OK);
                for (i = 0; i < 4; i++)
                    assert_close(o.tau[i], tau[i], 1e-11);
                check_virtual_work(&P, th, &o);
                check_plate_balance(&P, th, &s);
            }
}

/* An HMI edit at rest: Initial with the new set is consistent with the new geometry and
 * holds with the exact model's torque for that set. */
static void test_parameter_edit_at_rest(void **state)
{
    RobotParameter P;
    DynModelState s;
    DynModelOutput o;
    double th[4] = {0.2, 0.35, 0.05, 0.4}, tau[4];
    int i;
    (void)state;
    robot_param_default(&P);
    P.MassTravel = 1.5;
    P.MassLoad = 0.8;
    P.l3 = 0.85;
    P.lmitt = 0.06;
    assert_int_equal(dynmodel_initial(&P, &s, th, check_zero, check_zero, &o), DYNMODEL_OK);
    assert_below(o.residual, RES_ROUNDING);
    assert_int_equal(dyn_inverse_dynamics(&P, th, check_zero, check_zero, 0, tau), DYN_OK);
    for (i = 0; i < 4; i++)
        assert_close(o.tau[i], tau[i], 1e-11);
    check_virtual_work(&P, th, &o);
    check_plate_balance(&P, th, &s);
}

/* Initial while moving: p, dp of the kinematics, the exact model's torques. */
static void test_initial_moving(void **state)
{
    RobotParameter P;
    DynModelState s;
    DynModelOutput o;
    double p[3] = {0.12, -0.78, -0.2}, v[3] = {1.5, -0.4, 0.9}, a[3] = {-30.0, 12.0, 55.0};
    double th[4], dth[4], ddth[4], tau[4];
    int i;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(kin_joint_acceleration(&P, p, v, a, th, dth, ddth, NULL), KIN_OK);
    th[3] = 0.3;
    dth[3] = 4.0;
    ddth[3] = -60.0;
    assert_int_equal(dynmodel_initial(&P, &s, th, dth, ddth, &o), DYNMODEL_OK);
    for (i = 0; i < 3; i++) {
        assert_close(s.p[i], p[i], 1e-12);   /* metres: round trip through IK and FK */
        assert_close(s.dp[i], v[i], 1e-10);  /* m/s, |v| ~ 2 */
        assert_close(o.ddp[i], a[i], 1e-8);  /* m/s^2, |a| ~ 60 */
    }
    assert_int_equal(dyn_inverse_dynamics(&P, th, dth, ddth, 0, tau), DYN_OK);
    for (i = 0; i < 4; i++)
        assert_close(o.tau[i], tau[i], 1e-10);
}

/* The generated Jacobian against the hand-written kinematics (robot/kinematics.c):
 * plate velocity back from the joint rates the inverse gave, and the DAE's plate
 * acceleration (dynmodel_evaluate, unstabilised) back from the joint accelerations. */
static void test_jacobian_round_trip(void **state)
{
    RobotParameter P;
    int k;
    (void)state;
    robot_param_default(&P);
    for (k = 0; k < 20; k++) {
        double ang = 0.7 * k, rad = 0.02 * k;
        double p[3] = {rad * sin(ang), -0.62 - 0.015 * k, rad * cos(ang)};
        double v[3] = {cos(k), 0.5 * sin(2.0 * k), -0.8}, a[3] = {40.0 * sin(k), -25.0, 10.0};
        double th[4], dth[4], ddth[4], J[9], dp[3];
        DynModelOutput o;
        int i, j;
        assert_int_equal(kin_joint_acceleration(&P, p, v, a, th, dth, ddth, NULL), KIN_OK);
        th[3] = dth[3] = ddth[3] = 0.0;
        assert_int_equal(delta_jacobian_velocity(&P, th, dth, p, J, dp), DELTA_OK);
        assert_int_equal(dynmodel_evaluate(&P, 0.0, 0.0, th, dth, ddth, p, v, &o), DYNMODEL_OK);
        for (i = 0; i < 3; i++) {
            double Jw = 0.0;
            for (j = 0; j < 3; j++)
                Jw += J[3 * i + j] * dth[j];
            assert_close(dp[i], v[i], 1e-10);
            assert_close(Jw, dp[i], 1e-12);
            assert_close(o.ddp[i], a[i], 1e-8);
        }
    }
}

/* The plate level with the elbows (all forearms horizontal, Phi_p of rank 2): the
 * generated Jacobian says DELTA_SINGULAR rather than return a meaningless J. */
static void test_jacobian_singular(void **state)
{
    RobotParameter P;
    double p[3] = {0.0, 0.0, 0.0}, J[9], dp[3];
    (void)state;
    robot_param_default(&P);
    p[1] = -P.l4r; /* elbow height at theta = 0 */
    assert_int_equal(delta_jacobian_velocity(&P, check_zero, check_zero, p, J, dp),
                     DELTA_SINGULAR);
}

static void test_initial_input_errors(void **state)
{
    RobotParameter P;
    DynModelState s;
    double th[4] = {0.1, 0.2, 0.3, 0.0}, bad[4] = {0.1, 0.2, 0.3, 0.0};
    (void)state;
    robot_param_default(&P);
    bad[1] = NAN;
    assert_int_equal(dynmodel_initial(&P, &s, bad, check_zero, check_zero, NULL),
                     DYNMODEL_BAD_INPUT);
    bad[1] = 0.2;
    bad[3] = INFINITY;
    assert_int_equal(dynmodel_initial(&P, &s, th, bad, check_zero, NULL),
                     DYNMODEL_BAD_INPUT);
    assert_int_equal(dynmodel_initial(&P, &s, th, check_zero, bad, NULL),
                     DYNMODEL_BAD_INPUT);
}

/* A zero divisor, a NaN mass (not divided by, but no consistent state either) and an
 * infinite length of the closed-form pose: BAD_PARAM. */
static void test_initial_param_errors(void **state)
{
    RobotParameter P;
    DynModelState s;
    double th[4] = {0.1, 0.2, 0.3, 0.0};
    int k;
    (void)state;
    for (k = 0; k < 3; k++) {
        robot_param_default(&P);
        if (k == 0)
            P.GearRatio = 0.0;
        else if (k == 1)
            P.MassLoad = NAN;
        else
            P.lmitt = INFINITY;
        assert_int_equal(dynmodel_initial(&P, &s, th, check_zero, check_zero, NULL),
                         DYNMODEL_BAD_PARAM);
    }
}

/* No pose: forearms too short to close, or a shaft too short for the plate (at most
 * 0.4 m, the plate is ~0.7 m down): OUT_OF_RANGE. Forearms 1e-14 m longer than the
 * horizontal reach at home (tests/dynamics/test_exact_errors.c): the plate ~1e-7 m below
 * the elbows' plane, sigma ~5e-7, a type-2 singularity for every practical purpose. */
static void test_initial_pose_errors(void **state)
{
    RobotParameter P;
    DynModelState s;
    double th[4] = {0.1, 0.2, 0.3, 0.0};
    (void)state;
    robot_param_default(&P);
    P.l3 = 0.1;
    assert_int_equal(dynmodel_initial(&P, &s, th, check_zero, check_zero, NULL),
                     DYNMODEL_OUT_OF_RANGE);
    robot_param_default(&P);
    P.Middle11 = P.Middle12 = 0.2;
    assert_int_equal(dynmodel_initial(&P, &s, th, check_zero, check_zero, NULL),
                     DYNMODEL_OUT_OF_RANGE);
    robot_param_default(&P);
    P.l4r = 0.0;
    P.l3 = P.RAD + P.l4 - P.lmitt + 1e-14;
    P.Middleheight = 0.6;
    assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, NULL),
                     DYNMODEL_SINGULAR);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_home),
        cmocka_unit_test(test_rest_poses),
        cmocka_unit_test(test_parameter_edit_at_rest),
        cmocka_unit_test(test_initial_moving),
        cmocka_unit_test(test_jacobian_round_trip),
        cmocka_unit_test(test_jacobian_singular),
        cmocka_unit_test(test_initial_input_errors),
        cmocka_unit_test(test_initial_param_errors),
        cmocka_unit_test(test_initial_pose_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
