/* test_path_ptp.c -- the quintic point-to-point move (thesis 5.1, 5.1.1): the
 * time-optimal end time, the peak acceleration, boundary conditions, velocity and
 * acceleration as derivatives, the straight line, and every error status. */
#include "tests/path/path_check.h"
#include "tests/support/reference.h"

typedef struct Move {
    double p0[3], p1[3], acc;
} Move;

/* The thesis reference moves (MODEL.md), a general one, a tiny and a huge one. */
static const Move moves[] = {
    {REF_HOME_MODEL, REF_TARGET1, REF_ACC1_MPS2},
    {REF_HOME_MODEL, REF_TARGET2, REF_ACC2_MPS2},
    {{0.2, -0.9, -0.1}, {-0.25, -0.61, 0.35}, 5.0},
    {{1.0, 2.0, 3.0}, {1.000001, 2.0, 3.0}, 1.0},
    {{-300.0, 100.0, 40.0}, {500.0, -200.0, -100.0}, 1000.0},
};
#define NMOVES ((int)(sizeof(moves) / sizeof(moves[0])))

static PathPtp make(const Move *mv)
{
    PathPtp m;
    assert_status(path_ptp_init(&m, mv->p0, mv->p1, mv->acc), PATH_OK);
    return m;
}

static PathSample at(const PathPtp *m, double t)
{
    PathSample s;
    assert_status(path_ptp_eval(m, t, &s), PATH_OK);
    return s;
}

static double move_distance(const Move *mv)
{
    return dist3(mv->p1, mv->p0);
}

/* tf = sqrt(10·d·√3/(3·Acc)), computed here independently of the library. */
static void test_end_time(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < NMOVES; k++) {
        PathPtp m = make(&moves[k]);
        double d = move_distance(&moves[k]);
        double want = sqrt(10.0 * d * sqrt(3.0) / (3.0 * moves[k].acc));
        double tf;
        assert_close(m.d, d, 4 * EPS * d);
        assert_close(m.tf, want, 4 * EPS * want);
        assert_status(path_ptp_end_time(d, moves[k].acc, &tf), PATH_OK);
        assert_close(tf, want, 4 * EPS * want);
    }
    /* A number to hold on to: d = 1 m at Acc = 10√3/3 m/s² takes exactly 1 s. */
    {
        double tf;
        assert_status(path_ptp_end_time(1.0, 10.0 * sqrt(3.0) / 3.0, &tf), PATH_OK);
        assert_close(tf, 1.0, 4 * EPS);
        assert_status(path_ptp_end_time(0.0, 80.0, &tf), PATH_OK);
        assert_true(tf == 0.0);
    }
}

/* Peak |a| over a dense sampling equals Acc. Near the first peak τ* = 1/2 - √3/6 the
 * Taylor series of σ'' = 60τ - 180τ² + 120τ³ ends after three terms:
 * σ''(τ* + δ) = 10√3/3 - 60√3·δ² + 120·δ³, so the relative deficit there is
 * 18δ² - 20.8δ³ <= 18δ² + 21|δ|³ (the same at the second peak by symmetry). A grid of
 * spacing h (in τ) has a point with |δ| <= h/2, so its maximum lies within 4.5h²(1 + h)
 * of Acc (4.5e-10 for h = 1e-5); no point can exceed Acc but by rounding (a few dozen
 * operations: 64 ulp). */
static void test_peak_acceleration(void **state)
{
    const int N = 100000;
    int k;
    (void)state;
    for (k = 0; k < NMOVES; k++) {
        PathPtp m = make(&moves[k]);
        PathSegment seg;
        PathSampler smp;
        PathSample s;
        double acc = moves[k].acc, h = 1.0 / N, peak = 0.0, ts[2];
        int i;

        seg.kind = PATH_KIND_PTP;
        seg.u.ptp = m;
        assert_status(path_sampler_init(&smp, &seg, m.tf / N), PATH_OK);
        assert_true(path_sampler_count(&smp) == N + 1);
        while (path_sampler_next(&smp, &s))
            peak = fmax(peak, norm3(s.a));
        assert_true(peak <= acc * (1.0 + 64 * EPS));
        assert_true(peak >= acc * (1.0 - 4.5 * h * h * (1.0 + h) - 64 * EPS));

        /* At the analytic peaks: +Acc along the move, then -Acc. */
        ts[0] = m.tf * (0.5 - sqrt(3.0) / 6.0);
        ts[1] = m.tf * (0.5 + sqrt(3.0) / 6.0);
        for (i = 0; i < 2; i++) {
            double dot;
            s = at(&m, ts[i]);
            assert_close(norm3(s.a), acc, 64 * EPS * acc);
            dot = s.a[0] * m.e[0] + s.a[1] * m.e[1] + s.a[2] * m.e[2];
            assert_true(i == 0 ? dot > 0.0 : dot < 0.0);
        }
    }
}

