/* test_path_jog.c -- the velocity changes of thesis 5.2 (cubic) and the jerk-continuous
 * quintic, the line jog and the circle jog in the zx-plane (thesis 5.3), the speed
 * change from a running jog, and every error status of these functions. */
#include "tests/path/path_check.h"
#include "tests/support/reference.h"

static const PathProfile profiles[] = {PATH_PROFILE_CUBIC, PATH_PROFILE_QUINTIC};

/* (vs, vf, Acc): start, speed-up, stop, reversal, no change, large numbers. */
static const double changes[][3] = {
    {0.0, 0.5, 10.0}, {0.5, 0.0, 10.0}, {-0.3, 0.7, 3.0},
    {0.25, -1.75, 40.0}, {1.0, 1.0, 5.0}, {0.0, 16.0, 800.0}, {1e3, -2e3, 1e5},
};
#define NCHANGES ((int)(sizeof(changes) / sizeof(changes[0])))

static PathVelocityChange vchange(int k, PathProfile pr)
{
    PathVelocityChange vc;
    assert_status(path_velocity_change_init(&vc, changes[k][0], changes[k][1],
                                            changes[k][2], pr),
                  PATH_OK);
    return vc;
}

static PathScalar vat(const PathVelocityChange *vc, double t)
{
    PathScalar s;
    assert_status(path_velocity_change_eval(vc, t, &s), PATH_OK);
    return s;
}

/* Peak |V'|·tf/|Δv|: 3/2 for the cubic, 15/8 for the quintic. */
static double peak_factor(PathProfile pr)
{
    return pr == PATH_PROFILE_CUBIC ? 1.5 : 1.875;
}

/* tf = 3|Δv|/(2Acc) (cubic, thesis) and 15|Δv|/(8Acc) (quintic). */
static void test_velocity_change_end_time(void **state)
{
    int k, p;
    (void)state;
    for (p = 0; p < 2; p++)
        for (k = 0; k < NCHANGES; k++) {
            PathVelocityChange vc = vchange(k, profiles[p]);
            double dv = fabs(changes[k][1] - changes[k][0]), acc = changes[k][2];
            double want = profiles[p] == PATH_PROFILE_CUBIC ? 3.0 * dv / (2.0 * acc)
                                                            : 15.0 * dv / (8.0 * acc);
            assert_close(vc.tf, want, 4 * EPS * want);
        }
}

/* Both profiles start at vs and meet vf exactly with zero acceleration, keep vf after
 * tf, and never exceed Acc. Peak: the cubic's V' = 6Δv/tf·τ(1-τ) has relative deficit
 * exactly 4δ² at τ = 1/2 + δ, the quintic's 30Δv/tf·τ²(1-τ)² = (15/8)Δv/tf·(1-4δ²)²
 * at most 8δ²; a grid of spacing h has |δ| <= h/2: within h² (cubic), 2h² (quintic). */
static void test_velocity_change_speeds_and_limit(void **state)
{
    const int N = 100000;
    int k, p, i;
    (void)state;
    for (p = 0; p < 2; p++)
        for (k = 0; k < NCHANGES; k++) {
            PathVelocityChange vc = vchange(k, profiles[p]);
            double vs = changes[k][0], vf = changes[k][1], acc = changes[k][2];
            double h = 1.0 / N, c = profiles[p] == PATH_PROFILE_CUBIC ? 1.0 : 2.0;
            double peak = 0.0;
            PathScalar s0 = vat(&vc, 0.0), s1 = vat(&vc, vc.tf), s2 = vat(&vc, vc.tf + 2.0);

            assert_true(s0.v == vs && s0.a == 0.0 && s0.s == 0.0);
            assert_true(s1.v == vf && s1.a == 0.0);
            assert_true(s2.v == vf && s2.a == 0.0 && s2.j == 0.0);
            if (vs == vf) {
                assert_true(vc.tf == 0.0);
                continue;
            }
            for (i = 0; i <= N; i++) {
                PathScalar s = vat(&vc, vc.tf * i / N);
                peak = fmax(peak, fabs(s.a));
                /* The speed stays between vs and vf: the profile does not overshoot. */
                assert_true(s.v >= fmin(vs, vf) - 4 * EPS * fmax(fabs(vs), fabs(vf)));
                assert_true(s.v <= fmax(vs, vf) + 4 * EPS * fmax(fabs(vs), fabs(vf)));
            }
            assert_true(peak <= acc * (1.0 + 16 * EPS));
            assert_true(peak >= acc * (1.0 - c * h * h - 16 * EPS));
            assert_close(fabs(vat(&vc, 0.5 * vc.tf).a), acc, 16 * EPS * acc);
        }
}

/* s is the exact integral of V: s(0) = 0, s(tf) = tf(vs + vf)/2 (both profiles), then
 * s grows by vf per second; ds/dt = V, dV/dt = a, da/dt = j by central differences
 * (error <= h²/6·sup|f'''| + rounding; the sup is taken from the polynomials:
 * for s: |V''| <= 6|Δv|/tf² (cubic), 5.78|Δv|/tf² (quintic, 60·√3/18); for V: |j'| =
 * 12|Δv|/tf³ (cubic), 60|Δv|/tf³·max|1 - 6τ + 6τ²| = 60|Δv|/tf³ (quintic); for a, only
 * the quintic: |j''| = 360|Δv|/tf⁴·max|2τ-1| = 360|Δv|/tf⁴; h = 1e-5·tf, points in
 * (h, tf - h) where the polynomials are smooth. */
