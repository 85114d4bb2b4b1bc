/* test_main1_restore.c -- soak finding 9's case closed loop: Main1, ErrorHandling and the real
 * axis programs against the digital twin. A resolver fault on axis 2 (10 ms, the soak's
 * longest) while the robot comes back home; the drive stops, its brake catches the arm off
 * home; RESET, Main1's restart homes the axis again: in restore mode (the drive's count from its
 * last valid one and the single-turn angle), so the count is the plant's true angle to one
 * resolver count, where a direct homing would have made the braked pose the new zero. The same
 * fault during a fast move turns the motor too far unseen: the restore is refused, the motors
 * stay off, and the message tells the operator to bring the robot home. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "twin/twin.h"
#include "tests/main1/main1_harness.h"

#define PI 3.141592653589793
#define AXIS2 1              /* index of the thesis' axis 2 */
#define OUTAGE_CYCLES 25     /* 10 ms: the soak's longest resolver fault (ENCODER_MAX_CYCLES) */

static const char *const twin_table =
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
    "programs = AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, Jacobian1, Initial, "
    "ErrorHandling\n"
    "[io]\ndriver = twin\ndrive_params = twin/acopos.params\n";

static double Q; /* rad motor: one resolver count (2 pi / 65536, twin/acopos.params) */

static double motor_angle(int i)
{
    double th[PLANT_AXES], om[PLANT_AXES];
    plant_motor_state(twin_driver_instance()->plant, th, om);
    return th[i];
}

static double motor_speed(int i)
{
    double th[PLANT_AXES], om[PLANT_AXES];
    plant_motor_state(twin_driver_instance()->plant, th, om);
    return om[i];
}

/* Motors on at home, then a move out to p and, after r cycles of the home move's motion at acc, the
 * resolver of axis 2 out for OUTAGE_CYCLES; the robot stopped (STATE_ERROR) and at rest.
 * *zero: the plant's motor angle of axis 2 at count 0 (from the first, direct homing). */
static double theta_loss; /* rad motor: axis 2's plant angle when its resolver went */
static void fault_on_the_way_home(const double p[3], double acc, int r, double *zero)
{
    h_register_io = twin_register;
    h_start(twin_table);
    Q = twin_driver_instance()->drive[AXIS2].quantum;
    h_motors_on(MODEL_FF_EXACT);
    h_cycles(250);
    *zero = motor_angle(AXIS2) - h_axis(AXIS2).s_act; /* at rest: within one count */
    assert_true(h_move(p[0], p[1], p[2], acc).accepted);
    h_until_state(STATE_WAIT, 5000);
    assert_true(h_send((MainCommand){.code = CMD_HOME, .acc = acc}, 10).accepted);
    h_until_state(STATE_MOVING, 500); /* r counts from the motion, not the workspace check */
    h_cycles(r);
    assert_int_equal(h_status().state, STATE_MOVING);
    theta_loss = motor_angle(AXIS2);
    twin_set_encoder_fault(twin_driver_instance(), AXIS2, 1);
    h_cycles(OUTAGE_CYCLES);
    twin_set_encoder_fault(twin_driver_instance(), AXIS2, 0);
    assert_int_equal(h_status().state, STATE_ERROR);
    h_cycles(500); /* 0.2 s: the others stopped, every brake holds */
    for (int i = 0; i < 3; i++)
        assert_true(fabs(motor_speed(i)) < 1e-6);
}

static void test_restart_restores_the_count(void **state)
{
    static const double out[3] = {0.03, -0.6545, 0.0}; /* 3 cm beside home */
    double zero;
    (void)state;
    fault_on_the_way_home(out, 20.0, 60, &zero);
    double braked = motor_angle(AXIS2) - zero; /* where the count should say the arm is */
    /* the premise: a direct homing here would be this far off (finding 9: 0.147 rad motor) */
    assert_true(fabs(braked) > 100 * Q);
    assert_true(h_code(CMD_RESET).accepted);
    for (int k = 0; k < 2500 && !h_status().motors_on; k++)
        h_cycle();
    MainStatus s = h_status();
    if (!s.motors_on)
        fail_msg("motors not on after the restart: %s", s.message);
    assert_string_equal(s.message, "position restored after a lost reference: axis 2");
    AxisState a = h_axis(AXIS2);
    assert_true(a.homed && a.restored);
    assert_false(h_axis(0).restored); /* axis 1 kept its reference: not homed again */
    h_cycles(250);
    /* the count is the plant's angle from the home pose: both are floor(theta / Q) Q differences,
     * so within one count (the status is one bus cycle old: the arm rests, it did not move) */
    a = h_axis(AXIS2);
    printf("axis 2 braked %.4f rad motor off home; restored count - plant: %.2e rad (Q %.2e)\n",
           braked, a.s_act - (motor_angle(AXIS2) - zero), Q);
    assert_true(fabs(a.s_act - (motor_angle(AXIS2) - zero)) < Q);
    /* and the robot goes home where the plant's home is */
    assert_true(h_send((MainCommand){.code = CMD_HOME, .acc = 20.0}, 10).accepted);
    h_until_state(STATE_WAIT, 5000);
    h_cycles(250);
    assert_true(fabs(motor_angle(AXIS2) - zero) < 1e-3); /* 1e-3 rad motor: the loop at rest */
    h_finish();
}