/* p, v, a at 0 and tf: p0 and p1 exactly, v = a = 0 exactly; and held after tf. */
static void test_boundary_conditions(void **state)
{
    int k, i;
    (void)state;
    for (k = 0; k < NMOVES; k++) {
        PathPtp m = make(&moves[k]);
        PathSample s0 = at(&m, 0.0), s1 = at(&m, m.tf), s2 = at(&m, 2.0 * m.tf + 1.0);
        assert_true(s0.t == 0.0 && s1.t == m.tf);
        for (i = 0; i < 3; i++) {
            assert_true(s0.p[i] == moves[k].p0[i]);
            assert_true(s0.v[i] == 0.0 && s0.a[i] == 0.0);
            assert_true(s1.p[i] == moves[k].p1[i]);
            assert_true(s1.v[i] == 0.0 && s1.a[i] == 0.0);
            assert_true(s2.p[i] == moves[k].p1[i]);
            assert_true(s2.v[i] == 0.0 && s2.a[i] == 0.0);
        }
        /* Approaching the ends the state tends to them: at τ = 1e-3 from an end,
         * |p - end| = 10τ³·d (plus O(τ⁴)), |v| = 30τ²·d/tf, |a| = 60τ·d/tf². */
        {
            double tau = 1e-3, d = m.d, tf = m.tf;
            PathSample a0 = at(&m, tau * tf), a1 = at(&m, (1.0 - tau) * tf);
            assert_true(dist3(a0.p, moves[k].p0) <= 10.0 * tau * tau * tau * d * 1.01 +
                                                     8 * EPS * norm3(moves[k].p0));
            assert_true(dist3(a1.p, moves[k].p1) <= 10.0 * tau * tau * tau * d * 1.01 +
                                                     8 * EPS * norm3(moves[k].p1));
            assert_true(norm3(a0.v) <= 30.0 * tau * tau * d / tf * 1.01);
            assert_true(norm3(a1.v) <= 30.0 * tau * tau * d / tf * 1.01);
            assert_true(norm3(a0.a) <= 60.0 * tau * d / (tf * tf) * 1.01);
            assert_true(norm3(a1.a) <= 60.0 * tau * d / (tf * tf) * 1.01);
        }
    }
}

/* Central differences: |(f(t+h) - f(t-h))/(2h) - f'(t)| <= h²/6·sup|f'''| + rounding.
 * For p: sup|p'''| = 60·d/tf³ (|σ'''| peaks at the ends); p is C² across tf, so the bound
 * holds there too. Rounding: p carries a few ulp of max|p|, and t ± h is rounded by up to
 * ulp(t)/2, which moves p by |v|·eps·t <= 1.875·d·eps: 4·eps·(max|p| + d)/h.
 * For v: sup|v'''| = 360·d/tf⁴, v'' jumps at the ends, so only interior points;
 * rounding 4·eps·(max|v| + Acc·tf)/h, max|v| = 15d/(8tf). h = 1e-5·tf. */
static void test_derivatives(void **state)
{
    int k, i, c;
    (void)state;
    for (k = 0; k < NMOVES; k++) {
        PathPtp m = make(&moves[k]);
        double tf = m.tf, d = m.d, h = 1e-5 * tf;
        double pmax = fmax(norm3(moves[k].p0), norm3(moves[k].p1));
        double tol_v = h * h / 6.0 * 60.0 * d / (tf * tf * tf) + 4 * EPS * (pmax + d) / h;
        double tol_a = h * h / 6.0 * 360.0 * d / (tf * tf * tf * tf) +
                       4 * EPS * (15.0 * d / (8.0 * tf) + moves[k].acc * tf) / h;
        for (i = 0; i <= 1000; i++) {
            double t = h + (tf - h) * i / 1000.0; /* from h to tf: straddles the end */
            PathSample s = at(&m, t), sp = at(&m, t + h), sm = at(&m, t - h);
            for (c = 0; c < 3; c++) {
                assert_close((sp.p[c] - sm.p[c]) / (2 * h), s.v[c], tol_v);
                if (t + h < tf)
                    assert_close((sp.v[c] - sm.v[c]) / (2 * h), s.a[c], tol_a);
            }
        }
    }
}