static void test_velocity_change_integral_and_derivatives(void **state)
{
    int k, p, i;
    (void)state;
    for (p = 0; p < 2; p++)
        for (k = 0; k < NCHANGES; k++) {
            PathVelocityChange vc = vchange(k, profiles[p]);
            double vs = changes[k][0], vf = changes[k][1], tf = vc.tf;
            double dv = fabs(vf - vs), h = 1e-5 * tf, vmax = fmax(fabs(vs), fabs(vf));
            int quintic = profiles[p] == PATH_PROFILE_QUINTIC;
            double smax = vmax * tf;
            double tol_s, tol_v, tol_a;

            assert_close(path_velocity_change_distance(&vc), tf * (vs + vf) / 2.0,
                         4 * EPS * smax);
            assert_close(vat(&vc, tf).s, tf * (vs + vf) / 2.0, 8 * EPS * smax);
            assert_close(vat(&vc, tf + 3.0).s, tf * (vs + vf) / 2.0 + 3.0 * vf,
                         8 * EPS * (smax + 3.0 * fabs(vf)));
            if (tf == 0.0)
                continue;
            tol_s = h * h / 6.0 * 6.0 * dv / (tf * tf) + 4 * EPS * 2.0 * smax / h;
            tol_v = h * h / 6.0 * (quintic ? 60.0 : 12.0) * dv / (tf * tf * tf) +
                    4 * EPS * (vmax + 2.0 * dv) / h;
            tol_a = h * h / 6.0 * 360.0 * dv / (tf * tf * tf * tf) +
                    4 * EPS * 8.0 * dv / tf / h;
            for (i = 1; i < 1000; i++) {
                double t = tf * i / 1000.0;
                PathScalar s = vat(&vc, t), sp = vat(&vc, t + h), sm = vat(&vc, t - h);
                assert_close((sp.s - sm.s) / (2 * h), s.v, tol_s);
                assert_close((sp.v - sm.v) / (2 * h), s.a, tol_v);
                if (quintic)
                    assert_close((sp.a - sm.a) / (2 * h), s.j, tol_a);
            }
            /* The distance is exact, unlike the thesis' running sum of V·dt. */
            {
                double sum = 0.0, dt = tf / 1000.0;
                for (i = 0; i < 1000; i++)
                    sum += vat(&vc, (i + 1) * dt).v * dt;
                assert_true(fabs(sum - vat(&vc, tf).s) > 1e3 * EPS * smax);
            }
        }
}

/* The jerk-continuous profile: acceleration exactly 0 at both ends and the jerk tends
 * to 0 there (continuous with the constant-speed phases, where it is 0). Finite
 * differences of the acceleration show it: the quintic's a(h) = 30Δv/tf·(h/tf)²(1-h/tf)²,
 * so its forward difference at 0 is <= 30|Δv|·h/tf³ and halves with h; the cubic's
 * is 6|Δv|/tf²·(1 - h/tf), a jump that does not shrink. Across tf (central difference
 * with a(tf + h) = 0): quintic <= 15|Δv|·h/tf³, cubic -> half its jump 6|Δv|/tf². */
static void test_jerk_continuity(void **state)
{
    int k, i;
    (void)state;
    for (k = 0; k < NCHANGES; k++) {
        PathVelocityChange q = vchange(k, PATH_PROFILE_QUINTIC);
        PathVelocityChange c = vchange(k, PATH_PROFILE_CUBIC);
        double dv = fabs(changes[k][1] - changes[k][0]);
        if (dv == 0.0)
            continue;
        assert_true(vat(&q, 0.0).a == 0.0 && vat(&q, q.tf).a == 0.0);
        assert_true(vat(&q, 0.0).j == 0.0);
        assert_close(vat(&q, q.tf * (1.0 - 1e-12)).j, 0.0, 1e-10 * dv / (q.tf * q.tf));
        for (i = 0; i < 4; i++) {
            double f = 1e-3 / (1 << i); /* h/tf = 1e-3, 5e-4, 2.5e-4, 1.25e-4 */
            double hq = f * q.tf, hc = f * c.tf;
            double jq0 = (vat(&q, hq).a - vat(&q, 0.0).a) / hq;
            double jq1 = (vat(&q, q.tf + hq).a - vat(&q, q.tf - hq).a) / (2 * hq);
            double jc0 = (vat(&c, hc).a - vat(&c, 0.0).a) / hc;
            double jc1 = (vat(&c, c.tf + hc).a - vat(&c, c.tf - hc).a) / (2 * hc);
            double jump = 6.0 * dv / (c.tf * c.tf);
            assert_true(fabs(jq0) <= 30.0 * dv * hq / (q.tf * q.tf * q.tf) * (1 + 1e-9));
            assert_true(fabs(jq1) <= 15.0 * dv * hq / (q.tf * q.tf * q.tf) * (1 + 1e-9));
            assert_close(fabs(jc0), jump * (1.0 - f), 1e-9 * jump);
            assert_close(fabs(jc1), 0.5 * jump * (1.0 - f), 1e-9 * jump);
        }
    }
}

