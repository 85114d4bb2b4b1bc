/* test_exact_errors.c -- the friction option and every status of the exact model: bad
 * inputs, parameters outside the model's range, unreachable and singular poses. A failing
 * call returns its status and leaves the torques untouched (never NaN torques). */
#include "tests/dynamics/model_vectors.h"
#include "robot/dynamics.h"

static const double zero[4] = {0.0, 0.0, 0.0, 0.0};

/* MODEL.md friction, defaults tau_c = 0.170, (200, 0.155), (400, 0.265), (628, 0.38). */
static void test_friction_curve(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    assert_true(dyn_friction(&P, 0.0) == 0.0);
    assert_close(dyn_friction(&P, 1e-9), 0.170, 1e-12);           /* Coulomb at once */
    assert_close(dyn_friction(&P, 100.0), 0.170 + 0.0775, 1e-12); /* half of 0.155 */
    assert_close(dyn_friction(&P, 200.0), 0.170 + 0.155, 1e-12);
    assert_close(dyn_friction(&P, 300.0), 0.170 + 0.210, 1e-12);  /* midway 0.155..0.265 */
    assert_close(dyn_friction(&P, 514.0), 0.170 + 0.3225, 1e-12); /* midway 0.265..0.38 */
    assert_close(dyn_friction(&P, 628.0), 0.170 + 0.38, 1e-12);
    assert_close(dyn_friction(&P, 5000.0), 0.170 + 0.38, 1e-12);  /* held above w3 */
    assert_close(dyn_friction(&P, -300.0), -(0.170 + 0.210), 1e-12);
}

/* Friction on adds exactly tau_f(GearRatio * dtheta_i) to axes 1-3, nothing to axis 4. */
static void test_friction_adds_tau_f(void **state)
{
    RobotParameter P;
    double th[4] = {0.3, 0.1, 0.5, 0.2}, dth[4] = {5.0, -12.0, 0.0, 30.0};
    double ddth[4] = {100.0, -50.0, 20.0, 300.0}, t0[4], t1[4];
    int i;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dyn_inverse_dynamics(&P, th, dth, ddth, 0, t0), DYN_OK);
    assert_int_equal(dyn_inverse_dynamics(&P, th, dth, ddth, 1, t1), DYN_OK);
    for (i = 0; i < 3; i++)
        assert_close(t1[i] - t0[i], dyn_friction(&P, P.GearRatio * dth[i]), 1e-13);
    assert_true(t1[2] == t0[2]); /* dtheta_3 = 0: tau_f(0) = 0 */
    assert_true(t1[3] == t0[3]);
}

/* Calls the model and checks the status and that tau was not written; the same for the
 * extended call, whose whole result (torques, lambda, lifted state) must stay untouched. */
static void expect_status(const RobotParameter *P, const double th[4], const double dth[4],
                          const double ddth[4], DynStatus want)
{
    double tau[4] = {7.0, 7.0, 7.0, 7.0};
    DynInverse ex, before;
    int i;
    DynStatus got = dyn_inverse_dynamics(P, th, dth, ddth, 1, tau);
    if (got != want)
        fail_msg("status %d (%s), expected %d (%s)", got, dyn_status_str(got), want,
                 dyn_status_str(want));
    for (i = 0; i < 4; i++)
        assert_true(tau[i] == 7.0);
    memset(&ex, 0x5a, sizeof(ex));
    before = ex;
    assert_int_equal(dyn_inverse_dynamics_ex(P, th, dth, ddth, 1, &ex), want);
    assert_memory_equal(&ex, &before, sizeof(ex));
}

static void test_non_finite_inputs(void **state)
{
    RobotParameter P;
    double bad[4] = {0.0, 0.0, 0.0, 0.0};
    (void)state;
    robot_param_default(&P);
    bad[1] = NAN;
    expect_status(&P, bad, zero, zero, DYN_BAD_INPUT);
    expect_status(&P, zero, bad, zero, DYN_BAD_INPUT);
    expect_status(&P, zero, zero, bad, DYN_BAD_INPUT);
    bad[1] = INFINITY;
    expect_status(&P, zero, bad, zero, DYN_BAD_INPUT);
    bad[1] = -INFINITY;
    expect_status(&P, zero, zero, bad, DYN_BAD_INPUT);
    bad[1] = 0.0;
    bad[3] = NAN; /* the 4th axis too */
    expect_status(&P, bad, zero, zero, DYN_BAD_INPUT);
}

/* Finite but huge rates overflow the quadratic velocity terms. */
static void test_overflow(void **state)
{
    RobotParameter P;
    double fast[4] = {1e200, 1e200, 1e200, 1e200};
    (void)state;
    robot_param_default(&P);
    expect_status(&P, zero, fast, zero, DYN_OVERFLOW);
}

static void test_parameters_out_of_range(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.l3 = -0.8;
    expect_status(&P, zero, zero, zero, DYN_BAD_PARAM);
    robot_param_default(&P);
    P.GearRatio = 0.0;
    expect_status(&P, zero, zero, zero, DYN_BAD_PARAM);
    robot_param_default(&P);
    P.MassTravel = NAN; /* not checked up front: caught on the non-finite result */
    expect_status(&P, zero, zero, zero, DYN_BAD_PARAM);
    robot_param_default(&P);
    P.l4 = NAN; /* the elbow triangle NaN: the kernel's DELTA_NOT_FINITE, blamed on the set */
    expect_status(&P, zero, zero, zero, DYN_BAD_PARAM);
    {
        double M[16], b[4];
        assert_int_equal(dyn_theta_model(&P, zero, zero, M, b), DYN_BAD_PARAM);
    }
}

