/* test_path_sampler.c -- the sampler (rows at t = k·dt, the last one exactly at the end
 * time), the PathSegment dispatch, the status texts, and their error statuses. */
#include "tests/path/path_check.h"
#include "tests/support/reference.h"

static PathSegment ptp_segment(const double p0[3], const double p1[3], double acc)
{
    PathSegment seg;
    seg.kind = PATH_KIND_PTP;
    assert_status(path_ptp_init(&seg.u.ptp, p0, p1, acc), PATH_OK);
    return seg;
}

/* Collects every row, checks rows equal path_eval at their time, returns the count. */
static long long run(PathSampler *smp, double dt, double t_end, double *last_t)
{
    PathSample s, e;
    long long n = 0;
    double prev = -1.0;
    while (path_sampler_next(smp, &s)) {
        if (n < path_sampler_count(smp) - 1)
            assert_true(s.t == (double)n * dt); /* computed, not accumulated */
        assert_true(s.t > prev && s.t <= t_end);
        assert_status(path_eval(&smp->seg, s.t, &e), PATH_OK);
        assert_memory_equal(&s, &e, sizeof s);
        prev = s.t;
        n++;
    }
    *last_t = prev;
    assert_int_equal(path_sampler_next(smp, &s), 0); /* stays done */
    return n;
}

/* The reference move at the PLC cycle time 0.4 ms: ceil(tf/dt) + 1 rows, the last one at
 * tf exactly, at p1 exactly. */
static void test_reference_move(void **state)
{
    const double dts[] = {REF_CYCLE_S, 1e-3, 2e-3, 0.0123, 1.0};
    PathSegment seg = ptp_segment(ref_home_model, ref_target1, REF_ACC1_MPS2);
    size_t i;
    (void)state;
    for (i = 0; i < sizeof(dts) / sizeof(dts[0]); i++) {
        PathSampler smp;
        PathSample s;
        double tf, last;
        long long n;
        assert_status(path_end_time(&seg, &tf), PATH_OK);
        assert_true(tf == seg.u.ptp.tf);
        assert_status(path_sampler_init(&smp, &seg, dts[i]), PATH_OK);
        assert_int_equal(path_sampler_count(&smp), (long long)ceil(tf / dts[i]) + 1);
        n = run(&smp, dts[i], tf, &last);
        assert_int_equal(n, path_sampler_count(&smp));
        assert_true(last == tf);
        assert_status(path_eval(&seg, tf, &s), PATH_OK);
        assert_true(memcmp(s.p, ref_target1, sizeof s.p) == 0);
    }
}

/* A line jog 0 -> 1 m/s at 1.5 m/s² (cubic): tf = 1 s exactly. */
static PathSegment unit_jog(void)
{
    const double p[3] = {0.0, -0.7, 0.0}, dir[3] = {1.0, 0.0, 0.0};
    PathSegment seg;
    seg.kind = PATH_KIND_LINE_JOG;
    assert_status(path_line_jog_init(&seg.u.line, p, dir, 0.0, 1.0, 1.5, PATH_PROFILE_CUBIC),
                  PATH_OK);
    assert_true(seg.u.line.vc.tf == 1.0);
    return seg;
}

/* The rows of [0, span] at dt: `rows` of them, the last exactly at span. */
static void expect_rows(const PathSegment *seg, double dt, double span, long long rows)
{
    PathSampler smp;
    double last;
    assert_status(path_sampler_init_span(&smp, seg, dt, span), PATH_OK);
    assert_int_equal(path_sampler_count(&smp), rows);
    assert_int_equal(run(&smp, dt, span, &last), rows);
    assert_true(last == span);
}

/* An end time that is a multiple of dt gets no extra row; one within rounding of a
 * multiple neither. */
static void test_grid_edges(void **state)
{
    PathSegment seg = unit_jog();
    PathSampler smp;
    double last;
    (void)state;
    /* tf = 1 s, dt = 0.25: 5 rows */
    assert_status(path_sampler_init(&smp, &seg, 0.25), PATH_OK);
    assert_int_equal(path_sampler_count(&smp), 5);
    assert_int_equal(run(&smp, 0.25, 1.0, &last), 5);
    assert_true(last == 1.0);
    /* 0.9/0.03 = 30.000000000000004 in doubles: 31 rows (0 .. 0.87, then 0.9), not 32 */
    assert_true(0.9 / 0.03 > 30.0);
    expect_rows(&seg, 0.03, 0.9, 31);
    /* 0.3/0.1 = 2.9999999999999996: 4 rows 0, 0.1, 0.2, 0.3 */
    expect_rows(&seg, 0.1, 0.3, 4);
    /* a jog sampled past its ramp, at constant speed: 0, 0.4, ..., 2.8, 3.0 */
    expect_rows(&seg, 0.4, 3.0, 9);
}