/* Line jog: p = p0 + u·s(t) with u the normalised direction; v along u at speed V,
 * |a| <= Acc; constant speed after the ramp; a stop ends at rest; negative speed goes
 * against u. */
/* One line jog (profile p, direction d, change k): the unit direction, then at 401 times
 * over the ramp and beyond p = p0 + u·s(t), v = u·V, a = u·A of the velocity change, |a|
 * within Acc, and v the derivative of p. */
static void check_line_jog(int p, int d, int k)
{
    static const double p0[3] = {0.1, -0.7, -0.05};
    static const double dirs[][3] = {{2.0, 0.0, 0.0}, {1.0, -2.0, 2.0}, {0.0, 1e-300, 0.0},
                                     {3e307, 4e307, 0.0}};
    static const double unit[][3] = {{1.0, 0.0, 0.0}, {1.0 / 3, -2.0 / 3, 2.0 / 3},
                                     {0.0, 1.0, 0.0}, {0.6, 0.8, 0.0}};
    PathLineJog j;
    PathVelocityChange vc = vchange(k, profiles[p]);
    double acc = changes[k][2], tf, h, vmax, tol;
    int i, c;

    assert_status(path_line_jog_init(&j, p0, dirs[d], changes[k][0], changes[k][1], acc,
                                     profiles[p]),
                  PATH_OK);
    for (c = 0; c < 3; c++)
        assert_close(j.u[c], unit[d][c], 2 * EPS);
    tf = j.vc.tf;
    assert_true(tf == vc.tf);
    h = 1e-6 * fmax(tf, 1e-3);
    vmax = fmax(fabs(changes[k][0]), fabs(changes[k][1]));
    /* h²/6·sup|V''| (<= 6|Δv|/tf²) + rounding of p (~1 m). */
    tol = h * h * fabs(changes[k][1] - changes[k][0]) / (tf > 0 ? tf * tf : 1) +
          8 * EPS * (1 + vmax) / h;
    for (i = 0; i <= 400; i++) {
        double t = (tf + 0.01) * i / 400.0; /* ramp and constant speed */
        PathSample s, sp, sm;
        PathScalar sc = vat(&vc, t);
        assert_status(path_line_jog_eval(&j, t, &s), PATH_OK);
        assert_true(s.t == t);
        for (c = 0; c < 3; c++) {
            assert_close(s.p[c], p0[c] + j.u[c] * sc.s, 4 * EPS * (1 + fabs(sc.s)));
            assert_close(s.v[c], j.u[c] * sc.v, 2 * EPS * vmax);
            assert_close(s.a[c], j.u[c] * sc.a, 2 * EPS * acc);
        }
        assert_true(norm3(s.a) <= acc * (1 + 16 * EPS));
        assert_close(norm3(s.v), fabs(sc.v), 4 * EPS * vmax);
        if (t < h)
            continue;
        assert_status(path_line_jog_eval(&j, t + h, &sp), PATH_OK);
        assert_status(path_line_jog_eval(&j, t - h, &sm), PATH_OK);
        for (c = 0; c < 3; c++)
            assert_close((sp.p[c] - sm.p[c]) / (2 * h), s.v[c], tol);
    }
}

static void test_line_jog(void **state)
{
    int p, d, k;
    (void)state;
    for (p = 0; p < 2; p++)
        for (d = 0; d < 4; d++)
            for (k = 0; k < NCHANGES; k++)
                check_line_jog(p, d, k);
}

/* A stop: at rest after tf at p0 + u·tf·vs/2; a negative speed moves against u. */
static void test_line_jog_stop_and_reverse(void **state)
{
    const double p0[3] = {0.1, -0.7, -0.05}, dir[3] = {0.0, 0.0, 1.0};
    PathLineJog j;
    PathSample s;
    (void)state;
    assert_status(path_line_jog_init(&j, p0, dir, 0.5, 0.0, 10.0, PATH_PROFILE_QUINTIC),
                  PATH_OK);
    assert_status(path_line_jog_eval(&j, j.vc.tf + 5.0, &s), PATH_OK);
    assert_close(s.p[2], p0[2] + j.vc.tf * 0.25, 4 * EPS);
    assert_true(s.v[0] == 0.0 && s.v[1] == 0.0 && s.v[2] == 0.0);
    assert_true(s.a[0] == 0.0 && s.a[1] == 0.0 && s.a[2] == 0.0);
    assert_status(path_line_jog_init(&j, p0, dir, 0.0, -0.2, 10.0, PATH_PROFILE_CUBIC),
                  PATH_OK);
    assert_status(path_line_jog_eval(&j, 1.0, &s), PATH_OK);
    assert_true(s.p[2] < p0[2] && s.v[2] == -0.2);
}

/* A new target speed from a running jog (STATE_REF_CHANGE), at constant speed and in
 * mid-ramp: position and speed continue, the new change ends at the new speed. */