/* 0.3 m out at 160 m/s^2 (the thesis' fastest move) and the fault at the home move's peak
 * speed, half its duration T = sqrt(10/sqrt(3) * 0.3 m / 160 m/s^2) = 104 ms = 260 cycles in: the
 * motor turns more than the quarter turn a restore accepts while unseen. */
static void test_restart_refuses_after_half_a_turn(void **state)
{
    static const double out[3] = {0.3, -0.6545, 0.0};
    double zero;
    (void)state;
    fault_on_the_way_home(out, 160.0, 130, &zero);
    printf("axis 2 turned %.3f rad motor while its reference was lost\n", motor_angle(AXIS2) - theta_loss);
    assert_true(fabs(motor_angle(AXIS2) - theta_loss) > PI); /* the premise: over half a turn */
    assert_true(h_code(CMD_RESET).accepted);
    h_cycles(2500);
    MainStatus s = h_status();
    assert_false(s.motors_on);
    assert_string_equal(s.message,
                        "axis 2 lost its reference, not restorable: bring the robot home by hand");
    AxisState a = h_axis(AXIS2);
    assert_false(a.homed);
    assert_false(a.power_on);
    h_finish();
}

/* A RESET during the fault's own reaction (soak, relaxed injection rule, seed 5 at 53.83 s):
 * axis 1's resolver fails at rest at home; its drive, ENABLE low with the brake open, holds
 * until its brake has closed (brake_delay, 25 ms) and then switches off, and that brake signal
 * closes axes 2-3's brakes: 1105 for them, the fault's consequence. A RESET 20 ms after the
 * fault comes before that (before the fix it was taken at once, the restart's switch-on came
 * just after the brake had closed: 1105 on axes 2-3 after the answer). It is answered once no axis is stopping or switching off (within
 * MAIN1_RESET_WAIT_S), so the 1105s fall before it; after the answer no axis enters ErrorStop,
 * and the restart brings the robot back (axis 1's count restored where it stands). */
static void test_reset_waits_for_the_brakes(void **state)
{
    (void)state;
    h_register_io = twin_register;
    h_start(twin_table);
    h_motors_on(MODEL_FF_EXACT);
    h_cycles(250);
    twin_set_encoder_fault(twin_driver_instance(), 0, 1);
    h_cycles(5);
    twin_set_encoder_fault(twin_driver_instance(), 0, 0);
    /* 22 ms after the fault: axis 1's brake still closing (the RESET anywhere from 48 to 58
     * cycles after the outage's end met its closing before the fix) */
    h_cycles(50);
    assert_int_equal(h_status().state, STATE_ERROR);
    assert_int_equal(h_axis(0).state, MC_STATE_ERRORSTOP);
    MainCommand c = {.code = CMD_RESET, .counter = ++H.counter};
    h_write_command(&c);
    int answered_at = -1, es[AXIS_COUNT], after = 0, ready = 0;
    for (int i = 0; i < AXIS_COUNT; i++)
        es[i] = h_axis(i).state == MC_STATE_ERRORSTOP;
    for (int k = 1; k <= 5000 && !ready; k++) {
        h_cycle();
        MainReply r = h_reply();
        if (answered_at < 0 && r.ack_counter == c.counter) {
            answered_at = k;
            assert_true(r.accepted);
        }
        for (int i = 0; i < AXIS_COUNT; i++) {
            AxisState a = h_axis(i);
            int now = a.state == MC_STATE_ERRORSTOP;
            if (now && !es[i] && answered_at >= 0) {
                after++;
                print_message("axis %d ErrorStop %u (%s) %d cycles after the RESET's answer\n",
                              i + 1, (unsigned)a.error_id, a.error_text, k - answered_at);
            }
            es[i] = now;
        }
        MainStatus s = h_status();
        ready = s.motors_on && s.state == STATE_WAIT && !s.error;
    }
    assert_int_equal(after, 0);
    assert_true(answered_at > 1 && answered_at <= (int)(MAIN1_RESET_WAIT_S / H_T) + 1);
    MainStatus s = h_status();
    if (!ready)
        fail_msg("not ready after the RESET: %s", s.message);
    assert_string_equal(s.message, "position restored after a lost reference: axis 1");
    h_finish();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_restart_restores_the_count),
        cmocka_unit_test(test_restart_refuses_after_half_a_turn),
        cmocka_unit_test(test_reset_waits_for_the_brakes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