/* A zero-length move gives one row at t = 0; so does a span of 0 on any path; a dt larger
 * than the end time gives the rows at 0 and tf. */
static void test_short_spans(void **state)
{
    const double p[3] = {0.0, -0.7, 0.0}, dir[3] = {1.0, 0.0, 0.0};
    PathSegment seg = ptp_segment(p, p, 80.0);
    PathSampler smp;
    PathSample s;
    double last;
    (void)state;
    assert_status(path_sampler_init(&smp, &seg, REF_CYCLE_S), PATH_OK);
    assert_int_equal(path_sampler_count(&smp), 1);
    assert_int_equal(path_sampler_next(&smp, &s), 1);
    assert_true(s.t == 0.0 && s.p[0] == p[0] && s.p[1] == p[1] && s.p[2] == p[2]);
    assert_int_equal(path_sampler_next(&smp, &s), 0);

    assert_status(path_sampler_init_span(&smp, &seg, 1.0, 0.0), PATH_OK);
    assert_int_equal(path_sampler_count(&smp), 1);

    seg = ptp_segment(p, dir, 80.0);
    assert_status(path_sampler_init(&smp, &seg, 10.0), PATH_OK);
    assert_int_equal(path_sampler_count(&smp), 2);
    assert_int_equal(run(&smp, 10.0, seg.u.ptp.tf, &last), 2);
    assert_true(last == seg.u.ptp.tf);
}

/* The sampler keeps its own copy of the segment. */
static void test_copy(void **state)
{
    PathSegment seg;
    PathSampler smp;
    PathSample s;
    (void)state;
    seg.kind = PATH_KIND_CIRCLE_JOG;
    assert_status(path_circle_jog_init(&seg.u.circle, ref_circle_centre, REF_CIRCLE_RADIUS_M,
                                       0.0, 0.0, REF_CIRCLE_SPEED_RADPS,
                                       REF_CIRCLE_ACC_RADPS2, PATH_PROFILE_QUINTIC),
                  PATH_OK);
    assert_status(path_sampler_init(&smp, &seg, REF_CYCLE_S), PATH_OK);
    memset(&seg, 0xff, sizeof seg);
    /* quintic ramp: tf = 15·Δω/(8·acc) = 0.0375 s */
    assert_int_equal(path_sampler_count(&smp),
                     (long long)ceil(0.0375 / REF_CYCLE_S - 1e-9) + 1);
    while (path_sampler_next(&smp, &s))
        assert_close(hypot(s.p[0], s.p[2]), REF_CIRCLE_RADIUS_M, 4 * EPS);
    assert_true(s.t == 15.0 * REF_CIRCLE_SPEED_RADPS / (8.0 * REF_CIRCLE_ACC_RADPS2));
}

/* Every refused init leaves the sampler untouched: PATH_BAD_INPUT (NULLs, an unknown
 * kind, a non-finite span), PATH_BAD_DT, PATH_BAD_TIME (a span ending before the start,
 * or so long that the path overflows at its end: 10 m/s for 1e308 s), PATH_TOO_MANY_STEPS
 * (more than 2^52 cycles, or a cycle time that underflows). */