static void test_line_jog_change(void **state)
{
    const double p0[3] = {0.0, -0.75, 0.0}, dir[3] = {1.0, 0.0, 1.0};
    int p, w;
    (void)state;
    for (p = 0; p < 2; p++)
        for (w = 0; w < 2; w++) {
            PathLineJog j, old;
            PathSample before, after, end;
            double t;
            int c;
            assert_status(path_line_jog_init(&j, p0, dir, 0.0, 0.4, 8.0, profiles[p]),
                          PATH_OK);
            t = w == 0 ? 0.3 * j.vc.tf : j.vc.tf + 0.1; /* mid-ramp, constant speed */
            old = j;
            assert_status(path_line_jog_eval(&old, t, &before), PATH_OK);
            assert_status(path_line_jog_change(&j, t, 0.0, 8.0), PATH_OK);
            assert_status(path_line_jog_eval(&j, 0.0, &after), PATH_OK);
            for (c = 0; c < 3; c++) {
                assert_true(after.p[c] == before.p[c]);
                assert_close(after.v[c], before.v[c], 2 * EPS);
                assert_true(j.u[c] == old.u[c]);
            }
            assert_true(j.vc.profile == profiles[p]);
            assert_close(j.vc.tf, peak_factor(profiles[p]) * norm3(before.v) / 8.0,
                         4 * EPS);
            assert_status(path_line_jog_eval(&j, j.vc.tf, &end), PATH_OK);
            assert_true(end.v[0] == 0.0 && end.v[1] == 0.0 && end.v[2] == 0.0);
        }
}

typedef struct CircleCase {
    double c[3], r, phi0, ws, wf, acc;
} CircleCase;

/* The thesis' circle around (0, -0.7, 0), r = 0.2, up to 16 rad/s at 800 rad/s² and back,
 * and two general ones. */
static const CircleCase circle_cases[] = {
    {REF_CIRCLE_CENTRE, REF_CIRCLE_RADIUS_M, 0.0, 0.0, REF_CIRCLE_SPEED_RADPS,
     REF_CIRCLE_ACC_RADPS2},
    {REF_CIRCLE_CENTRE, REF_CIRCLE_RADIUS_M, 0.0, REF_CIRCLE_SPEED_RADPS, 0.0,
     REF_CIRCLE_ACC_RADPS2},
    {{0.05, -0.8, -0.1}, 0.15, 2.0, -3.0, 5.0, 40.0},
    {{0.0, -0.7, 0.0}, 0.3, -1.0, 4.0, 4.0, 10.0},
};
#define NCIRCLES ((int)(sizeof(circle_cases) / sizeof(circle_cases[0])))

/* Central differences of step h over [0, span]: |(f(t+h) - f(t-h))/(2h) - f'| <=
 * h²/6·sup|f'''| + rounding. With p - c = r·e^{iφ} in the zx-plane: |p'''| <= r(|φ'''| +
 * 3|ω||α| + |ω|³), |p''''| <= r(|φ''''| + 4|ω||φ'''| + 3α² + 6ω²|α| + ω⁴); on the ramp
 * |φ'''| <= 6|Δω|/tf² (cubic), 60·(√3/18)|Δω|/tf² (quintic), |φ''''| <= 12|Δω|/tf³,
 * 60|Δω|/tf³. Rounding: p and v to a few ulp, and t ± h rounded by ulp(t)/2 <= eps·span.
 * Gives the bounds for v (from p) and a (from v), and the scale |a| of the accelerations. */
static void circle_tolerances(const CircleCase *cc, int p, double tf, double h, double span,
                              double *tol_v, double *tol_a, double *aabs)
{
    double wmax = fmax(fabs(cc->ws), fabs(cc->wf)), r = cc->r;
    double dw = fabs(cc->wf - cc->ws), al = cc->acc;
    double j3 = tf > 0 ? (p == 0 ? 6.0 : 60.0 * sqrt(3.0) / 18.0) * dw / (tf * tf) : 0;
    double j4 = tf > 0 ? (p == 0 ? 12.0 : 60.0) * dw / (tf * tf * tf) : 0;
    double p3 = r * (j3 + 3 * wmax * al + wmax * wmax * wmax);
    double p4 = r * (j4 + 4 * wmax * j3 + 3 * al * al + 6 * wmax * wmax * al +
                     wmax * wmax * wmax * wmax);
    double pabs = norm3(cc->c) + r, vabs = wmax * r;
    *aabs = r * (al + wmax * wmax);
    *tol_v = h * h / 6 * p3 + 4 * EPS * (pabs + vabs * span) / h;
    *tol_a = h * h / 6 * p4 + 4 * EPS * (vabs + *aabs * span) / h;
}

/* One sample: on the circle in the plane y = c_y, at angle φ from the z-axis; speed
 * |ω|·r; tangential acceleration α·r, radial -ω²·r (the centripetal term); |α| <= Acc. */
static void check_circle_sample(const CircleCase *cc, const PathSample *s,
                                const PathScalar *ph, double aabs)
{
    double r = cc->r, wmax = fmax(fabs(cc->ws), fabs(cc->wf));
    double rx = s->p[0] - cc->c[0], rz = s->p[2] - cc->c[2];
    double ar = s->a[0] * sin(ph->s) + s->a[2] * cos(ph->s);
    double at = s->a[0] * cos(ph->s) - s->a[2] * sin(ph->s);
    assert_close(sqrt(rx * rx + rz * rz), r, 4 * EPS);
    assert_true(s->p[1] == cc->c[1] && s->v[1] == 0.0 && s->a[1] == 0.0);
    assert_close(rz, r * cos(ph->s), 4 * EPS);
    assert_close(rx, r * sin(ph->s), 4 * EPS);
    assert_close(norm3(s->v), fabs(ph->v) * r, 8 * EPS * wmax * r);
    assert_close(ar, -ph->v * ph->v * r, 8 * EPS * aabs);
    assert_close(at, ph->a * r, 8 * EPS * aabs);
    assert_true(fabs(ph->a) <= cc->acc * (1 + 16 * EPS));
}

