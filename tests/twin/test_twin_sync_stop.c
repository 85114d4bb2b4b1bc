/* test_twin_sync_stop.c -- the bus master's common stop ramp (twin/sync_stop.h)
 * against its specification: every axis at zero set speed from the same bus sample on, each
 * within its quick-stop deceleration, the set positions along the initial velocity direction,
 * the stop point s0 + v T_s / 2; the history (stale frames, speeds only from consecutive fresh
 * frames) and every refusal to plan (then the drives' own quick stop). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>

#include "twin/sync_stop.h"

#define T 400e-6 /* s: the bus cycle */

/* Two fresh frames one bus cycle apart: set speed v from s0 - v T to s0. */
static void feed(SyncStop *s, const double s0[4], const double v[4])
{
    double a[4], b[4];
    for (int i = 0; i < 4; i++) {
        a[i] = s0[i] - v[i] * T;
        b[i] = s0[i];
    }
    sync_stop_reset(s);
    sync_stop_observe(s, a, T);
    sync_stop_observe(s, b, T);
}

static void test_common_ramp(void **state)
{
    (void)state;
    /* axis 1 the fastest at its a_q; axis 4 slower but with half the deceleration: the
     * longest stop is max(300 / 4000, 140 / 2000) = 75 ms (axis 1) */
    const double s0[4] = {1.0, -2.0, 0.5, 3.0}, v[4] = {300.0, -100.0, 50.0, 140.0};
    const double a_q[4] = {4000.0, 4000.0, 4000.0, 2000.0};
    SyncStop s;
    feed(&s, s0, v);
    assert_int_equal(sync_stop_plan(&s, a_q), 0);
    uint32_t n = (uint32_t)ceil(0.075 / T - 1e-9); /* 187.5 -> 188 samples */
    assert_int_equal(s.n, n);
    assert_true(fabs(s.t_s - n * T) < 1e-15);
    double prev[4], v_prev[4];
    for (int i = 0; i < 4; i++) {
        prev[i] = s0[i];
        v_prev[i] = v[i];
    }
    int zero_from[4] = {-1, -1, -1, -1}, ended = 0;
    uint32_t j;
    for (j = 1; j < n + 10 && !ended; j++) {
        double set[4];
        ended = sync_stop_next(&s, set);
        for (int i = 0; i < 4; i++) {
            double vs = (set[i] - prev[i]) / T; /* the sampled set speed, as the drive's v_feed */
            /* within the axis' deceleration (rounding: 1e-9 of the step) */
            assert_true(fabs(vs - v_prev[i]) / T <= a_q[i] * (1.0 + 1e-6));
            /* never reverses */
            assert_true(vs * v[i] >= 0.0);
            if (vs == 0.0 && zero_from[i] < 0)
                zero_from[i] = (int)j;
            if (zero_from[i] >= 0)
                assert_true(vs == 0.0); /* and stays at 0 */
            /* along the initial direction: (set - s0) = u v with one u for every axis */
            double u = (set[0] - s0[0]) / v[0];
            assert_true(fabs((set[i] - s0[i]) - u * v[i]) < 1e-12 * (1.0 + fabs(s0[i])));
            prev[i] = set[i];
            v_prev[i] = vs;
        }
    }
    /* every axis' set speed is 0 from the same sample, N + 1 (t = T_s + T) */
    for (int i = 0; i < 4; i++)
        assert_int_equal(zero_from[i], (int)n + 1);
    /* QUICKSTOP (the drives' stop's end) after SYNC_STOP_SETTLE samples of the end position */
    assert_true(ended);
    assert_int_equal(j - 1, n + 1 + SYNC_STOP_SETTLE);
    /* the stop point: s0 + v T_s / 2 (the ramp's area) */
    for (int i = 0; i < 4; i++)
        assert_true(fabs(prev[i] - (s0[i] + v[i] * n * T / 2.0)) < 1e-12 * (1.0 + fabs(s0[i])));
}

/* A stale frame (a class-#1 cycle that ended late) is no new hand-over: the ramp's time counts
 * from the last fresh frame, so its first sample is two steps on; the speed is not measured
 * across the gap. */
static void test_stale_frames(void **state)
{
    (void)state;
    const double s0[4] = {0.0, 0.0, 0.0, 0.0}, v[4] = {100.0, 0.0, 0.0, 0.0};
    const double a_q[4] = {4000.0, 4000.0, 4000.0, 4000.0};
    SyncStop s;
    feed(&s, s0, v);
    sync_stop_observe(&s, s0, T); /* stale */
    assert_int_equal(s.age, 1);
    assert_int_equal(sync_stop_plan(&s, a_q), 0);
    double set[4];
    sync_stop_next(&s, set);
    double t = 2 * T;
    assert_true(fabs(set[0] - 100.0 * (t - t * t / (2 * s.t_s))) < 1e-12);
    /* after the gap a fresh frame 2 path steps on: the speed stays the one measured before */
    feed(&s, s0, v);
    sync_stop_observe(&s, s0, T);
    double s2[4] = {2 * 100.0 * T * 1.5, 0, 0, 0}; /* a step that would read 150 rad/s */
    sync_stop_observe(&s, s2, T);
    assert_true(s.v_last[0] == 100.0);
    assert_true(s.s_last[0] == s2[0]);
}

/* Every case the master cannot plan: then the drives' own quick stop (twin.c). */
static void test_refusals(void **state)
{
    (void)state;
    const double s0[4] = {0.0, 1.0, 2.0, 3.0}, v[4] = {10.0, 20.0, 30.0, 0.0};
    const double a_q[4] = {4000.0, 4000.0, 4000.0, 4000.0};
    SyncStop s;
    sync_stop_reset(&s);
    assert_int_equal(sync_stop_plan(&s, a_q), -1);   /* no frame at all */
    sync_stop_observe(&s, s0, T);
    assert_int_equal(sync_stop_plan(&s, a_q), -1);   /* one frame: no speed */
    feed(&s, s0, v);
    for (uint32_t k = 0; k < SYNC_STOP_STALE_MAX - 1; k++)
        sync_stop_observe(&s, s0, T);
    assert_int_equal(sync_stop_plan(&s, a_q), 0);    /* stale, but recent enough */
    sync_stop_observe(&s, s0, T);
    assert_int_equal(sync_stop_plan(&s, a_q), -1);   /* the PLC had stopped sending motion */
    assert_false(s.planned);
    double bad[4] = {0.0, NAN, 2.0, 3.0};
    feed(&s, bad, v);
    assert_int_equal(sync_stop_plan(&s, a_q), -1);   /* a set position not finite */
    feed(&s, s0, v);
    const double a0[4] = {4000.0, 0.0, 4000.0, 4000.0};
    assert_int_equal(sync_stop_plan(&s, a0), -1);    /* a deceleration not > 0 */
    const double an[4] = {4000.0, NAN, 4000.0, 4000.0};
    assert_int_equal(sync_stop_plan(&s, an), -1);
    /* all speeds 0: identical frames, no fresh pair, no plan (the robot at rest: the drives'
     * own quick stop from ~0 rad/s is that stop) */
    const double z[4] = {0, 0, 0, 0};
    feed(&s, s0, z);
    assert_int_equal(sync_stop_plan(&s, a_q), -1);   /* identical frames: no fresh pair */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_common_ramp),
        cmocka_unit_test(test_stale_frames),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
