/* test_exact_lift.c -- the state the exact model lifts theta to is consistent: the plate
 * centre closes all three arms, its velocity and acceleration satisfy the velocity and
 * acceleration constraints, and it agrees with robot/kinematics.c (FK and the Jacobian). */
#include "tests/dynamics/model_vectors.h"
#include "generated/delta_model.h"
#include "robot/dynamics.h"
#include "robot/kinematics.h"
#include "tests/dynamics/trajectory.h"

#define N_STATES 80

/* Phi_i = |B - E|^2 - l3^2 is a difference of O(l3^2) = 0.64 m^2 terms: 1e-13 m^2 is a few
 * hundred ulps. The rate rows: relative to |Phi_q| |qd| (resp. |qdd| + gamma), 1e-12. */
static void test_lift_satisfies_constraints(void **state)
{
    RobotParameter P;
    int n, i, j;
    (void)state;
    robot_param_default(&P);
    for (n = 0; n < N_STATES; n++) {
        Trajectory tr;
        double th[4], dth[4], ddth[4], phi[3], phi_q[21], gamma[3];
        DynInverse out;
        traj_random(&tr);
        traj_eval(&tr, 0.07, th, dth, ddth);
        assert_int_equal(dyn_inverse_dynamics_ex(&P, th, dth, ddth, 0, &out), DYN_OK);
        delta_constraint(&P, out.q, phi, phi_q);
        delta_constraint_bias(&P, out.q, out.qd, gamma);
        for (i = 0; i < 3; i++) {
            double v = 0.0, a = gamma[i], sv = 0.0, sa = fabs(gamma[i]);
            assert_close(phi[i], 0.0, 1e-13);
            for (j = 0; j < 7; j++) {
                v += phi_q[7 * i + j] * out.qd[j];
                a += phi_q[7 * i + j] * out.qdd[j];
                sv += fabs(phi_q[7 * i + j] * out.qd[j]);
                sa += fabs(phi_q[7 * i + j] * out.qdd[j]);
            }
            assert_close(v, 0.0, 1e-12 * sv);
            assert_close(a, 0.0, 1e-12 * sa);
        }
    }
}

/* The generated forward kinematics is kin_forward's trilateration with the same root: equal
 * to rounding (1e-12 m). Feeding the lifted p, pd, pdd to kin_joint_acceleration (inverse
 * kinematics, independent code) gives back the input theta, dtheta, ddtheta to 1e-9. */
static void test_lift_agrees_with_kinematics(void **state)
{
    RobotParameter P;
    int n, i;
    (void)state;
    robot_param_default(&P);
    for (n = 0; n < N_STATES; n++) {
        Trajectory tr;
        double th[4], dth[4], ddth[4], p[3], th3[3], dth3[3], ddth3[3];
        DynInverse out;
        traj_random(&tr);
        traj_eval(&tr, 0.11, th, dth, ddth);
        assert_int_equal(dyn_inverse_dynamics_ex(&P, th, dth, ddth, 0, &out), DYN_OK);
        assert_int_equal(kin_forward(&P, th, p, NULL), KIN_OK);
        for (i = 0; i < 3; i++)
            assert_close(out.q[4 + i], p[i], 1e-12);
        assert_int_equal(kin_joint_acceleration(&P, out.q + 4, out.qd + 4, out.qdd + 4, th3,
                                                dth3, ddth3, NULL), KIN_OK);
        for (i = 0; i < 3; i++) {
            assert_close(th3[i], th[i], 1e-9);
            assert_close(dth3[i], dth[i], 1e-9 * (1.0 + fabs(dth[i])));
            assert_close(ddth3[i], ddth[i], 1e-9 * (1.0 + fabs(ddth[i])));
        }
    }
}

/* The generated kernel's own singular exit: the three virtual elbows in one point (arms of
 * zero reach), so no plane passes through them and forward kinematics has no frame. */
static void test_kernel_singular(void **state)
{
    static const double zero[4] = {0.0, 0.0, 0.0, 0.0};
    RobotParameter P;
    double tau[4] = {7.0, 7.0, 7.0, 7.0};
    (void)state;
    robot_param_default(&P);
    P.RAD = P.lmitt; /* elbow circle radius R_A - R_B + l4 = 0 at theta = 0 */
    P.l4 = 1e-12;
    P.l4r = 0.0;
    assert_int_equal(dyn_inverse_dynamics(&P, zero, zero, zero, 0, tau), DYN_SINGULAR);
    assert_true(tau[0] == 7.0 && tau[3] == 7.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lift_satisfies_constraints),
        cmocka_unit_test(test_lift_agrees_with_kinematics),
        cmocka_unit_test(test_kernel_singular),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