/* One circle jog at 1001 times over its ramp and 0.5 s beyond: every sample as above,
 * and v, a the derivatives of p, v by central differences, h = 1e-6 s (bounds above). */
static void check_circle_jog(int p, const CircleCase *cc)
{
    PathCircleJog j;
    double tf, h = 1e-6, span, tol_v, tol_a, aabs;
    int i, c;
    assert_status(path_circle_jog_init(&j, cc->c, cc->r, cc->phi0, cc->ws, cc->wf, cc->acc,
                                       profiles[p]),
                  PATH_OK);
    tf = j.vc.tf;
    span = tf + 0.5;
    circle_tolerances(cc, p, tf, h, span, &tol_v, &tol_a, &aabs);
    for (i = 0; i <= 1000; i++) {
        double t = span * i / 1000.0;
        PathSample s, sp, sm;
        PathScalar ph;
        assert_status(path_circle_jog_eval(&j, t, &s), PATH_OK);
        assert_status(path_circle_jog_polar(&j, t, &ph), PATH_OK);
        check_circle_sample(cc, &s, &ph, aabs);
        if (t < h)
            continue;
        assert_status(path_circle_jog_eval(&j, t + h, &sp), PATH_OK);
        assert_status(path_circle_jog_eval(&j, t - h, &sm), PATH_OK);
        for (c = 0; c < 3; c += 2) {
            assert_close((sp.p[c] - sm.p[c]) / (2 * h), s.v[c], tol_v);
            /* v''' has the cubic's jerk jumps at 0 and tf: not across them */
            if (p == 1 || fabs(t - tf) > 2 * h)
                assert_close((sp.v[c] - sm.v[c]) / (2 * h), s.a[c], tol_a);
        }
    }
}

static void test_circle_jog(void **state)
{
    int p, k;
    (void)state;
    for (p = 0; p < 2; p++)
        for (k = 0; k < NCIRCLES; k++)
            check_circle_jog(p, &circle_cases[k]);
}

/* The thesis circle starts at φ = 0, on the z-axis side: (0, -0.7, 0.2). */
static void test_circle_jog_start(void **state)
{
    const CircleCase *cc = &circle_cases[0];
    PathCircleJog j;
    PathSample s;
    int p;
    (void)state;
    for (p = 0; p < 2; p++) {
        assert_status(path_circle_jog_init(&j, cc->c, cc->r, cc->phi0, cc->ws, cc->wf,
                                           cc->acc, profiles[p]),
                      PATH_OK);
        assert_status(path_circle_jog_eval(&j, 0.0, &s), PATH_OK);
        assert_true(s.p[0] == 0.0 && s.p[1] == -0.7 && s.p[2] == 0.2);
    }
}

/* Angle φ0 = π/2 starts on the x-axis and positive ω runs from z towards x. */
static void test_circle_orientation(void **state)
{
    const double c[3] = {0.0, -0.7, 0.0};
    PathCircleJog j;
    PathSample s;
    (void)state;
    assert_status(path_circle_jog_init(&j, c, 0.2, 0.0, 1.0, 1.0, 5.0, PATH_PROFILE_CUBIC),
                  PATH_OK);
    assert_status(path_circle_jog_eval(&j, 0.0, &s), PATH_OK);
    assert_close(s.v[0], 0.2, EPS);  /* at +z moving towards +x */
    assert_close(s.v[2], 0.0, EPS);
    assert_close(s.a[2], -0.2, EPS); /* centripetal, towards the centre */
    assert_status(path_circle_jog_init(&j, c, 0.2, acos(-1.0) / 2, 0.0, 0.0, 5.0,
                                       PATH_PROFILE_CUBIC),
                  PATH_OK);
    assert_status(path_circle_jog_eval(&j, 0.0, &s), PATH_OK);
    assert_close(s.p[0], 0.2, EPS);
    assert_close(s.p[2], 0.0, EPS);
}

/* Speed change on the circle: from 16 rad/s, stop after a few turns; the angle is
 * wrapped into [-π, π] but the position and angular speed continue. */
