/* test_delay_align.c -- the 12.2 aligner alone (tasks/delay_align.h): the delay rule, the set
 * position and torque of one seq sent together, torques held between samples, the delay
 * changed only across equal entries (rest) so a source switch never makes the set position
 * jump, late and out-of-order torques counted, bad input refused, a restart that forgets the
 * history. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "tasks/delay_align.h"

/* ceil(T_model / T1) + 1 class-#1 cycles (header); the exact model of class #1: 1. */
static void test_delay_rule(void **state)
{
    (void)state;
    assert_int_equal(delay_align_delay(3200000, 400000), 9);
    assert_int_equal(delay_align_delay(62400000, 400000), 157);
    assert_int_equal(delay_align_delay(0, 400000), 1);
    assert_int_equal(delay_align_delay(3300000, 400000), 10);   /* not a multiple: rounds up */
    assert_int_equal(delay_align_delay(1000000000, 400000), -1); /* longer than the ring */
    assert_int_equal(delay_align_delay(3200000, 0), -1);
}

/* A ramp θ = seq (rad, every axis), a model sampling every 8 seqs with τ = seq: with D = 9
 * the set position sent in cycle k is seq k - 9 and the torque the newest sample <= it. */
static void test_aligned_ramp(void **state)
{
    static DelayAlign a;
    DelayAlignOut o;
    (void)state;
    delay_align_init(&a, 9);
    assert_int_equal(delay_align_output(&a, &o), -1);  /* nothing pushed yet */
    for (uint64_t k = 1; k <= 200; k++) {
        double th[4] = {(double)k, (double)k, (double)k, (double)k};
        assert_int_equal(delay_align_push_set(&a, k, th), 0);
        /* the model's sample of seq s = 8n + 1 arrives 8 cycles later */
        if (k > 8 && (k - 9) % 8 == 0) {
            double tau[4] = {(double)(k - 8), 0, 0, 0};
            assert_int_equal(delay_align_push_torque(&a, k - 8, tau), 0);
        }
        assert_int_equal(delay_align_output(&a, &o), 0);
        if (k > 9) {
            assert_int_equal(o.seq, k - 9);
            assert_int_equal(o.delay, 9);
            assert_true(o.theta[0] == (double)(k - 9));
        }
        if (k >= 18) {
            assert_true(o.tau_seq <= o.seq && o.tau_age <= 7);
            assert_true(o.tau[0] == (double)o.tau_seq);
        }
    }
    assert_int_equal(a.late, 0);
}

/* At rest for 200 cycles with D = 157 (DynModel2), then D = 9 (DynModel1) and a move: the
 * delay drops at once across the equal entries, the set position never jumps (steps of the
 * ramp only), and when D grows again at rest after the move the end pose is held. */
static void test_delay_changes_only_at_rest(void **state)
{
    static DelayAlign a;
    DelayAlignOut o;
    double last = 0.0;
    (void)state;
    delay_align_init(&a, 157);
    for (uint64_t k = 1; k <= 600; k++) {
        double x = k <= 200 ? 0.0 : (k <= 300 ? 0.001 * (double)(k - 200) : 0.1);
        double th[4] = {x, x, x, x};
        if (k == 190)
            assert_int_equal(delay_align_set_delay(&a, 9), 0);
        if (k == 350)
            assert_int_equal(delay_align_set_delay(&a, 157), 0);
        assert_int_equal(delay_align_push_set(&a, k, th), 0);
        assert_int_equal(delay_align_output(&a, &o), 0);
        assert_true(fabs(o.theta[0] - last) <= 0.001 + 1e-15);  /* never more than one ramp step */
        last = o.theta[0];
        if (k >= 190 && k < 350)
            assert_int_equal(o.delay, 9);      /* dropped at once: the skipped entries were equal */
        if (k > 300 + 9 && k < 350)
            assert_true(o.theta[0] == 0.1);
    }
    assert_int_equal(o.delay, 157);             /* grown back while holding the end pose */
    assert_true(o.theta[0] == 0.1);
}

/* While moving the delay does not change (the motion is never stretched or cut); the change
 * waits for rest. */