/* At home |D - A| = 0.6545 + Middleheight - Middle2 = 0.6745 m. */
static void test_shaft_out_of_range(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.Middle11 = 0.3; /* 0.3 + 0.3 < 0.6745: the shaft would come apart */
    P.Middle12 = 0.3;
    expect_status(&P, zero, zero, zero, DYN_SHAFT_RANGE);
    robot_param_default(&P);
    P.Middle11 = 0.7; /* longer than |D - A|: the upper part would hit the plate */
    expect_status(&P, zero, zero, zero, DYN_SHAFT_RANGE);
    robot_param_default(&P);
    P.Middle12 = 0.7;
    expect_status(&P, zero, zero, zero, DYN_SHAFT_RANGE);
}

/* Forearms shorter than the 0.5 m from elbow to plate attachment at home cannot close. */
static void test_unreachable(void **state)
{
    RobotParameter P;
    const double *th = zero;
    (void)state;
    robot_param_default(&P);
    P.l3 = 0.3;
    expect_status(&P, zero, zero, zero, DYN_UNREACHABLE);
    /* Just short of the 0.5 m needed at home (l4r = 0: forearms horizontal there). */
    robot_param_default(&P);
    P.l4r = 0.0;
    P.l3 = 0.499;
    expect_status(&P, th, zero, zero, DYN_UNREACHABLE);
}

/* Forearms all horizontal: dPhi/dp has rows 2 d_i^T with d_i in the xz-plane, det = 0
 * exactly. At home with l4r = 0 and l3 = RAD + l4 - lmitt = 0.5 this is the pose p = 0. */
static void test_singular_constraint_jacobian(void **state)
{
    RobotParameter P;
    double p[3] = {0.0, 0.0, 0.0};
    DynLift L;
    (void)state;
    robot_param_default(&P);
    P.l4r = 0.0;
    P.l3 = P.RAD + P.l4 - P.lmitt;
    P.Middleheight = 0.6; /* keep the shaft in range at p = 0: |D - A| = 0.57 */
    assert_int_equal(dyn_lift_at(&P, zero, p, zero, zero, &L), DYN_SINGULAR);
    /* 1 mm lower (l3 lengthened so the arms still close there) it is regular again. */
    p[1] = -1e-3;
    P.l3 = sqrt(0.5 * 0.5 + 1e-6);
    assert_int_equal(dyn_lift_at(&P, zero, p, zero, zero, &L), DYN_OK);
}

/* The same type-2 singularity reached the way the model meets it, through forward
 * kinematics from theta = 0: there the plate height h = sqrt(h2) turns an ulp of h2 into
 * ~1e-8 m, so det(dPhi/dp)/(2 l3)^3 comes out ~4e-8, not 0 (with lambda ~ 1e8 N/m). The
 * model must still say SINGULAR (before the fix its bound of 1e-9 let this pass as OK). */
static void test_singular_reached_by_forward_kinematics(void **state)
{
    RobotParameter P;
    double M[16], b[4];
    (void)state;
    robot_param_default(&P);
    P.l4r = 0.0;
    P.l3 = P.RAD + P.l4 - P.lmitt;
    P.Middleheight = 0.6;
    expect_status(&P, zero, zero, zero, DYN_SINGULAR);
    assert_int_equal(dyn_theta_model(&P, zero, zero, M, b), DYN_SINGULAR);
}

/* The reduced model in theta has the same exits; M_theta and b untouched on failure. */
static void test_theta_model_statuses(void **state)
{
    RobotParameter P;
    double M[16], b[4], bad[4] = {0.0, NAN, 0.0, 0.0};
    int i;
    (void)state;
    for (i = 0; i < 16; i++)
        M[i] = 7.0;
    b[0] = 7.0;
    robot_param_default(&P);
    assert_int_equal(dyn_theta_model(&P, bad, zero, M, b), DYN_BAD_INPUT);
    assert_int_equal(dyn_theta_model(&P, zero, bad, M, b), DYN_BAD_INPUT);
    P.l3 = 0.3;
    assert_int_equal(dyn_theta_model(&P, zero, zero, M, b), DYN_UNREACHABLE);
    robot_param_default(&P);
    P.Middle11 = P.Middle12 = 0.3;
    assert_int_equal(dyn_theta_model(&P, zero, zero, M, b), DYN_SHAFT_RANGE);
    robot_param_default(&P);
    P.GearRatio = -1.0;
    assert_int_equal(dyn_theta_model(&P, zero, zero, M, b), DYN_BAD_PARAM);
    for (i = 0; i < 16; i++)
        assert_true(M[i] == 7.0);
    assert_true(b[0] == 7.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_friction_curve),
        cmocka_unit_test(test_friction_adds_tau_f),
        cmocka_unit_test(test_non_finite_inputs),
        cmocka_unit_test(test_overflow),
        cmocka_unit_test(test_parameters_out_of_range),
        cmocka_unit_test(test_shaft_out_of_range),
        cmocka_unit_test(test_unreachable),
        cmocka_unit_test(test_singular_constraint_jacobian),
        cmocka_unit_test(test_singular_reached_by_forward_kinematics),
        cmocka_unit_test(test_theta_model_statuses),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