static void test_circle_jog_change(void **state)
{
    int p;
    (void)state;
    for (p = 0; p < 2; p++) {
        PathCircleJog j, old;
        PathSample before, after, end;
        PathScalar ph, ph_end;
        double t = 2.345;
        assert_status(path_circle_jog_init(&j, ref_circle_centre, REF_CIRCLE_RADIUS_M, 0.0,
                                           0.0, REF_CIRCLE_SPEED_RADPS,
                                           REF_CIRCLE_ACC_RADPS2, profiles[p]),
                      PATH_OK);
        old = j;
        assert_status(path_circle_jog_eval(&old, t, &before), PATH_OK);
        assert_status(path_circle_jog_change(&j, t, 0.0, REF_CIRCLE_ACC_RADPS2), PATH_OK);
        assert_true(j.phi0 >= -acos(-1.0) && j.phi0 <= acos(-1.0));
        assert_status(path_circle_jog_eval(&j, 0.0, &after), PATH_OK);
        assert_close(after.p[0], before.p[0], 1e-13);
        assert_close(after.p[2], before.p[2], 1e-13);
        assert_close(after.v[0], before.v[0], 1e-12);
        assert_close(after.v[2], before.v[2], 1e-12);
        assert_status(path_circle_jog_polar(&j, 0.0, &ph), PATH_OK);
        assert_true(ph.v == REF_CIRCLE_SPEED_RADPS);
        assert_status(path_circle_jog_polar(&j, j.vc.tf, &ph_end), PATH_OK);
        assert_true(ph_end.v == 0.0 && ph_end.a == 0.0);
        /* the stop covers tf·ω/2 rad (either profile is symmetric about its middle) */
        assert_close(ph_end.s - ph.s, j.vc.tf * REF_CIRCLE_SPEED_RADPS / 2.0, 1e-14);
        assert_status(path_circle_jog_eval(&j, j.vc.tf + 1.0, &end), PATH_OK);
        assert_true(end.v[0] == 0.0 && end.v[2] == 0.0);
    }
}

/* The error tests below share these inputs; each checks that a rejected init leaves its
 * output untouched (filled with a marker first). */
static const double e_p0[3] = {0.0, -0.7, 0.0}, e_dir[3] = {1.0, 0.0, 0.0};
static const double e_nan3[3] = {NAN, 0.0, 0.0}, e_inf3[3] = {0.0, 0.0, -INFINITY};
static const double e_bad_acc[] = {0.0, -0.0, -2.0, NAN, INFINITY};

typedef struct JogOut {
    PathVelocityChange vc;
    PathLineJog lj;
    PathCircleJog cj;
} JogOut;

static void jog_out_mark(JogOut *o)
{
    fill_marker(o, sizeof *o);
}

static void jog_out_untouched(const JogOut *o)
{
    assert_true(is_marker(&o->vc, sizeof o->vc));
    assert_true(is_marker(&o->lj, sizeof o->lj));
    assert_true(is_marker(&o->cj, sizeof o->cj));
}

