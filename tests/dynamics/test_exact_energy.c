/* test_exact_energy.c -- the exact model conserves energy: along random smooth trajectories
 * the motor power sum tau_m,i * dtheta_m,i equals dE/dt of the total energy (friction off);
 * and the generated exact dE/dt agrees with a finite difference of the generated energy. */
#include "tests/dynamics/model_vectors.h"
#include "generated/delta_model.h"
#include "robot/dynamics.h"
#include "tests/dynamics/trajectory.h"

#define N_TRAJ 6
#define N_SAMPLES 40

static double gear(const RobotParameter *P, int i)
{
    return i < 3 ? P->GearRatio : P->GearRatioAxis4;
}

/* Issue 3: "to 1e-9 relative". Relative to the sum of |tau_m,i * dtheta_m,i|, the size of
 * the power flows that cancel; both sides are computed in double from O(1e3) operations. */
static void test_power_balance(void **state)
{
    RobotParameter P;
    int k, n, i, checked = 0;
    (void)state;
    robot_param_default(&P);
    for (k = 0; k < N_TRAJ; k++) {
        Trajectory tr;
        traj_random(&tr);
        for (n = 0; n < N_SAMPLES; n++) {
            double th[4], dth[4], ddth[4], power = 0.0, scale = 0.0, dE;
            DynInverse out;
            traj_eval(&tr, 0.013 * n, th, dth, ddth);
            assert_int_equal(dyn_inverse_dynamics_ex(&P, th, dth, ddth, 0, &out), DYN_OK);
            for (i = 0; i < 4; i++) {
                double pi = out.tau[i] * gear(&P, i) * dth[i]; /* tau_m * dtheta_m */
                power += pi;
                scale += fabs(pi);
            }
            delta_power(&P, out.q, out.qd, out.qdd, &dE);
            assert_close(power, dE, 1e-9 * scale);
            checked++;
        }
    }
    assert_int_equal(checked, N_TRAJ * N_SAMPLES);
}

static double total_energy(const RobotParameter *P, const Trajectory *tr, double t)
{
    double th[4], dth[4], ddth[4], E[2];
    DynLift L;
    traj_eval(tr, t, th, dth, ddth);
    assert_int_equal(dyn_lift(P, th, dth, NULL, &L), DYN_OK);
    delta_energy(P, L.q, L.qd, E);
    return E[0] + E[1];
}

/* delta_power against a 4th-order central difference of delta_energy, h = 1e-4 s: truncation
 * ~h^4 w^5 E / 30 ~ 1e-12 W for w <= 15 rad/s, rounding ~1e-16 E / h ~ 1e-11 W, against
 * power flows of O(1..100) W: 1e-8 relative (of the flows) plus 1e-9 W covers both. */
static void test_power_is_energy_rate(void **state)
{
    RobotParameter P;
    const double h = 1e-4;
    int k, n;
    (void)state;
    robot_param_default(&P);
    for (k = 0; k < N_TRAJ; k++) {
        Trajectory tr;
        traj_random(&tr);
        for (n = 0; n < 10; n++) {
            double t = 0.05 * n, th[4], dth[4], ddth[4], dE, fd, E[2];
            DynLift L;
            traj_eval(&tr, t, th, dth, ddth);
            assert_int_equal(dyn_lift(&P, th, dth, ddth, &L), DYN_OK);
            delta_power(&P, L.q, L.qd, L.qdd, &dE);
            delta_energy(&P, L.q, L.qd, E);
            fd = (-total_energy(&P, &tr, t + 2 * h) + 8 * total_energy(&P, &tr, t + h) -
                  8 * total_energy(&P, &tr, t - h) + total_energy(&P, &tr, t - 2 * h)) /
                 (12 * h);
            assert_close(dE, fd, 1e-8 * (fabs(dE) + E[0] / 0.01) + 1e-9);
        }
    }
}

/* At rest the kinetic energy is zero and nothing moves: dE/dt = 0 exactly. */
static void test_rest_has_no_power(void **state)
{
    static const double zero[4] = {0.0, 0.0, 0.0, 0.0};
    RobotParameter P;
    double th[4] = {0.3, -0.2, 0.5, 1.0}, E[2], dE;
    DynLift L;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dyn_lift(&P, th, zero, zero, &L), DYN_OK);
    delta_energy(&P, L.q, L.qd, E);
    delta_power(&P, L.q, L.qd, L.qdd, &dE);
    assert_true(E[0] == 0.0);
    assert_true(dE == 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_power_balance),
        cmocka_unit_test(test_power_is_energy_rate),
        cmocka_unit_test(test_rest_has_no_power),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
