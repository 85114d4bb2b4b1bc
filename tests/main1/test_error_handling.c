/* test_error_handling.c -- ErrorHandling's reactions under the runtime with the real axis
 * layer and ideal drives (main1_harness.h): a drive fault (axis in ErrorStop) and a lag
 * error over ERROR_LAG_LIMIT_MOTOR stop every axis and put Main1 in STATE_ERROR, commands are
 * refused until a reset, which brings the axes back from their actual positions; the
 * runtime's safe stop after a cycle-time violation decelerates the axes with MC_Stop (no
 * deceleration above the configured one), is listed, and a reset recovers. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "tasks/AxisConfig.h"
#include "tasks/ErrorHandling.h"
#include "tests/main1/main1_harness.h"

static void start_moving(void)
{
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    assert_true(h_move(-0.1, -0.75, 0.3, 80.0).accepted);
    h_until_state(STATE_MOVING, 100);
    h_cycles(80);   /* 32 ms: near the peak speed */
}

/* After a reset: STATE_WAIT, the motors on again, a move taken and completed. */
static void check_recovery(void)
{
    MainReply r = h_code(CMD_RESET);
    assert_true(r.accepted);
    assert_int_equal(h_status().state, STATE_WAIT);
    for (int k = 0; k < 2500 && !h_status().motors_on; k++)
        h_cycle();
    MainStatus s = h_status();
    assert_true(s.motors_on);
    assert_false(s.error);
    for (int i = 0; i < 3; i++) {   /* from the actual position: no jump (1e-9 rad motor) */
        AxisState a = h_axis(i);
        assert_true(a.cyclic_active);
        assert_true(fabs(a.s_set - a.s_act) < 1e-9);
    }
    r = h_move(0.0, -0.8, 0.0, 50.0);
    assert_true(r.accepted);
    h_until_state(STATE_MOVING, 100);
    h_until_state(STATE_WAIT, 20000);
    s = h_status();
    assert_true(fabs(s.p_set[0]) < 1e-9 && fabs(s.p_set[1] + 0.8) < 1e-9 && fabs(s.p_set[2]) < 1e-9);
}

static void test_axis_error_stops_all(void **state)
{
    (void)state;
    start_moving();
    fake_drive_fault(&H.drv[1], DRIVE_ERR_LAG, 1);   /* its cause persists for now */
    h_cycles(10);
    MainStatus s = h_status();
    assert_int_equal(s.state, STATE_ERROR);
    ErrorList l = h_errors();
    assert_true(l.count >= 1);
    assert_string_equal(l.entry[0].source, "Axis_01");
    assert_int_equal(l.entry[0].code, MC_ERR_DRIVE_FAULT);
    assert_true(l.entry[0].stops);
    assert_non_null(strstr(l.entry[0].text, "axis 2 ErrorStop"));
    h_cycles(200);   /* the others ramp down with MC_Stop */
    for (int i = 0; i < AXIS_COUNT; i++) {
        AxisState a = h_axis(i);
        assert_true(i == 1 ? a.state == MC_STATE_ERRORSTOP
                           : a.state == MC_STATE_STOPPING || a.state == MC_STATE_STANDSTILL);
        assert_true(fabs(a.v_act) < 1e-6);
    }
    MainReply r = h_move(0.0, -0.8, 0.0, 50.0);
    assert_false(r.accepted);
    assert_string_equal(r.reason, "error: the axes were stopped: reset first");
    H.drv[1].cause = 0;   /* the cause is gone */
    check_recovery();
    h_finish();
}

static void test_lag_error_over_limit(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    H.drv[0].tau = 0.2;   /* a sluggish axis 1: its lag grows far beyond 1 rad motor */
    assert_true(h_move(-0.1, -0.75, 0.3, 80.0).accepted);
    h_until_state(STATE_ERROR, 2000);
    ErrorList l = h_errors();
    assert_int_equal(l.entry[0].code, ERR_CODE_LAG);
    assert_string_equal(l.entry[0].source, "Axis_00");
    assert_true(l.entry[0].stops);
    H.drv[0].tau = H_DRIVE_TAU;
    h_cycles(500);
    check_recovery();
    h_finish();
}

/* The runtime's safe stop: the violation is recorded as the timeline records it and service
 * mode calls the hooks as the supervisor does; class #1 then runs on (the stop is the
 * application's, through the axis layer). */
