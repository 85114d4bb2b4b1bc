/* test_main1_twin.c -- closed loop: Main1, ErrorHandling and the real axis programs against
 * the digital twin (twin: four simulated ACOPOS drives and the robot plant) as the
 * I/O driver, cycle by cycle on the emulated timeline (the bus cycle, then class #1, the
 * thesis layout's class-#1 programs: make bench-costs measures its cycles). Motors
 * on in the 8.3 order, the 9.6.1 move (80 m/s^2) with the exact model as feed-forward and
 * without: both reach the target, the lag error with the exact model at least 5x smaller. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "twin/twin.h"
#include "tests/main1/main1_harness.h"

static const char *const twin_table =
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
    "programs = AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, Jacobian1, Initial, "
    "ErrorHandling\n"
    "[io]\ndriver = twin\ndrive_params = twin/acopos.params\n";

typedef struct MoveFigures {
    double max_lag[3];      /* rad motor: the drives' lag error */
    double final_error;     /* m: |target - p_act| after settling */
    double peak_torque;     /* N m: |torque_act| */
} MoveFigures;

static MoveFigures run_move(int32_t ff)
{
    static const double target[3] = {-0.1, -0.75, 0.3};
    MoveFigures f;
    memset(&f, 0, sizeof f);
    h_register_io = twin_register;
    h_start(twin_table);
    h_motors_on(ff);
    h_cycles(250);   /* 0.1 s at rest: the drives settle under gravity */
    assert_true(h_move(target[0], target[1], target[2], 80.0).accepted);
    for (int k = 0; k < 2000 && (k < 10 || h_status().state != STATE_WAIT); k++) {
        h_cycle();
        MainStatus s = h_status();
        for (int i = 0; i < 3; i++) {
            AxisState a = h_axis(i);
            f.max_lag[i] = fmax(f.max_lag[i], fabs(a.lag_error));
            f.peak_torque = fmax(f.peak_torque, fabs(a.torque_act));
        }
        assert_false(s.error);
    }
    h_cycles(250);
    MainStatus s = h_status();
    assert_int_equal(s.state, STATE_WAIT);
    f.final_error = sqrt((target[0] - s.p_act[0]) * (target[0] - s.p_act[0]) +
                         (target[1] - s.p_act[1]) * (target[1] - s.p_act[1]) +
                         (target[2] - s.p_act[2]) * (target[2] - s.p_act[2]));
    h_finish();
    return f;
}

static void test_move_closed_loop(void **state)
{
    (void)state;
    MoveFigures ex = run_move(MODEL_FF_EXACT);
    MoveFigures no = run_move(MODEL_FF_NONE);
    printf("thesis-80 on the twin: exact ff: max lag %.5f %.5f %.5f rad motor, final %.2e m, "
           "peak torque %.2f N m\n", ex.max_lag[0], ex.max_lag[1], ex.max_lag[2], ex.final_error,
           ex.peak_torque);
    printf("                       no ff:    max lag %.5f %.5f %.5f rad motor, final %.2e m, "
           "peak torque %.2f N m\n", no.max_lag[0], no.max_lag[1], no.max_lag[2], no.final_error,
           no.peak_torque);
    /* reached: within 1e-4 m (resolver 65536 counts: 1e-4 rad motor ~ 2e-6 m at the plate,
     * the speed loop's integrator settling under gravity in 0.1 s) */
    assert_true(ex.final_error < 1e-4 && no.final_error < 1e-4);
    assert_true(ex.peak_torque <= 8.0 && no.peak_torque <= 8.0);   /* MotorTorqueMax */
    for (int i = 0; i < 3; i++)   /* issue 8/9: the exact model's lag error >= 5x smaller */
        assert_true(5.0 * ex.max_lag[i] <= no.max_lag[i]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_move_closed_loop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