static void test_no_delay_change_while_moving(void **state)
{
    static DelayAlign a;
    DelayAlignOut o;
    (void)state;
    delay_align_init(&a, 9);
    for (uint64_t k = 1; k <= 100; k++) {
        double th[4] = {0.01 * (double)k, 0, 0, 0};
        if (k == 50)
            delay_align_set_delay(&a, 20);
        delay_align_push_set(&a, k, th);
        delay_align_output(&a, &o);
        if (k > 9)
            assert_int_equal(o.delay, 9);
    }
}

/* A torque whose seq was already sent is late (counted, still the newest for later cycles);
 * an older one than stored is refused; the same seq twice is ignored; non-finite set values
 * are refused and a torque's non-finite entries become 0 (never a NaN to the drive). */
static void test_late_and_bad_input(void **state)
{
    static DelayAlign a;
    DelayAlignOut o;
    double th[4] = {0, 0, 0, 0}, tau[4] = {1, 2, 3, 4};
    (void)state;
    delay_align_init(&a, 2);
    for (uint64_t k = 1; k <= 10; k++) {
        th[0] = (double)k;
        delay_align_push_set(&a, k, th);
        delay_align_output(&a, &o);
    }
    assert_int_equal(o.seq, 8);
    assert_int_equal(delay_align_push_torque(&a, 5, tau), 1);   /* seq 5 < 8 sent: late */
    assert_int_equal(a.late, 1);
    assert_int_equal(delay_align_push_torque(&a, 5, tau), 0);   /* the same again: ignored */
    assert_int_equal(delay_align_push_torque(&a, 4, tau), -1);  /* older: refused */
    assert_int_equal(a.dropped, 1);
    th[0] = NAN;
    assert_int_equal(delay_align_push_set(&a, 11, th), -1);
    th[0] = 11;
    assert_int_equal(delay_align_push_set(&a, 10, th), -1);     /* not after the newest */
    double bad[4] = {NAN, INFINITY, 1, 1};
    assert_int_equal(delay_align_push_torque(&a, 9, bad), 0);
    assert_int_equal(delay_align_push_set(&a, 11, th), 0);
    assert_int_equal(delay_align_output(&a, &o), 0);
    assert_int_equal(o.tau_seq, 9);
    assert_true(o.tau[0] == 0.0 && o.tau[1] == 0.0 && o.tau[2] == 1.0);
    assert_int_equal(delay_align_set_delay(&a, DELAY_ALIGN_RING), -1);
}

/* A ramp with D = 157, then a restart at a pose of its own (a stop, a homing): the first set
 * position sent is that pose and it is held while the delay builds up again, none of the
 * ramp's history (the soak's finding 9); the wanted delay stays in force. */
static void test_restart_forgets_history(void **state)
{
    static DelayAlign a;
    DelayAlignOut o;
    (void)state;
    delay_align_init(&a, 157);
    uint64_t k = 1;
    for (; k <= 300; k++) {
        double th[4] = {(double)k, 0, 0, 0};
        double tau[4] = {1.0, 0, 0, 0};
        assert_int_equal(delay_align_push_set(&a, k, th), 0);
        assert_int_equal(delay_align_push_torque(&a, k, tau), 0);
        assert_int_equal(delay_align_output(&a, &o), 0);
    }
    assert_true(o.theta[0] == 300.0 - 157.0);
    delay_align_restart(&a);
    assert_int_equal(a.target, 157);
    for (; k <= 700; k++) {
        double th[4] = {-5.0, 0, 0, 0};   /* the pose the axes stand at */
        assert_int_equal(delay_align_push_set(&a, k, th), 0);
        assert_int_equal(delay_align_output(&a, &o), 0);
        assert_true(o.theta[0] == -5.0);
        assert_true(o.tau[0] == 0.0 && o.tau_seq == 0);   /* no torque of the old path */
    }
    assert_int_equal(o.delay, 157);   /* built up again while at rest */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_delay_rule),
        cmocka_unit_test(test_aligned_ramp),
        cmocka_unit_test(test_delay_changes_only_at_rest),
        cmocka_unit_test(test_no_delay_change_while_moving),
        cmocka_unit_test(test_late_and_bad_input),
        cmocka_unit_test(test_restart_forgets_history),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