static void test_safe_stop_after_violation(void **state)
{
    (void)state;
    start_moving();
    int64_t t = (int64_t)H.cycle * 400000;
    plc_runtime_violation(H.rt, 0, H.cycle, 2, t - 400000, t - 400000, t + 400000);
    plc_runtime_enter_service_mode(H.rt, t + 400000);
    double v_old[3];
    for (int i = 0; i < 3; i++)
        v_old[i] = H.drv[i].meas.v_act;
    double peak_decel = 0.0;
    for (int k = 0; k < 500; k++) {
        h_cycle();
        for (int i = 0; i < 3; i++) {
            double v = H.drv[i].meas.v_act;
            double dec = fabs(v - v_old[i]) / H_T;
            if (k > 3 && dec > peak_decel)   /* from the cycle MC_Stop acts */
                peak_decel = dec;
            v_old[i] = v;
        }
    }
    MainStatus s = h_status();
    assert_int_equal(s.state, STATE_ERROR);
    ErrorList l = h_errors();
    assert_int_equal(l.entry[0].code, ERR_CODE_SAFE_STOP);
    assert_string_equal(l.entry[0].source, "runtime");
    for (int i = 0; i < 3; i++)
        assert_true(fabs(H.drv[i].meas.v_act) < 1e-6);   /* stopped */
    /* controlled: the drives (a lag behind the set ramp) never brake harder than MC_Stop's
     * deceleration, 1e-6 relative for rounding */
    assert_true(peak_decel <= AXIS_STOP_DECEL_MOTOR * (1.0 + 1e-6));
    assert_true(peak_decel > 0.1 * AXIS_STOP_DECEL_MOTOR);   /* and they did brake */
    check_recovery();
    h_finish();
}

/* A RESET while the other axes still run their MC_Stop ramps (soak seed 3, fault mean 3 s,
 * t = 63.3868 s: axis 1 still Stopping, its cyclic move refused with 1005, the restart took
 * that for a lost axis and switched axis 1 off, whose brake signal stopped axes 2-3 with
 * 1105). PLCopen: MC_Reset leaves ErrorStop only at standstill, MC_Stop is Done at rest. So
 * the RESET is answered (accepted) once every axis stands, within MAIN1_RESET_WAIT_S; no
 * axis powered at the RESET loses its power, none goes to ErrorStop again, no new stop is
 * latched, and the robot ends ready (motors on, STATE_WAIT, every axis cyclic). */
static uint32_t stops_latched(void)
{
    ErrorStatus es;
    assert_int_equal(plc_client_read(H.rt, H.pv_estatus, &error_status_type, &es), 0);
    return es.stops;
}

/* Axis 2 faults 80 ms into the move (the arms fast), the others ramp down with MC_Stop;
 * returns with the RESET written, 2 ms into the ramps. */
static void reset_into_ramps(void)
{
    start_moving();
    h_cycles(120);
    fake_drive_fault(&H.drv[1], DRIVE_ERR_LAG, 0);   /* FAULT_RESET clears it */
    h_until_state(STATE_ERROR, 10);
    h_cycles(5);
    double v0 = 0.0;
    for (int i = 0; i < 3; i++)
        if (i != 1)
            v0 = fmax(v0, fabs(H.drv[i].meas.v_act));
    /* still ramping, or the test means nothing: over 62.8 rad/s motor is at least 20 ms of
     * ramp left at 3141.6 rad/s^2 */
    assert_true(v0 > 0.02 * AXIS_STOP_DECEL_MOTOR);
    assert_int_equal(h_axis(0).state, MC_STATE_STOPPING);
    MainCommand c = {.code = CMD_RESET, .counter = ++H.counter};
    h_write_command(&c);
}

static void test_reset_during_stop_ramp(void **state)
{
    (void)state;
    reset_into_ramps();
    uint32_t stops = stops_latched();
    int on[AXIS_COUNT], es[AXIS_COUNT], lost = 0, errorstops = 0, answered_at = -1, moving = 0;
    for (int i = 0; i < AXIS_COUNT; i++) {
        on[i] = h_axis(i).power_on;
        es[i] = h_axis(i).state == MC_STATE_ERRORSTOP;   /* axis 2, until MC_Reset */
    }
    assert_true(on[0] && !on[1] && on[2] && on[3]);
    int ready = 0;
    /* the answer within MAIN1_RESET_WAIT_S, then the restart (8 cycles and axis 2's power-on
     * and homing) and the cyclic move: 1 s is ample */
    for (int k = 1; k <= 2500 && !ready; k++) {
        h_cycle();
        MainReply r = h_reply();
        if (answered_at < 0 && r.ack_counter == H.counter) {
            answered_at = k;
            assert_true(r.accepted);
            for (int i = 0; i < AXIS_COUNT; i++) {   /* answered when every axis stands */
                AxisState a = h_axis(i);
                moving += (a.state == MC_STATE_STOPPING && !a.done) ||
                          (a.power_on && !(fabs(a.v_act) <= 1.0));
            }
        }
        for (int i = 0; i < AXIS_COUNT; i++) {
            AxisState a = h_axis(i);
            if (on[i] && !a.power_on) {
                lost++;
                print_message("axis %d switched off at cycle %d after the RESET: %u %s\n",
                              i + 1, k, (unsigned)a.error_id, a.error_text);
            }
            on[i] = a.power_on;
            int now = a.state == MC_STATE_ERRORSTOP;
            if (now && !es[i]) {
                errorstops++;
                print_message("axis %d ErrorStop %u (%s) at cycle %d after the RESET\n", i + 1,
                              (unsigned)a.error_id, a.error_text, k);
            }
            es[i] = now;
        }
        MainStatus s = h_status();
        ready = s.motors_on && s.state == STATE_WAIT && !s.error;
    }
    assert_int_equal(lost, 0);
    assert_int_equal(errorstops, 0);
    assert_int_equal(moving, 0);
    assert_true(answered_at > 1);   /* not at once: the ramps ran */
    assert_true(answered_at <= (int)(MAIN1_RESET_WAIT_S / H_T) + 1);
    assert_true(ready);
    for (int i = 0; i < AXIS_COUNT; i++) {
        AxisState a = h_axis(i);
        assert_false(a.error);
        assert_int_equal(a.state, MC_STATE_SYNCHRONIZED_MOTION);
    }
    assert_int_equal(stops_latched(), stops);   /* no new stop */
    MainReply r = h_move(0.0, -0.8, 0.0, 50.0);  /* and it moves */
    assert_true(r.accepted);
    h_until_state(STATE_MOVING, 100);
    h_until_state(STATE_WAIT, 20000);
    h_finish();
}

