/* test_plant_motion.c -- the plant's motion against physics: a free swing without friction
 * conserves E = T + V (generated/delta_energy, independent of the integrator); the exact
 * static torques hold the robot at home; a 3x torque constant gives 3x the torque; an end
 * stop is reported with its axis and leaves the state finite; a 200 us call takes the same
 * steps as four calls of 50 us. */
#include "tests/dynamics/tolerance.h"
#include "generated/delta_model.h"
#include "twin/robot_plant.h"
#include "robot/dynamics.h"

#define DT 50e-6 /* s: the twin's current-loop sample */

static void frictionless(PlantParams *pp)
{
    plant_params_default(pp);
    pp->robot.FrictionCoulomb = 0.0;
    pp->robot.FrictionTorque1 = pp->robot.FrictionTorque2 = pp->robot.FrictionTorque3 = 0.0;
}

static double energy(const PlantParams *pp, const RobotPlant *pl)
{
    double th[4], dth[4], E[2];
    DynLift L;
    plant_arm_state(pl, th, dth);
    assert_int_equal(dyn_lift(&pp->robot, th, dth, NULL, &L), DYN_OK);
    delta_energy(&pp->robot, L.q, L.qd, E);
    return E[0] + E[1];
}

static void static_current(const PlantParams *pp, const double th[4], double cur[4])
{
    double z[4] = {0, 0, 0, 0}, tau[4];
    int i;
    assert_int_equal(dyn_inverse_dynamics(&pp->robot, th, z, z, 0, tau), DYN_OK);
    for (i = 0; i < 4; i++)
        cur[i] = tau[i] / pp->torque_constant[i];
}

/* Zero current, no friction, no brakes: the robot swings under gravity from a pose. The
 * energy is computed from the generated T and V, not from the integrator. CVODE keeps the
 * local error of each step below rtol 1e-9 of the state (+ atol); over the ~4000 steps of
 * 0.2 s that accumulates to at most ~4e-6 of the state's scale, so |E - E0| <= 1e-5 of the
 * kinetic energy reached (the energy exchanged) bounds it with margin. The motion must be
 * real: T reaches > 0.1 J. */
static void test_free_swing_conserves_energy(void **state)
{
    PlantParams pp;
    RobotPlant *pl;
    double th0[4] = {0.3, 0.1, -0.2, 0.5}, cur[4] = {0, 0, 0, 0}, E0, worst = 0.0, tmax = 0.0;
    int brakes[4] = {0, 0, 0, 0}, k, axis;
    (void)state;
    frictionless(&pp);
    pl = plant_create(&pp, th0, NULL);
    assert_non_null(pl);
    E0 = energy(&pp, pl);
    for (k = 0; k < 4000; k++) {
        double th[4], dth[4], E[2];
        DynLift L;
        assert_int_equal(plant_step(pl, cur, brakes, DT, &axis), PLANT_OK);
        plant_arm_state(pl, th, dth);
        assert_int_equal(dyn_lift(&pp.robot, th, dth, NULL, &L), DYN_OK);
        delta_energy(&pp.robot, L.q, L.qd, E);
        worst = fmax(worst, fabs(E[0] + E[1] - E0));
        tmax = fmax(tmax, E[0]);
    }
    assert_true(tmax > 0.1);
    assert_true(worst <= 1e-5 * tmax);
    print_message("free swing 0.2 s: T max %.4f J, |E - E0| max %.3g J (%.2g of T)\n", tmax,
                  worst, worst / tmax);
    plant_destroy(pl);
}

/* Friction off (so nothing but the currents holds the robot), currents = the exact static
 * torques at home / k_t: the accelerations are zero to rounding (1e-16 of the ~1 N m arm
 * torques) and the solver's per-step error is below atol 1e-10 rad; over 1 s (20000
 * steps) the drift stays below 20000 x 1e-10 = 2e-6 rad. Without the currents the robot
 * falls by far more (the test can fail). */
static void hold_at(const double th0[4])
{
    PlantParams pp;
    RobotPlant *pl;
    double cur[4], th[4], dth[4], zero[4] = {0, 0, 0, 0};
    int brakes[4] = {0, 0, 0, 0}, k, i;
    frictionless(&pp);
    static_current(&pp, th0, cur);
    pl = plant_create(&pp, th0, NULL);
    assert_non_null(pl);
    for (k = 0; k < 20000; k++)
        assert_int_equal(plant_step(pl, cur, brakes, DT, NULL), PLANT_OK);
    plant_arm_state(pl, th, dth);
    for (i = 0; i < 4; i++)
        assert_close(th[i], th0[i], 2e-6);
    print_message("holding 1 s at (%g %g %g %g): drift %.2g %.2g %.2g %.2g rad\n", th0[0],
                  th0[1], th0[2], th0[3], th[0] - th0[0], th[1] - th0[1], th[2] - th0[2],
                  th[3] - th0[3]);
    plant_destroy(pl);
    pl = plant_create(&pp, th0, NULL);
    for (k = 0; k < 2000; k++)
        assert_int_equal(plant_step(pl, zero, brakes, DT, NULL), PLANT_OK);
    plant_arm_state(pl, th, dth);
    assert_true(th[0] > th0[0] + 1e-3); /* falls (theta positive = down) without them */
    plant_destroy(pl);
}

