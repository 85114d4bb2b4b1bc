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
        cmocka_unit_test(test_failure_raised),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