/* Every sample lies on the segment p0-p1 and the fraction travelled never decreases. */
static void test_straight_line(void **state)
{
    int k, i;
    (void)state;
    for (k = 0; k < NMOVES; k++) {
        PathPtp m = make(&moves[k]);
        double last = 0.0, scale = fmax(norm3(moves[k].p0), norm3(moves[k].p1));
        for (i = 0; i <= 2000; i++) {
            PathSample s = at(&m, m.tf * i / 2000.0);
            double r[3], cr[3], f;
            int c;
            for (c = 0; c < 3; c++)
                r[c] = s.p[c] - moves[k].p0[c];
            cr[0] = r[1] * m.e[2] - r[2] * m.e[1];
            cr[1] = r[2] * m.e[0] - r[0] * m.e[2];
            cr[2] = r[0] * m.e[1] - r[1] * m.e[0];
            assert_true(norm3(cr) <= 8 * EPS * scale * m.d); /* off-line distance · d */
            f = (r[0] * m.e[0] + r[1] * m.e[1] + r[2] * m.e[2]) / (m.d * m.d);
            assert_true(f >= last - 8 * EPS * scale / m.d);
            assert_true(f >= -8 * EPS * scale / m.d && f <= 1.0 + 8 * EPS * scale / m.d);
            last = f;
        }
    }
}

/* A zero-length move is fine: tf = 0 and the plate rests at p0. */
static void test_zero_length(void **state)
{
    const double p[3] = {0.1, -0.7, -0.2};
    PathPtp m;
    PathSample s;
    int i;
    (void)state;
    assert_status(path_ptp_init(&m, p, p, 80.0), PATH_OK);
    assert_true(m.d == 0.0 && m.tf == 0.0);
    assert_status(path_ptp_eval(&m, 0.0, &s), PATH_OK);
    for (i = 0; i < 3; i++)
        assert_true(s.p[i] == p[i] && s.v[i] == 0.0 && s.a[i] == 0.0);
    assert_status(path_ptp_eval(&m, 1.0, &s), PATH_OK);
    for (i = 0; i < 3; i++)
        assert_true(s.p[i] == p[i] && s.v[i] == 0.0 && s.a[i] == 0.0);
}

/* A tiny move that is still evaluable (1e-300 m at 1 m/s²: tf = 2.4e-150 s, 60/tf² =
 * 1e301) keeps the formulas: peak |a| = Acc at τ = 1/2 - √3/6, everything finite. */
static void test_tiny_move(void **state)
{
    const double p0[3] = {0.0, 0.0, 0.0}, p1[3] = {0.0, 0.0, 1e-300};
    PathPtp m;
    PathSample s;
    (void)state;
    assert_status(path_ptp_init(&m, p0, p1, 1.0), PATH_OK);
    assert_close(m.tf, sqrt(10.0 * 1e-300 * sqrt(3.0) / 3.0), 4 * EPS * m.tf);
    s = at(&m, m.tf * (0.5 - sqrt(3.0) / 6.0));
    assert_close(s.a[2], 1.0, 64 * EPS);
    assert_true(isfinite(s.v[2]) && isfinite(s.p[2]));
}

/* PATH_BAD_INPUT: non-finite points, a distance that overflows, NULLs; a move so short
 * for its acceleration that 1/tf² overflows (1e-310 m at 1 m/s²: tf = 2.4e-155 s) would
 * give an infinite acceleration: refused. Outputs untouched. */