/* At home (symmetric: the drift may be exactly 0) and at a pose without symmetry. */
static void test_static_currents_hold(void **state)
{
    const double home[4] = {0, 0, 0, 0}, pose[4] = {0.2, 0.3, 0.1, 0.4};
    (void)state;
    hold_at(home);
    hold_at(pose);
}

/* The velocity change of one 50 us step from rest, with current I and with 0, in a plant
 * whose k_t is 1x and 3x: Delta omega(I) - Delta omega(0) = M^-1 r k_t I dt + O(dt^2), so
 * the ratio is 3 to O(dt * rates) ~ 1e-6; 1e-6 relative also covers the solver's rtol. */
static double kick(double kt, int axis)
{
    PlantParams pp;
    RobotPlant *pl;
    double th0[4] = {0.1, 0.2, 0.3, 0.0}, cur[4] = {0, 0, 0, 0}, dth[4], d0;
    int brakes[4] = {0, 0, 0, 0}, i;
    frictionless(&pp);
    for (i = 0; i < 4; i++)
        pp.torque_constant[i] = kt;
    pl = plant_create(&pp, th0, NULL);
    assert_int_equal(plant_step(pl, cur, brakes, DT, NULL), PLANT_OK);
    plant_arm_state(pl, NULL, dth);
    d0 = dth[axis];
    plant_destroy(pl);
    pl = plant_create(&pp, th0, NULL);
    cur[axis] = 2.0;
    assert_int_equal(plant_step(pl, cur, brakes, DT, NULL), PLANT_OK);
    plant_arm_state(pl, NULL, dth);
    plant_destroy(pl);
    return dth[axis] - d0;
}

static void test_torque_constant_mismatch(void **state)
{
    int axis;
    (void)state;
    for (axis = 0; axis < 4; axis++) {
        double a1 = kick(0.8, axis), a3 = kick(2.4, axis);
        assert_true(fabs(a1) > 1e-4);
        assert_close(a3 / a1, 3.0, 3e-6);
    }
}

/* Axis 2 driven into its upper stop (1 A = 13.2 N m arm side: 0.6 N m/A x gear 22, friction off) while the
 * others are braked: END_STOP with axis 1 (0-based), theta exactly ThetaMax, at rest,
 * finite; resting there is not reported again; a reversed current takes it off the stop. */
static void test_end_stop(void **state)
{
    PlantParams pp;
    RobotPlant *pl;
    double th0[4] = {0.2, 1.2, 0.2, 0.0}, cur[4] = {0, 1.0, 0, 0}, th[4], dth[4];
    int brakes[4] = {1, 0, 1, 1}, k, i, axis = -2, hits = 0;
    PlantStatus st = PLANT_OK;
    PlantStats ps;
    (void)state;
    frictionless(&pp);
    pl = plant_create(&pp, th0, NULL);
    assert_non_null(pl);
    for (k = 0; k < 20000 && st == PLANT_OK; k++)
        st = plant_step(pl, cur, brakes, DT, &axis);
    assert_int_equal(st, PLANT_END_STOP);
    assert_int_equal(axis, 1);
    plant_arm_state(pl, th, dth);
    for (i = 0; i < 4; i++)
        assert_true(isfinite(th[i]) && isfinite(dth[i]));
    assert_true(th[1] == pp.robot.ThetaMax && dth[1] == 0.0);
    assert_int_equal(plant_end_stop_contact(pl, 1), 1);
    for (k = 0; k < 1000; k++) {
        st = plant_step(pl, cur, brakes, DT, &axis);
        assert_int_equal(st, PLANT_OK);
        assert_int_equal(axis, -1);
    }
    plant_arm_state(pl, th, NULL);
    assert_true(th[1] == pp.robot.ThetaMax);
    cur[1] = -1.0;
    for (k = 0; k < 1000; k++)
        hits += plant_step(pl, cur, brakes, DT, &axis) != PLANT_OK;
    assert_int_equal(hits, 0);
    plant_arm_state(pl, th, NULL);
    assert_true(th[1] < pp.robot.ThetaMax - 1e-3);
    assert_int_equal(plant_end_stop_contact(pl, 1), 0);
    plant_stats(pl, &ps);
    assert_int_equal(ps.end_stop_hits, 1);
    plant_destroy(pl);
}

/* All three arms driven up (-1 A each, friction off) from (-0.2, -0.2, -0.2): before
 * they reach ThetaMin the 4th-axis shaft would get shorter than max(Middle11, Middle12)
 * (MODEL.md body 6), where the model has no solution. The plant refuses that step with
 * PLANT_SOLVER, leaves pose and time as they were (finite) and stops the robot there (a
 * crash stop: with its speed it would run out of range again at every call); it goes on
 * from there once the currents let it (zero current: it falls back down). */