static void test_init_errors(void **state)
{
    PathSegment seg = ptp_segment(ref_home_model, ref_target2, REF_ACC2_MPS2), bad = seg, jog;
    const double c[3] = {0.0, -0.7, 0.0}, dir[3] = {1.0, 0.0, 0.0};
    const double bad_dt[] = {0.0, -0.0, -4e-4, NAN, INFINITY, -INFINITY};
    PathSampler smp;
    size_t i;
    (void)state;
    bad.kind = (PathKind)42;
    jog.kind = PATH_KIND_LINE_JOG;
    assert_status(path_line_jog_init(&jog.u.line, c, dir, 0.0, 10.0, 100.0, PATH_PROFILE_CUBIC),
                  PATH_OK);
    fill_marker(&smp, sizeof smp);
    assert_status(path_sampler_init(NULL, &seg, 4e-4), PATH_BAD_INPUT);
    assert_status(path_sampler_init(&smp, NULL, 4e-4), PATH_BAD_INPUT);
    assert_status(path_sampler_init(&smp, &bad, 4e-4), PATH_BAD_INPUT);
    assert_status(path_sampler_init_span(&smp, &bad, 4e-4, 1.0), PATH_BAD_INPUT);
    assert_status(path_sampler_init_span(&smp, &seg, 4e-4, NAN), PATH_BAD_INPUT);
    assert_status(path_sampler_init_span(&smp, &seg, 4e-4, INFINITY), PATH_BAD_INPUT);
    for (i = 0; i < sizeof(bad_dt) / sizeof(bad_dt[0]); i++) {
        assert_status(path_sampler_init(&smp, &seg, bad_dt[i]), PATH_BAD_DT);
        assert_status(path_sampler_init_span(&smp, &seg, bad_dt[i], 1.0), PATH_BAD_DT);
    }
    assert_status(path_sampler_init_span(&smp, &seg, 4e-4, -1.0), PATH_BAD_TIME);
    assert_status(path_sampler_init_span(&smp, &jog, 1e300, 1e308), PATH_BAD_TIME);
    assert_status(path_sampler_init_span(&smp, &seg, 1e-12, 1e6), PATH_TOO_MANY_STEPS);
    assert_status(path_sampler_init(&smp, &seg, 1e-310), PATH_TOO_MANY_STEPS);
    assert_true(is_marker(&smp, sizeof smp));
    /* exactly 2^52 cycles still count exactly */
    assert_status(path_sampler_init_span(&smp, &seg, 1.0, PATH_SAMPLER_MAX_STEPS), PATH_OK);
    assert_int_equal(path_sampler_count(&smp), (long long)PATH_SAMPLER_MAX_STEPS + 1);
}

/* next / count on nothing; the dispatch (path_eval, path_end_time) on NULLs and an
 * unknown kind, outputs untouched. */
static void test_next_and_dispatch_errors(void **state)
{
    PathSegment seg = ptp_segment(ref_home_model, ref_target2, REF_ACC2_MPS2), bad = seg;
    PathSampler smp;
    PathSample s;
    double tf = 7.0;
    (void)state;
    bad.kind = (PathKind)42;
    assert_status(path_sampler_init(&smp, &seg, REF_CYCLE_S), PATH_OK);
    assert_int_equal(path_sampler_next(NULL, &s), 0);
    assert_int_equal(path_sampler_next(&smp, NULL), 0);
    assert_int_equal(path_sampler_count(NULL), 0);
    fill_marker(&s, sizeof s);
    assert_status(path_eval(NULL, 0.0, &s), PATH_BAD_INPUT);
    assert_status(path_eval(&bad, 0.0, &s), PATH_BAD_INPUT);
    assert_status(path_eval(&seg, -1.0, &s), PATH_BAD_TIME);
    assert_true(is_marker(&s, sizeof s));
    assert_status(path_end_time(NULL, &tf), PATH_BAD_INPUT);
    assert_status(path_end_time(&seg, NULL), PATH_BAD_INPUT);
    assert_status(path_end_time(&bad, &tf), PATH_BAD_INPUT);
    assert_true(tf == 7.0);
}

/* Every status has its own text; unknown values say so. */
static void test_status_text(void **state)
{
    int a, b;
    (void)state;
    assert_string_equal(path_status_str(PATH_OK), "ok");
    for (a = PATH_OK; a <= PATH_TOO_MANY_STEPS; a++) {
        const char *sa = path_status_str((PathStatus)a);
        assert_non_null(sa);
        assert_true(strlen(sa) > 1);
        assert_string_not_equal(sa, "unknown status");
        for (b = a + 1; b <= PATH_TOO_MANY_STEPS; b++)
            assert_string_not_equal(sa, path_status_str((PathStatus)b));
    }
    assert_string_equal(path_status_str((PathStatus)99), "unknown status");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_move),
        cmocka_unit_test(test_grid_edges),
        cmocka_unit_test(test_short_spans),
        cmocka_unit_test(test_copy),
        cmocka_unit_test(test_init_errors),
        cmocka_unit_test(test_next_and_dispatch_errors),
        cmocka_unit_test(test_status_text),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