/* An axis that does not come to rest within MAIN1_RESET_WAIT_S (a sluggish drive: its
 * position loop's lag 0.2 s, so from > 60 rad/s it is still over 1 rad/s after 0.8 s):
 * the RESET is refused, "reset: axes still stopping", STATE_ERROR stays and no axis
 * changes its power; a RESET once it stands is accepted and the robot recovers. */
static void test_reset_refused_while_stopping(void **state)
{
    (void)state;
    reset_into_ramps();
    int f = fabs(H.drv[0].meas.v_act) > fabs(H.drv[2].meas.v_act) ? 0 : 2;   /* the faster */
    H.drv[f].tau = 0.2;
    int on0 = h_axis(0).power_on, onf = h_axis(f).power_on;
    MainReply r = h_reply();
    int k = 0;
    for (; k < 2500 && r.ack_counter != H.counter; k++) {
        h_cycle();
        r = h_reply();
    }
    assert_int_equal(r.ack_counter, H.counter);
    assert_false(r.accepted);
    assert_string_equal(r.reason, "reset: axes still stopping");
    /* the bound, to the cycle: refused in the first cycle past MAIN1_RESET_WAIT_S */
    assert_true(k >= (int)(MAIN1_RESET_WAIT_S / H_T) && k <= (int)(MAIN1_RESET_WAIT_S / H_T) + 2);
    assert_int_equal(h_status().state, STATE_ERROR);
    assert_int_equal(h_axis(0).power_on, on0);
    assert_int_equal(h_axis(f).power_on, onf);
    assert_true(fabs(H.drv[f].meas.v_act) > 1.0);   /* it was still moving */
    H.drv[f].tau = H_DRIVE_TAU;
    h_cycles(500);
    check_recovery();
    h_finish();
}

/* A program's plc_fail: an ERROR stops the axes and is listed with the program's name and
 * status; a WARNING (Main1's workspace refusal) is listed and stops nothing. */
static int raise_now;
static void raiser_cyclic(PlcContext *ctx, void *user)
{
    (void)user;
    if (raise_now) {
        plc_fail(ctx, raise_now == 1 ? PLC_FAIL_ERROR : PLC_FAIL_WARNING, 42, "raiser: test %d",
                 raise_now);
        raise_now = 0;
    }
}

static void test_failure_raised(void **state)
{
    (void)state;
    static const char *const table =
        "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
        "programs = FakeBus, AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, Raiser, "
        "ErrorHandling\n";
    static const PlcProgram raiser = {"Raiser", NULL, raiser_cyclic, NULL, NULL};
    h_extra = &raiser;
    h_start(table);
    h_extra = NULL;
    h_motors_on(MODEL_FF_EXACT);
    raise_now = 2;
    h_cycles(3);
    ErrorList l = h_errors();
    assert_string_equal(l.entry[0].source, "Raiser");
    assert_int_equal(l.entry[0].code, 42);
    assert_false(l.entry[0].stops);
    assert_int_equal(h_status().state, STATE_WAIT);
    raise_now = 1;
    h_cycles(3);
    l = h_errors();
    assert_string_equal(l.entry[0].text, "raiser: test 1");
    assert_true(l.entry[0].stops);
    assert_int_equal(h_status().state, STATE_ERROR);
    check_recovery();
    h_finish();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axis_error_stops_all),
        cmocka_unit_test(test_lag_error_over_limit),
        cmocka_unit_test(test_safe_stop_after_violation),
        cmocka_unit_test(test_reset_during_stop_ramp),
        cmocka_unit_test(test_reset_refused_while_stopping),
        cmocka_unit_test(test_failure_raised),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