static void test_model_range_is_a_solver_status(void **state)
{
    PlantParams pp;
    RobotPlant *pl;
    double th0[4] = {-0.2, -0.2, -0.2, 0.0}, cur[4] = {-1.0, -1.0, -1.0, 0.0}, zero[4] = {0};
    double before[4], bdth[4], th[4], dth[4], t_before = 0.0;
    int brakes[4] = {0, 0, 0, 0}, k, i;
    PlantStatus st = PLANT_OK;
    (void)state;
    frictionless(&pp);
    pl = plant_create(&pp, th0, NULL);
    assert_non_null(pl);
    for (k = 0; k < 20000 && st == PLANT_OK; k++) {
        plant_arm_state(pl, before, bdth);
        t_before = plant_time(pl);
        st = plant_step(pl, cur, brakes, DT, NULL);
    }
    assert_int_equal(st, PLANT_SOLVER);
    plant_arm_state(pl, th, dth);
    for (i = 0; i < 4; i++) {
        assert_true(th[i] == before[i] && dth[i] == 0.0);
        assert_true(isfinite(bdth[i]));
        assert_true(th[i] > pp.robot.ThetaMin); /* not an end stop */
    }
    assert_true(plant_time(pl) == t_before);
    for (k = 0; k < 2000; k++)
        assert_int_equal(plant_step(pl, zero, brakes, DT, NULL), PLANT_OK);
    plant_arm_state(pl, th, NULL);
    assert_true(th[0] > before[0] + 1e-3);
    plant_destroy(pl);
}

static void test_bad_input(void **state)
{
    PlantParams pp;
    RobotPlant *pl;
    double th0[4] = {0, 0, 0, 0}, cur[4] = {0, NAN, 0, 0}, out[4] = {1.7, 0, 0, 0};
    int brakes[4] = {0, 0, 0, 0}, axis;
    ParseError err;
    (void)state;
    plant_params_default(&pp);
    assert_null(plant_create(&pp, out, &err)); /* 1.7 > ThetaMax 1.6 */
    assert_non_null(strstr(err.reason, "theta0[1]"));
    pl = plant_create(&pp, th0, NULL);
    assert_int_equal(plant_step(pl, cur, brakes, DT, &axis), PLANT_BAD_INPUT);
    cur[1] = 0.0;
    assert_int_equal(plant_step(pl, cur, brakes, -DT, &axis), PLANT_BAD_INPUT);
    assert_int_equal(plant_step(pl, cur, brakes, 1.0, &axis), PLANT_BAD_INPUT);
    assert_true(plant_time(pl) == 0.0);
    plant_destroy(pl);
}

/* One call of 200 us takes the same four Kutta steps as four calls of 50 us with the same
 * held currents: the same state up to the rounding of the step (h = span / 4 against
 * 50e-6, one ulp), which the motion's Lipschitz constant (~10 1/s) grows by e^1 at most
 * over 0.1 s: ~1e-15 rad, asserted <= 1e-12 rad. ARKODE 6.4 started every step after the
 * first of a call with the previous step's last stage as its first (first-same-as-last,
 * wrong for Kutta's method): 1.2e-9 rad apart here. Sliding (the fast path without roots,
 * no friction) and with axis 4's brake closed (the path with root finding). */
static void test_long_call_same_steps(void **state)
{
    double th0[4] = {0.3, 0.1, -0.2, 0.5}, cur[4] = {0.5, -0.3, 0.2, 0.01};
    int round;
    (void)state;
    for (round = 0; round < 2; round++) {
        PlantParams pp;
        RobotPlant *one, *four;
        int brakes[4] = {0, 0, 0, round == 1}, k, j, i;
        double worst = 0.0, dth[4];
        if (round == 0)
            frictionless(&pp);
        else
            plant_params_default(&pp);
        one = plant_create(&pp, th0, NULL);
        four = plant_create(&pp, th0, NULL);
        assert_non_null(one);
        assert_non_null(four);
        for (k = 0; k < 500; k++) {
            double a[4], b[4];
            assert_int_equal(plant_step(one, cur, brakes, 4 * DT, NULL), PLANT_OK);
            for (j = 0; j < 4; j++)
                assert_int_equal(plant_step(four, cur, brakes, DT, NULL), PLANT_OK);
            plant_arm_state(one, a, NULL);
            plant_arm_state(four, b, NULL);
            for (i = 0; i < 4; i++)
                worst = fmax(worst, fabs(a[i] - b[i]));
        }
        plant_arm_state(four, NULL, dth);
        print_message("round %d: max difference %.3g rad, dtheta %.3g %.3g %.3g %.3g rad/s\n", round,
                      worst, dth[0], dth[1], dth[2], dth[3]);
        assert_true(fmax(fabs(dth[0]), fabs(dth[2])) > 0.1); /* it moved */
        assert_true(dth[3] == 0.0 || round == 0);
        assert_true(worst <= 1e-12);
        plant_destroy(one);
        plant_destroy(four);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_swing_conserves_energy),
        cmocka_unit_test(test_static_currents_hold),
        cmocka_unit_test(test_torque_constant_mismatch),
        cmocka_unit_test(test_end_stop),
        cmocka_unit_test(test_model_range_is_a_solver_status),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_long_call_same_steps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
