/* test_plant_brake.c -- a brake closing on a sliding axis brakes it: found by the soak
 * (tests/soak/, seed 1, MOTORS_OFF at t = 3.10 s): axis 4 has no Coulomb friction, so while its
 * brake is open nothing tracks its sliding direction; after a reversal under the drive's
 * torque the direction was stale and the closing brake's friction pushed along the motion,
 * accelerating the axis at brake_torque / J (~19,000 rad/s^2 motor) into an overspeed. */
#include "tests/dynamics/tolerance.h"
#include "twin/robot_plant.h"

#define DT 50e-6 /* s: the twin's current-loop sample */

/* Axis 4, the arms braked: +current for 20 ms (sliding up), -current for 40 ms (reverses,
 * sliding down at ~-w0), then zero current and the brake closed. A brake of 1 N m on a motor
 * inertia J4 stops it within w/(brake/J) + margin; the speed must never rise in magnitude
 * after the brake closed and the axis must end at rest. */
static void test_brake_stops_axis4_after_reversal(void **state)
{
    (void)state;
    PlantParams pp;
    plant_params_default(&pp);
    double th0[4] = {0.0, 0.0, 0.0, 0.0}, cur[4] = {0, 0, 0, 0}, w[4], w_closed = 0.0;
    int open_[4] = {1, 1, 1, 0}, closed[4] = {1, 1, 1, 1}, k;
    RobotPlant *pl = plant_create(&pp, th0, NULL);
    assert_non_null(pl);
    double i_ax4 = 0.2 / pp.torque_constant[3];   /* 0.2 N m motor */
    cur[3] = i_ax4;
    for (k = 0; k < 400; k++)
        assert_int_equal(plant_step(pl, cur, open_, DT, NULL), PLANT_OK);
    cur[3] = -i_ax4;
    for (k = 0; k < 800; k++)
        assert_int_equal(plant_step(pl, cur, open_, DT, NULL), PLANT_OK);
    plant_motor_state(pl, NULL, w);
    assert_true(w[3] < -1.0);   /* it reversed: sliding down */
    w_closed = fabs(w[3]);
    cur[3] = 0.0;
    double w_max = 0.0;
    int bad = 0;
    for (k = 0; k < 2000; k++) {   /* 0.1 s */
        bad += plant_step(pl, cur, closed, DT, NULL) != PLANT_OK;
        plant_motor_state(pl, NULL, w);
        w_max = fmax(w_max, fabs(w[3]));
    }
    printf("axis 4: %.2f rad/s motor when the brake closed, at most %.2f after, %.3g at the end "
           "(%d steps not OK)\n", w_closed, w_max, w[3], bad);
    assert_int_equal(bad, 0);
    assert_true(w_max <= w_closed + 1e-9);   /* a brake never speeds an axis up */
    assert_true(w[3] == 0.0);                 /* and it holds it: stuck */
    plant_destroy(pl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_brake_stops_axis4_after_reversal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