static void test_init_bad_input(void **state)
{
    const double *p0 = ref_home_model, *p1 = ref_target1;
    const double nan3[3] = {0.0, NAN, 0.0}, inf3[3] = {INFINITY, 0.0, 0.0};
    const double big0[3] = {-1e308, 0.0, 0.0}, big1[3] = {1e308, 0.0, 0.0};
    const double orig[3] = {0.0, 0.0, 0.0}, tiny[3] = {0.0, 0.0, 1e-310};
    PathPtp m;
    double tf = 42.0;
    (void)state;
    fill_marker(&m, sizeof m);
    assert_status(path_ptp_init(&m, nan3, p1, 80.0), PATH_BAD_INPUT);
    assert_status(path_ptp_init(&m, p0, nan3, 80.0), PATH_BAD_INPUT);
    assert_status(path_ptp_init(&m, inf3, p1, 80.0), PATH_BAD_INPUT);
    assert_status(path_ptp_init(&m, p0, inf3, 80.0), PATH_BAD_INPUT);
    assert_status(path_ptp_init(&m, big0, big1, 80.0), PATH_BAD_INPUT);
    assert_status(path_ptp_init(&m, NULL, p1, 80.0), PATH_BAD_INPUT);
    assert_status(path_ptp_init(&m, p0, NULL, 80.0), PATH_BAD_INPUT);
    assert_status(path_ptp_init(NULL, p0, p1, 80.0), PATH_BAD_INPUT);
    assert_status(path_ptp_init(&m, orig, tiny, 1.0), PATH_BAD_INPUT);
    assert_status(path_ptp_end_time(-1.0, 80.0, &tf), PATH_BAD_INPUT);
    assert_status(path_ptp_end_time(NAN, 80.0, &tf), PATH_BAD_INPUT);
    assert_status(path_ptp_end_time(INFINITY, 80.0, &tf), PATH_BAD_INPUT);
    assert_status(path_ptp_end_time(1.0, 80.0, NULL), PATH_BAD_INPUT);
    assert_true(is_marker(&m, sizeof m));
    assert_true(tf == 42.0);
}

/* PATH_BAD_ACCEL: Acc <= 0 or non-finite, or so small that tf overflows. */
static void test_init_bad_accel(void **state)
{
    const double *p0 = ref_home_model, *p1 = ref_target1;
    const double bad_acc[] = {0.0, -1.0, -0.0, NAN, INFINITY, -INFINITY};
    PathPtp m;
    double tf = 42.0;
    size_t i;
    (void)state;
    fill_marker(&m, sizeof m);
    for (i = 0; i < sizeof(bad_acc) / sizeof(bad_acc[0]); i++) {
        assert_status(path_ptp_init(&m, p0, p1, bad_acc[i]), PATH_BAD_ACCEL);
        assert_status(path_ptp_init(&m, p0, p0, bad_acc[i]), PATH_BAD_ACCEL);
        assert_status(path_ptp_end_time(0.1, bad_acc[i], &tf), PATH_BAD_ACCEL);
    }
    assert_status(path_ptp_init(&m, p0, p1, 1e-320), PATH_BAD_ACCEL);
    assert_true(is_marker(&m, sizeof m));
    assert_true(tf == 42.0);
}

/* Evaluation: PATH_BAD_TIME before the start, PATH_BAD_INPUT for non-finite t and NULLs;
 * *out untouched. */
static void test_eval_errors(void **state)
{
    PathPtp good;
    PathSample s;
    (void)state;
    assert_status(path_ptp_init(&good, ref_home_model, ref_target1, REF_ACC1_MPS2), PATH_OK);
    fill_marker(&s, sizeof s);
    assert_status(path_ptp_eval(&good, -1e-9, &s), PATH_BAD_TIME);
    assert_status(path_ptp_eval(&good, -INFINITY, &s), PATH_BAD_INPUT);
    assert_status(path_ptp_eval(&good, INFINITY, &s), PATH_BAD_INPUT);
    assert_status(path_ptp_eval(&good, NAN, &s), PATH_BAD_INPUT);
    assert_status(path_ptp_eval(NULL, 0.0, &s), PATH_BAD_INPUT);
    assert_true(is_marker(&s, sizeof s));
    assert_status(path_ptp_eval(&good, 0.0, NULL), PATH_BAD_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_end_time),
        cmocka_unit_test(test_peak_acceleration),
        cmocka_unit_test(test_boundary_conditions),
        cmocka_unit_test(test_derivatives),
        cmocka_unit_test(test_straight_line),
        cmocka_unit_test(test_zero_length),
        cmocka_unit_test(test_tiny_move),
        cmocka_unit_test(test_init_bad_input),
        cmocka_unit_test(test_init_bad_accel),
        cmocka_unit_test(test_eval_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
