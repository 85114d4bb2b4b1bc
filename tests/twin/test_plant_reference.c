/* test_plant_reference.c -- the plant's integration against an independent one: classical
 * RK4 at 1/20 of the step on the same reduced model (dyn_theta_model), friction off, with
 * currents that jump at every 50 us step as the drives' current loop makes them. Checks
 * that continuing CVODE's history across the jumps (robot_plant.c) costs no accuracy. */
#include "tests/dynamics/tolerance.h"
#include "twin/robot_plant.h"
#include "robot/dynamics.h"

#define DT 50e-6
#define SUB 20 /* RK4 sub-steps per plant step: h = 2.5 us */
#define STEPS 4000 /* 0.2 s */

static void rhs(const RobotParameter *P, const double kt[4], const double cur[4],
                const double y[8], double yd[8])
{
    double M[16], b[4], a[4], L[16];
    int i, j, k;
    assert_int_equal(dyn_theta_model(P, y, y + 4, M, b), DYN_OK);
    for (i = 0; i < 4; i++)
        a[i] = (i < 3 ? P->GearRatio : P->GearRatioAxis4) * kt[i] * cur[i] - b[i];
    /* Cholesky solve M a = rhs */
    for (i = 0; i < 4; i++)
        for (j = 0; j <= i; j++) {
            double s = M[4 * i + j];
            for (k = 0; k < j; k++)
                s -= L[4 * i + k] * L[4 * j + k];
            L[4 * i + j] = i == j ? sqrt(s) : s / L[4 * j + j];
        }
    for (i = 0; i < 4; i++) {
        for (k = 0; k < i; k++)
            a[i] -= L[4 * i + k] * a[k];
        a[i] /= L[4 * i + i];
    }
    for (i = 3; i >= 0; i--) {
        for (k = i + 1; k < 4; k++)
            a[i] -= L[4 * k + i] * a[k];
        a[i] /= L[4 * i + i];
    }
    for (i = 0; i < 4; i++) {
        yd[i] = y[4 + i];
        yd[4 + i] = a[i];
    }
}

static void rk4(const RobotParameter *P, const double kt[4], const double cur[4], double y[8],
                double h)
{
    double k1[8], k2[8], k3[8], k4[8], t[8];
    int i;
    rhs(P, kt, cur, y, k1);
    for (i = 0; i < 8; i++) t[i] = y[i] + 0.5 * h * k1[i];
    rhs(P, kt, cur, t, k2);
    for (i = 0; i < 8; i++) t[i] = y[i] + 0.5 * h * k2[i];
    rhs(P, kt, cur, t, k3);
    for (i = 0; i < 8; i++) t[i] = y[i] + h * k3[i];
    rhs(P, kt, cur, t, k4);
    for (i = 0; i < 8; i++)
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* Currents: the holding current plus a square-ish wave of +-0.5 A with a pseudo-random
 * jump every step (what a current loop with noise delivers). RK4's error at h = 2.5 us is
 * ~h^4 rates^5 ~ 1e-18 per step, far below CVODE's tolerances, so the difference is the
 * plant's. CVODE holds its local error to rtol 1e-9 / atol 1e-10 rad per step; over 4000
 * steps the angles may accumulate ~4000 x 1e-10 = 4e-7 rad (and the rates ~4e-5 rad/s at
 * atol 1e-8): those are the bounds. */
static void test_against_rk4(void **state)
{
    PlantParams pp;
    RobotPlant *pl;
    double th0[4] = {0.1, 0.2, 0.3, 0.0}, y[8], z[4] = {0, 0, 0, 0}, hold[4], th[4], dth[4];
    double moved = 0.0;
    int brakes[4] = {0, 0, 0, 0}, k, s, i;
    unsigned seed = 12345u;
    (void)state;
    plant_params_default(&pp);
    pp.robot.FrictionCoulomb = 0.0;
    pp.robot.FrictionTorque1 = pp.robot.FrictionTorque2 = pp.robot.FrictionTorque3 = 0.0;
    assert_int_equal(dyn_inverse_dynamics(&pp.robot, th0, z, z, 0, hold), DYN_OK);
    pl = plant_create(&pp, th0, NULL);
    assert_non_null(pl);
    for (i = 0; i < 4; i++) {
        y[i] = th0[i];
        y[4 + i] = 0.0;
    }
    for (k = 0; k < STEPS; k++) {
        double cur[4];
        for (i = 0; i < 4; i++) {
            seed = seed * 1103515245u + 12345u;
            cur[i] = hold[i] / pp.torque_constant[i] +
                     0.5 * ((k / 200 + i) % 2 ? 1.0 : -1.0) + 0.05 * ((int)((seed >> 16) % 201u) - 100) / 100.0;
        }
        {
            int ax;
            PlantStatus st = plant_step(pl, cur, brakes, DT, &ax);
            if (st != PLANT_OK)
                fail_msg("step %d: %s (axis %d)", k, plant_status_str(st), ax);
        }
        for (s = 0; s < SUB; s++)
            rk4(&pp.robot, pp.torque_constant, cur, y, DT / SUB);
    }
    plant_arm_state(pl, th, dth);
    for (i = 0; i < 4; i++) {
        moved = fmax(moved, fabs(y[i] - th0[i]));
        assert_close(th[i], y[i], 4e-7);
        assert_close(dth[i], y[4 + i], 4e-5);
    }
    assert_true(moved > 1e-2); /* the robot really moved */
    print_message("plant vs RK4 after 0.2 s: theta1 %.3g rad off (moved %.3g rad)\n",
                  fabs(th[0] - y[0]), moved);
    plant_destroy(pl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_rk4),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
