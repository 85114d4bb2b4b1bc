/* test_theta_model.c -- the reduced model in theta that the plant integrates:
 * M_theta symmetric positive definite, M_theta ddtheta + b equal to the inverse dynamics,
 * and M_theta consistent with the generated kinetic energy. */
#include "tests/dynamics/model_vectors.h"
#include "generated/delta_model.h"
#include "robot/dynamics.h"
#include "tests/dynamics/trajectory.h"

#define N_STATES 60

/* Cholesky succeeds iff A (4x4, symmetric) is positive definite. */
static int cholesky_ok(const double A[16])
{
    double L[16] = {0};
    int i, j, k;
    for (i = 0; i < 4; i++)
        for (j = 0; j <= i; j++) {
            double s = A[4 * i + j];
            for (k = 0; k < j; k++)
                s -= L[4 * i + k] * L[4 * j + k];
            if (i == j) {
                if (!(s > 0.0))
                    return 0;
                L[4 * i + i] = sqrt(s);
            } else {
                L[4 * i + j] = s / L[4 * j + j];
            }
        }
    return 1;
}

/* M_theta = T^T M T is symmetric up to rounding of its 7x7 sums: 1e-12 of its largest
 * entry. */
static void test_mass_matrix_spd(void **state)
{
    RobotParameter P;
    int n, i, j;
    (void)state;
    robot_param_default(&P);
    for (n = 0; n < N_STATES; n++) {
        Trajectory tr;
        double th[4], dth[4], ddth[4], M[16], b[4], big = 0.0;
        traj_random(&tr);
        traj_eval(&tr, 0.0, th, dth, ddth);
        assert_int_equal(dyn_theta_model(&P, th, dth, M, b), DYN_OK);
        for (i = 0; i < 16; i++)
            big = fmax(big, fabs(M[i]));
        for (i = 0; i < 4; i++)
            for (j = 0; j < i; j++)
                assert_close(M[4 * i + j], M[4 * j + i], 1e-12 * big);
        assert_true(cholesky_ok(M));
        /* The rotor inertia alone bounds each diagonal entry from below. */
        assert_true(M[0] >= P.MotorInertia * P.GearRatio * P.GearRatio);
        assert_true(M[15] >= P.MotorInertiaAxis4 * P.GearRatioAxis4 * P.GearRatioAxis4);
    }
}

/* tau_arm of the inverse dynamics is affine in ddtheta with slope M_theta and offset b:
 * 1e-9 of the torque scale (the sums differ only by rounding). */
static void test_consistent_with_inverse_dynamics(void **state)
{
    RobotParameter P;
    int n, i, j;
    (void)state;
    robot_param_default(&P);
    for (n = 0; n < N_STATES; n++) {
        Trajectory tr;
        double th[4], dth[4], ddth[4], M[16], b[4], scale = 0.0;
        DynInverse out;
        traj_random(&tr);
        traj_eval(&tr, 0.1, th, dth, ddth);
        assert_int_equal(dyn_theta_model(&P, th, dth, M, b), DYN_OK);
        assert_int_equal(dyn_inverse_dynamics_ex(&P, th, dth, ddth, 0, &out), DYN_OK);
        for (i = 0; i < 4; i++)
            scale += fabs(out.tau_arm[i]) + fabs(b[i]);
        for (i = 0; i < 4; i++) {
            double s = b[i];
            for (j = 0; j < 4; j++)
                s += M[4 * i + j] * ddth[j];
            assert_close(s, out.tau_arm[i], 1e-9 * scale);
            /* tau_arm = r * tau_motor (friction off) */
            assert_close(out.tau_arm[i],
                         out.tau[i] * (i < 3 ? P.GearRatio : P.GearRatioAxis4),
                         1e-14 * scale);
        }
    }
}

/* dtheta^T M_theta dtheta / 2 must equal the generated kinetic energy T(q, qd) at the
 * lifted state: qd = T dtheta with T = dq/dtheta, so qd^T M qd = dtheta^T (T^T M T) dtheta.
 * Two separate code paths of the generator (Jacobians of body points in M versus squared
 * body velocities in T); sums of a few hundred terms, 1e-12 relative. */
static void test_mass_matrix_is_kinetic_energy(void **state)
{
    RobotParameter P;
    int n, i, j;
    (void)state;
    robot_param_default(&P);
    for (n = 0; n < N_STATES; n++) {
        Trajectory tr;
        double th[4], dth[4], ddth[4], M[16], b[4], E[2], T = 0.0;
        DynLift L;
        traj_random(&tr);
        traj_eval(&tr, 0.2, th, dth, ddth);
        assert_int_equal(dyn_theta_model(&P, th, dth, M, b), DYN_OK);
        assert_int_equal(dyn_lift(&P, th, dth, NULL, &L), DYN_OK);
        assert_int_equal(delta_energy(&P, L.q, L.qd, E), DELTA_OK);
        for (i = 0; i < 4; i++)
            for (j = 0; j < 4; j++)
                T += 0.5 * dth[i] * M[4 * i + j] * dth[j];
        assert_true(E[0] > 0.0);
        assert_close(T, E[0], 1e-12 * E[0]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mass_matrix_spd),
        cmocka_unit_test(test_consistent_with_inverse_dynamics),
        cmocka_unit_test(test_mass_matrix_is_kinetic_energy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
