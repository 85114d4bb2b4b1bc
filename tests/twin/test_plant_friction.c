/* test_plant_friction.c -- holding and Coulomb friction at zero speed: the brakes hold the
 * robot against gravity with zero current for 10 s without creep; a torque just below
 * FrictionCoulomb leaves a resting axis at rest, just above it moves it; a slow reversal
 * through zero speed sticks and slips a bounded number of times (no chatter). */
#include "tests/dynamics/tolerance.h"
#include "twin/robot_plant.h"
#include "robot/dynamics.h"

#define DT 50e-6 /* s: the twin's current-loop sample */

/* Motor torques that hold the robot at rest at theta (friction off), N m. */
static void static_torque(const PlantParams *pp, const double th[4], double tau[4])
{
    double z[4] = {0, 0, 0, 0};
    assert_int_equal(dyn_inverse_dynamics(&pp->robot, th, z, z, 0, tau), DYN_OK);
}

/* With MODEL.md's robot Coulomb friction alone holds it (gravity needs ~0.14 N m per motor,
 * FrictionCoulomb is 0.17); with a 2 kg payload gravity needs more than Coulomb (so without
 * brakes the arms fall), and the default brakes are stronger than it: 10 s (200000 steps) of zero current with the
 * brakes closed leave every angle bit for bit where it was (a stuck axis is held by the
 * lock, not by a steep friction curve: nothing to creep). The same with the brakes open
 * falls: the test can fail. */
static void test_brakes_hold_without_creep(void **state)
{
    PlantParams pp;
    RobotPlant *pl;
    double th0[4] = {0.0, 0.0, 0.0, 0.5}, cur[4] = {0, 0, 0, 0}, tau[4], th[4], dth[4];
    int closed[4] = {1, 1, 1, 1}, open_[4] = {0, 0, 0, 0}, k, i;
    PlantStats st;
    (void)state;
    plant_params_default(&pp);
    pp.robot.MassLoad = 2.0;
    static_torque(&pp, th0, tau);
    for (i = 0; i < 3; i++) {
        assert_true(fabs(tau[i]) > pp.robot.FrictionCoulomb);
        assert_true(fabs(tau[i]) < pp.brake_torque[i]);
    }
    pl = plant_create(&pp, th0, NULL);
    assert_non_null(pl);
    for (k = 0; k < 200000; k++)
        assert_int_equal(plant_step(pl, cur, closed, DT, NULL), PLANT_OK);
    plant_arm_state(pl, th, dth);
    for (i = 0; i < 4; i++) {
        assert_true(th[i] == th0[i]);
        assert_true(dth[i] == 0.0);
    }
    plant_stats(pl, &st);
    assert_int_equal(st.slip_events, 0);
    assert_true(plant_time(pl) > 9.999 && plant_time(pl) < 10.001);
    for (k = 0; k < 2000; k++)
        assert_int_equal(plant_step(pl, cur, open_, DT, NULL), PLANT_OK);
    plant_arm_state(pl, th, NULL);
    assert_true(th[0] > th0[0] + 1e-3);
    plant_destroy(pl);
}

/* Axis 1 at rest, the others braked, its current = the static torque plus delta: with
 * |delta| = 0.99 FrictionCoulomb the lock takes up 0.99 of its limit and nothing moves in
 * 0.5 s (bit for bit); with 1.01 it breaks loose in the direction of delta and has moved
 * > 1e-5 rad in 0.5 s (the net 0.0017 N m x 22 over M ~ 0.2 kg m^2 gives ~0.05 rad). */
static double nudge(double delta_frac, long *slips)
{
    PlantParams pp;
    RobotPlant *pl;
    double th0[4] = {0.1, 0.0, 0.0, 0.0}, tau[4], cur[4] = {0, 0, 0, 0}, th[4];
    int brakes[4] = {0, 1, 1, 1}, k;
    PlantStats st;
    plant_params_default(&pp);
    static_torque(&pp, th0, tau);
    cur[0] = (tau[0] + delta_frac * pp.robot.FrictionCoulomb) / pp.torque_constant[0];
    pl = plant_create(&pp, th0, NULL);
    assert_non_null(pl);
    for (k = 0; k < 10000; k++)
        assert_int_equal(plant_step(pl, cur, brakes, DT, NULL), PLANT_OK);
    plant_arm_state(pl, th, NULL);
    plant_stats(pl, &st);
    *slips = st.slip_events;
    plant_destroy(pl);
    return th[0] - th0[0];
}

static void test_breakaway_at_coulomb(void **state)
{
    long slips;
    (void)state;
    assert_true(nudge(0.99, &slips) == 0.0);
    assert_int_equal(slips, 0);
    assert_true(nudge(-0.99, &slips) == 0.0);
    assert_int_equal(slips, 0);
    assert_true(nudge(1.01, &slips) > 1e-5);
    assert_int_equal(slips, 1);
    assert_true(nudge(-1.01, &slips) < -1e-5);
    assert_int_equal(slips, 1);
}

/* Axis 1 driven by the static torque plus 1.2 FrictionCoulomb sin(2 pi t) for two periods
 * (2 s): each half period it breaks loose once (|net| passes Coulomb) and comes to rest
 * once, so 4 slips and 4 sticks, after the 4 sticks of the start (every axis at rest,
 * net torque below its limit); the gravity change along the path may add one of each per
 * period: slips 4..6, sticks 8..10. A chattering law switches every step near zero speed
 * (thousands). */
static void test_slow_reversal_no_chatter(void **state)
{
    PlantParams pp;
    RobotPlant *pl;
    double th0[4] = {0.1, 0.0, 0.0, 0.0}, tau[4], cur[4] = {0, 0, 0, 0}, lo = 1, hi = -1;
    int brakes[4] = {0, 1, 1, 1}, k;
    PlantStats st;
    (void)state;
    plant_params_default(&pp);
    static_torque(&pp, th0, tau);
    pl = plant_create(&pp, th0, NULL);
    assert_non_null(pl);
    for (k = 0; k < 40000; k++) {
        double th[4], t = k * DT;
        cur[0] = (tau[0] + 1.2 * pp.robot.FrictionCoulomb * sin(2.0 * 3.14159265358979 * t)) /
                 pp.torque_constant[0];
        assert_int_equal(plant_step(pl, cur, brakes, DT, NULL), PLANT_OK);
        plant_arm_state(pl, th, NULL);
        lo = fmin(lo, th[0]);
        hi = fmax(hi, th[0]);
    }
    plant_stats(pl, &st);
    print_message("slow reversal: %ld slips, %ld sticks, theta1 in [%.5f, %.5f]\n",
                  st.slip_events, st.stick_events, lo, hi);
    assert_true(st.slip_events >= 4 && st.slip_events <= 6);
    assert_true(st.stick_events >= 8 && st.stick_events <= 10);
    assert_true(hi - lo > 1e-3); /* it really moved both ways */
    plant_destroy(pl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_brakes_hold_without_creep),
        cmocka_unit_test(test_breakaway_at_coulomb),
        cmocka_unit_test(test_slow_reversal_no_chatter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