/* PATH_BAD_INPUT: a non-finite value or a NULL pointer, for each init. */
static void test_init_bad_input(void **state)
{
    const double *p0 = e_p0, *dir = e_dir;
    JogOut o;
    (void)state;
    jog_out_mark(&o);
    assert_status(path_velocity_change_init(&o.vc, NAN, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_velocity_change_init(&o.vc, 0.0, INFINITY, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_velocity_change_init(&o.vc, -1e308, 1e308, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_velocity_change_init(NULL, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_line_jog_init(&o.lj, e_nan3, dir, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_line_jog_init(&o.lj, p0, e_inf3, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_line_jog_init(&o.lj, p0, dir, NAN, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_line_jog_init(&o.lj, NULL, dir, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_line_jog_init(&o.lj, p0, NULL, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_line_jog_init(NULL, p0, dir, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_circle_jog_init(&o.cj, e_inf3, 0.2, 0.0, 0.0, 1.0, 1.0,
                                       PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_circle_jog_init(&o.cj, p0, 0.2, NAN, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_circle_jog_init(&o.cj, p0, 0.2, 0.0, 0.0, NAN, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_circle_jog_init(&o.cj, NULL, 0.2, 0.0, 0.0, 1.0, 1.0,
                                       PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_circle_jog_init(NULL, p0, 0.2, 0.0, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    jog_out_untouched(&o);
}

/* PATH_BAD_DIRECTION (a zero direction) and PATH_BAD_RADIUS (not finite and > 0). */
static void test_init_bad_direction_and_radius(void **state)
{
    const double zero[3] = {0, 0, 0}, bad_r[] = {0.0, -0.0, -0.2, NAN, INFINITY};
    JogOut o;
    size_t i;
    (void)state;
    jog_out_mark(&o);
    assert_status(path_line_jog_init(&o.lj, e_p0, zero, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_DIRECTION);
    for (i = 0; i < sizeof(bad_r) / sizeof(bad_r[0]); i++)
        assert_status(path_circle_jog_init(&o.cj, e_p0, bad_r[i], 0.0, 0.0, 1.0, 1.0,
                                           PATH_PROFILE_CUBIC),
                      PATH_BAD_RADIUS);
    jog_out_untouched(&o);
}

/* PATH_BAD_ACCEL, also for a zero change, and for a change that would never end. */
static void test_init_bad_accel(void **state)
{
    JogOut o;
    size_t i;
    (void)state;
    jog_out_mark(&o);
    for (i = 0; i < sizeof(e_bad_acc) / sizeof(e_bad_acc[0]); i++) {
        double acc = e_bad_acc[i];
        assert_status(path_velocity_change_init(&o.vc, 0.0, 1.0, acc, PATH_PROFILE_QUINTIC),
                      PATH_BAD_ACCEL);
        assert_status(path_velocity_change_init(&o.vc, 1.0, 1.0, acc, PATH_PROFILE_CUBIC),
                      PATH_BAD_ACCEL);
        assert_status(path_line_jog_init(&o.lj, e_p0, e_dir, 0.0, 1.0, acc, PATH_PROFILE_CUBIC),
                      PATH_BAD_ACCEL);
        assert_status(path_circle_jog_init(&o.cj, e_p0, 0.2, 0.0, 0.0, 1.0, acc,
                                           PATH_PROFILE_CUBIC),
                      PATH_BAD_ACCEL);
    }
    assert_status(path_velocity_change_init(&o.vc, 0.0, 1e300, 1e-300, PATH_PROFILE_CUBIC),
                  PATH_BAD_ACCEL);
    jog_out_untouched(&o);
}

/* PATH_BAD_INPUT for finite values whose path would overflow: a change of 1e-300 m/s at
 * 1 m/s² (tf = 1.5e-300 s, whose square underflows: the jerk would be inf or NaN), a
 * circle of 1e300 m at 1e10 rad/s (speed r·ω = 1e310 m/s), and one of 1e150 m at
 * 1e150 rad/s (speed 1e300 m/s, but centripetal r·ω² = 1e450 m/s²). */
static void test_init_overflow(void **state)
{
    JogOut o;
    (void)state;
    jog_out_mark(&o);
    assert_status(path_velocity_change_init(&o.vc, 0.0, 1e-300, 1.0, PATH_PROFILE_QUINTIC),
                  PATH_BAD_INPUT);
    assert_status(path_line_jog_init(&o.lj, e_p0, e_dir, 0.0, 1e-300, 1.0, PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_circle_jog_init(&o.cj, e_p0, 1e300, 0.0, 0.0, 1e10, 1e10,
                                       PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    assert_status(path_circle_jog_init(&o.cj, e_p0, 1e150, 0.0, 0.0, 1e150, 1e160,
                                       PATH_PROFILE_CUBIC),
                  PATH_BAD_INPUT);
    jog_out_untouched(&o);
}

static void test_init_bad_profile(void **state)
{
    JogOut o;
    (void)state;
    jog_out_mark(&o);
    assert_status(path_velocity_change_init(&o.vc, 0.0, 1.0, 1.0, (PathProfile)7),
                  PATH_BAD_PROFILE);
    assert_status(path_line_jog_init(&o.lj, e_p0, e_dir, 0.0, 1.0, 1.0, (PathProfile)-1),
                  PATH_BAD_PROFILE);
    assert_status(path_circle_jog_init(&o.cj, e_p0, 0.2, 0.0, 0.0, 1.0, 1.0, (PathProfile)2),
                  PATH_BAD_PROFILE);
    jog_out_untouched(&o);
    assert_true(path_profile_name((PathProfile)2) == NULL);
    assert_string_equal(path_profile_name(PATH_PROFILE_CUBIC), "cubic");
    assert_string_equal(path_profile_name(PATH_PROFILE_QUINTIC), "quintic");
}

/* Evaluation: PATH_BAD_TIME before the start, PATH_BAD_INPUT for a non-finite t or NULL. */
static void test_eval_errors(void **state)
{
    PathVelocityChange vc;
    PathLineJog lj;
    PathCircleJog cj;
    PathScalar sc;
    PathSample s;
    (void)state;
    assert_status(path_velocity_change_init(&vc, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC), PATH_OK);
    assert_status(path_line_jog_init(&lj, e_p0, e_dir, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_OK);
    assert_status(path_circle_jog_init(&cj, e_p0, 0.2, 0.0, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_OK);
    fill_marker(&sc, sizeof sc);
    fill_marker(&s, sizeof s);
    assert_status(path_velocity_change_eval(&vc, -0.5, &sc), PATH_BAD_TIME);
    assert_status(path_velocity_change_eval(&vc, NAN, &sc), PATH_BAD_INPUT);
    assert_status(path_velocity_change_eval(NULL, 0.0, &sc), PATH_BAD_INPUT);
    assert_status(path_velocity_change_eval(&vc, 0.0, NULL), PATH_BAD_INPUT);
    assert_status(path_line_jog_eval(&lj, -1e-12, &s), PATH_BAD_TIME);
    assert_status(path_line_jog_eval(&lj, INFINITY, &s), PATH_BAD_INPUT);
    assert_status(path_line_jog_eval(NULL, 0.0, &s), PATH_BAD_INPUT);
    assert_status(path_line_jog_eval(&lj, 0.0, NULL), PATH_BAD_INPUT);
    assert_status(path_circle_jog_eval(&cj, -3.0, &s), PATH_BAD_TIME);
    assert_status(path_circle_jog_eval(&cj, NAN, &s), PATH_BAD_INPUT);
    assert_status(path_circle_jog_eval(NULL, 0.0, &s), PATH_BAD_INPUT);
    assert_status(path_circle_jog_eval(&cj, 0.0, NULL), PATH_BAD_INPUT);
    assert_status(path_circle_jog_polar(&cj, -3.0, &sc), PATH_BAD_TIME);
    assert_status(path_circle_jog_polar(NULL, 0.0, &sc), PATH_BAD_INPUT);
    assert_status(path_circle_jog_polar(&cj, 0.0, NULL), PATH_BAD_INPUT);
    assert_true(is_marker(&sc, sizeof sc));
    assert_true(is_marker(&s, sizeof s));
}

/* A time so late that the distance (10 m/s · 1e308 s) or the angle overflows:
 * PATH_BAD_TIME, output and jog untouched. At 1 m/s the velocity itself is still fine. */
static void test_eval_too_late(void **state)
{
    PathVelocityChange vc;
    PathLineJog lj, lgood;
    PathCircleJog cj;
    PathScalar sc;
    PathSample s;
    (void)state;
    assert_status(path_velocity_change_init(&vc, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC), PATH_OK);
    assert_status(path_velocity_change_eval(&vc, 1e308, &sc), PATH_OK); /* 1 m/s */
    assert_status(path_line_jog_init(&lgood, e_p0, e_dir, 0.0, 10.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_OK);
    assert_status(path_circle_jog_init(&cj, e_p0, 0.2, 0.0, 0.0, 10.0, 1.0,
                                       PATH_PROFILE_CUBIC),
                  PATH_OK);
    fill_marker(&sc, sizeof sc);
    fill_marker(&s, sizeof s);
    assert_status(path_velocity_change_eval(&lgood.vc, 1e308, &sc), PATH_BAD_TIME);
    assert_status(path_line_jog_eval(&lgood, 1e308, &s), PATH_BAD_TIME);
    assert_status(path_circle_jog_eval(&cj, 1e308, &s), PATH_BAD_TIME);
    assert_status(path_circle_jog_polar(&cj, 1e308, &sc), PATH_BAD_TIME);
    assert_true(is_marker(&sc, sizeof sc));
    assert_true(is_marker(&s, sizeof s));
    lj = lgood;
    assert_status(path_line_jog_change(&lj, 1e308, 0.0, 1.0), PATH_BAD_TIME);
    assert_true(memcmp(&lj, &lgood, sizeof lj) == 0);
}

/* change: every status of eval and init; the jog is untouched on error. */
static void test_change_errors(void **state)
{
    PathLineJog lj, lgood;
    PathCircleJog cj, cgood;
    (void)state;
    assert_status(path_line_jog_init(&lgood, e_p0, e_dir, 0.0, 1.0, 1.0, PATH_PROFILE_CUBIC),
                  PATH_OK);
    assert_status(path_circle_jog_init(&cgood, e_p0, 0.2, 0.0, 0.0, 1.0, 1.0,
                                       PATH_PROFILE_CUBIC),
                  PATH_OK);
    lj = lgood;
    cj = cgood;
    assert_status(path_line_jog_change(&lj, -1.0, 0.0, 1.0), PATH_BAD_TIME);
    assert_status(path_line_jog_change(&lj, NAN, 0.0, 1.0), PATH_BAD_INPUT);
    assert_status(path_line_jog_change(&lj, 0.5, NAN, 1.0), PATH_BAD_INPUT);
    assert_status(path_line_jog_change(&lj, 0.5, 0.0, 0.0), PATH_BAD_ACCEL);
    assert_status(path_line_jog_change(NULL, 0.5, 0.0, 1.0), PATH_BAD_INPUT);
    assert_true(memcmp(&lj, &lgood, sizeof lj) == 0);
    lj.vc.profile = (PathProfile)9;
    assert_status(path_line_jog_change(&lj, 2.0, 0.0, 1.0), PATH_BAD_PROFILE);
    assert_status(path_circle_jog_change(&cj, -1.0, 0.0, 1.0), PATH_BAD_TIME);
    assert_status(path_circle_jog_change(&cj, INFINITY, 0.0, 1.0), PATH_BAD_INPUT);
    assert_status(path_circle_jog_change(&cj, 0.5, INFINITY, 1.0), PATH_BAD_INPUT);
    assert_status(path_circle_jog_change(&cj, 0.5, 0.0, -1.0), PATH_BAD_ACCEL);
    assert_status(path_circle_jog_change(NULL, 0.5, 0.0, 1.0), PATH_BAD_INPUT);
    assert_true(memcmp(&cj, &cgood, sizeof cj) == 0);
    cj.vc.profile = (PathProfile)9;
    assert_status(path_circle_jog_change(&cj, 2.0, 0.0, 1.0), PATH_BAD_PROFILE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_velocity_change_end_time),
        cmocka_unit_test(test_velocity_change_speeds_and_limit),
        cmocka_unit_test(test_velocity_change_integral_and_derivatives),
        cmocka_unit_test(test_jerk_continuity),
        cmocka_unit_test(test_line_jog),
        cmocka_unit_test(test_line_jog_stop_and_reverse),
        cmocka_unit_test(test_line_jog_change),
        cmocka_unit_test(test_circle_jog),
        cmocka_unit_test(test_circle_jog_start),
        cmocka_unit_test(test_circle_orientation),
        cmocka_unit_test(test_circle_jog_change),
        cmocka_unit_test(test_init_bad_input),
        cmocka_unit_test(test_init_bad_direction_and_radius),
        cmocka_unit_test(test_init_bad_accel),
        cmocka_unit_test(test_init_overflow),
        cmocka_unit_test(test_init_bad_profile),
        cmocka_unit_test(test_eval_errors),
        cmocka_unit_test(test_eval_too_late),
        cmocka_unit_test(test_change_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
