/* test_exact_vectors.c -- the exact model against the MODEL.md test vectors (an independent
 * implementation of the page, default parameters) and the static holding torques at home. */
#include "tests/dynamics/model_vectors.h"
#include "robot/dynamics.h"
#include "robot/kinematics.h"

/* MODEL.md: "a correct implementation matches them to 1e-9 relative". Relative to the
 * vector's largest torque, since single components may be ~0 (axis 4 at rest). */
#define VECTOR_RTOL 1e-9

static void test_inverse_dynamics_vectors(void **state)
{
    MvRecord rec[MV_MAX];
    RobotParameter P;
    int n, k, i, with_friction = 0;
    (void)state;
    robot_param_default(&P);
    n = mv_load(rec, MV_MAX);
    if (n < 0)
        fail_msg("cannot read %s (set MODEL_VECTORS)", MV_PATH_DEFAULT);
    assert_int_equal(n, mv_count()); /* every record of the file parsed (it holds 7) */
    assert_true(n >= 7);
    for (k = 0; k < n; k++) {
        double tau[4], scale = 0.0;
        assert_int_equal(dyn_inverse_dynamics(&P, rec[k].theta, rec[k].dtheta, rec[k].ddtheta,
                                              rec[k].friction, tau), DYN_OK);
        for (i = 0; i < 4; i++)
            scale = fmax(scale, fabs(rec[k].tau[i]));
        for (i = 0; i < 4; i++)
            assert_close(tau[i], rec[k].tau[i], VECTOR_RTOL * scale);
        with_friction += rec[k].friction;
    }
    assert_true(with_friction > 0); /* the friction option is covered by the vectors too */
}

/* MODEL.md: at rest in home the holding torques of axes 1-3 are equal (the three arms are
 * the same, 120 degrees apart) and negative (they lift against gravity); axis 4 carries no
 * gravity load (its axis is vertical). Equality to 1e-12 relative: rounding only. */
static void test_home_rest(void **state)
{
    static const double zero[4] = {0.0, 0.0, 0.0, 0.0};
    RobotParameter P;
    double tau[4];
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dyn_inverse_dynamics(&P, zero, zero, zero, 0, tau), DYN_OK);
    assert_true(tau[0] < 0.0);
    assert_close(tau[1], tau[0], 1e-12 * fabs(tau[0]));
    assert_close(tau[2], tau[0], 1e-12 * fabs(tau[0]));
    assert_close(tau[3], 0.0, 1e-15);
    /* Friction is zero at rest (tau_f(0) = 0). */
    {
        double tf[4];
        int i;
        assert_int_equal(dyn_inverse_dynamics(&P, zero, zero, zero, 1, tf), DYN_OK);
        for (i = 0; i < 4; i++)
            assert_true(tf[i] == tau[i]);
    }
}

/* Virtual work: an extra payload dm at the TCP adds dm*g*dy to the potential, so for a
 * symmetric move of the three arms the holding torque of each changes by
 * dm*g*(dy/dtheta_sym)/3 on the arm side, divided by GearRatio on the motor side. dy/dtheta
 * by a central difference of kin_forward, h = 1e-6: truncation ~h^2 = 1e-12, rounding
 * ~1e-16/h = 1e-10 relative; 1e-7 relative leaves margin. */
static void test_home_payload_virtual_work(void **state)
{
    static const double zero[4] = {0.0, 0.0, 0.0, 0.0};
    const double h = 1e-6, dm = 1.0;
    double up[3] = {h, h, h}, down[3] = {-h, -h, -h}, pu[3], pd[3], t0[4], t1[4], dydth, want;
    RobotParameter P;
    int i;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(kin_forward(&P, up, pu, NULL), KIN_OK);
    assert_int_equal(kin_forward(&P, down, pd, NULL), KIN_OK);
    dydth = (pu[1] - pd[1]) / (2.0 * h);
    assert_int_equal(dyn_inverse_dynamics(&P, zero, zero, zero, 0, t0), DYN_OK);
    P.MassLoad += dm;
    assert_int_equal(dyn_inverse_dynamics(&P, zero, zero, zero, 0, t1), DYN_OK);
    want = dm * ROBOT_GRAVITY * dydth / 3.0 / P.GearRatio;
    assert_true(want < 0.0); /* theta positive lowers the plate */
    for (i = 0; i < 3; i++)
        assert_close(t1[i] - t0[i], want, 1e-7 * fabs(want));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_inverse_dynamics_vectors),
        cmocka_unit_test(test_home_rest),
        cmocka_unit_test(test_home_payload_virtual_work),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
