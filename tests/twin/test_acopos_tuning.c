/* test_acopos_tuning.c -- the tuning procedure of thesis 9.5 run on the drive model and MODEL.md's
 * axis 1 at home (tests/twin/acopos_axis.h), the tuned speed loop against its analytic second-order
 * behaviour, the 0.0009 rad position step, and the gains in twin/acopos.params checked
 * to be the procedure's result. Prints the figures of twin/README.md (Tuning). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <cmocka.h>
#include "twin/drive_params.h"
#include "tests/twin/acopos_axis.h"

#define TS (ACOPOS_CURRENT_SAMPLE_NS * 1e-9)
#define PARAMS_FILE "twin/acopos.params"
#define GRID 1.1 /* the procedure's search step: gains on a x1.1 grid */

/* "Too much oscillation" (9.5), made measurable: the speed loop's load step (P only) may
 * overshoot its final deviation by 10 %, with PI swing back past zero by 10 % of its first peak;
 * the position loop may add 10 points of overshoot to the 0.0009 rad step
 * over what the speed loop alone gives (pos_kv = 10 1/s). */
#define SPEED_P_OVERSHOOT 0.10
#define SPEED_PI_OVERSHOOT 0.10
#define POS_ADDED_OVERSHOOT 0.10
#define STEP 0.0009 /* rad, motor side (9.5) */

static AcoposParams file_params(int axis)
{
    DriveParamSet set;
    ParseError e;
    int rc = drive_params_load(PARAMS_FILE, &set, &e);
    if (rc != 0)
        fail_msg("%s:%d: %s", e.file, e.line, e.reason);
    return set.axis[axis];
}

/* The drive's limits and resolver from the file, the gains and feed-forward from the caller. */
static AcoposParams tuning_params(int axis, double speed_kv, double speed_tn, double pos_kv)
{
    AcoposParams p = file_params(axis);
    p.speed_kv = speed_kv;
    p.speed_tn = speed_tn;
    p.pos_kv = pos_kv;
    p.pos_tn = 0;
    p.ff_kv_torque = p.ff_inertia = p.ff_torque_pos = p.ff_torque_neg = 0;
    p.lag_limit = 1000; /* the tuning must not trip */
    p.brake_delay = 0;
    return p;
}

static AxisPlant axis_plant(int axis, double kt)
{
    AxisPlant pl;
    axis_from_model(&pl, axis, kt);
    pl.tau_ext = 0; /* horizontal test: gravity is a constant the integrator takes, not dynamics */
    return pl;
}

/* The speed loop's step: a load step on the speed controller (the position controller off,
 * pos_kv = 0, the axis running at 20 rad/s, friction on one side so the response is linear):
 * at t = 0.1 s torque_load steps by -1 N m (a deviation of 1.5 rad/s, three speed quanta) (i_feed, added after the speed controller, so the
 * controller sees a clean disturbance; a set-speed step through s_set would carry the speed
 * feed-forward's prediction spike). The speed deviation d(t) = w - w(0.1 s):
 *  - P only (tn = 0): d settles at the loop's offset d_f; returns the overshoot (max d - d_f)/d_f
 *    and, in *t_rise, the 10-90 % rise time of d;
 *  - PI: d returns to 0; returns the overswing past 0 over the first peak. */
#define LOAD_STEP (-1.0)
static double speed_step(int axis, const AcoposParams *p, double *t_rise)
{
    AcoposDrive d;
    AxisPlant pl = axis_plant(axis, p->torque_constant);
    DriveCommand c = {.control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE,
                      .mode = DRIVE_MODE_POSITION};
    double w0 = 0, dmax = 0, dmin = 0, dfin = 0, t10 = -1, t90 = -1, dl[6000];
    int k, n0 = 0, nf = 0, m = 0;
    acopos_init(&d, p);
    for (k = 0; k < 6000; k++) { /* 0.3 s */
        double t = k * TS;
        if (k % ACOPOS_POSITION_DIV == 0) {
            c.s_set += 20.0 * ACOPOS_POSITION_SAMPLE_NS * 1e-9;
            c.torque_load = t < 0.1 ? 0 : LOAD_STEP;
        }
        axis_sample(&d, &pl, &c);
        if (t > 0.09 && t < 0.1)
            w0 += pl.omega, n0++;
        if (t >= 0.1)
            dl[m++] = pl.omega;
        if (t > 0.25)
            dfin += pl.omega, nf++;
    }
    w0 /= n0;
    dfin = dfin / nf - w0;
    for (k = 0; k < m; k++) {
        double dv = (dl[k] - w0) / (LOAD_STEP < 0 ? -1 : 1); /* positive first swing */
        if (dv > dmax)
            dmax = dv;
        if (dv < dmin && dmax > 0)
            dmin = dv;
    }
    if (p->speed_tn == 0) {
        double df = fabs(dfin);
        for (k = 0; k < m; k++) {
            double dv = -(dl[k] - w0);
            if (t10 < 0 && dv >= 0.1 * df)
                t10 = k * TS;
            if (t90 < 0 && dv >= 0.9 * df)
                t90 = k * TS;
        }
        if (t_rise)
            *t_rise = t90 - t10;
        return (dmax - df) / df;
    }
    return -dmin / dmax;
}

typedef struct StepResponse {
    double rise;     /* s, 10 % -> 90 % of the step */
    double overshoot;/* of the step */
    double settle;   /* s, last time outside +-5 % of the step or +-1.5 resolver counts */
    double final;    /* rad, mean over the last 10 ms */
} StepResponse;

/* The 0.0009 rad position step of 9.5 at t = 0, the axis at rest; true angle measured. */
static StepResponse position_step(int axis, const AcoposParams *p, FILE *trace)
{
    AcoposDrive d;
    AxisPlant pl = axis_plant(axis, p->torque_constant);
    DriveCommand c = {.control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE,
                      .mode = DRIVE_MODE_POSITION};
    StepResponse r = {0, 0, 0, 0};
    double t10 = -1, t90 = -1, xmax = 0, band, fin = 0;
    int k, nfin = 0;
    pl.fc = 0; /* a small step from rest would stick on Coulomb friction: linear response here */
    band = 1.5 * 6.283185307179586 / p->resolver_counts;
    if (band < 0.05 * STEP)
        band = 0.05 * STEP;
    acopos_init(&d, p);
    for (k = -80; k < 1600; k++) { /* 4 ms at rest, then 80 ms */
        double t = k * TS, x;
        c.s_set = k >= 0 ? STEP : 0;
        axis_sample(&d, &pl, &c);
        x = pl.theta;
        if (k < 0)
            continue;
        if (x > xmax)
            xmax = x;
        if (t10 < 0 && x >= 0.1 * STEP)
            t10 = t;
        if (t90 < 0 && x >= 0.9 * STEP)
            t90 = t;
        if (fabs(x - STEP) > band)
            r.settle = t + TS;
        if (t >= 0.07)
            fin += x, nfin++;
        if (trace && k % 4 == 0 && t < 0.02)
            fprintf(trace, "%.5f %.6f %.6f\n", t * 1e3, x / STEP, d.s_act / STEP);
    }
    r.rise = t90 - t10;
    r.overshoot = xmax / STEP - 1;
    r.final = fin / nfin;
    return r;
}

/* The procedure of 9.5; results into *kv, *tn, *kvp. */
static void tune(int axis, double *kv, double *tn, double *kvp)
{
    AcoposParams p;
    double g, os0;
    /* 1. speed controller, position controller off, tn off: kv as large as possible */
    for (g = 0.01;; g *= GRID) {
        p = tuning_params(axis, g * GRID, 0, 0);
        if (speed_step(axis, &p, NULL) > SPEED_P_OVERSHOOT || g > 100)
            break;
    }
    *kv = g;
    /* 2. tn as small as possible */
    for (g = 0.1;; g /= GRID) {
        p = tuning_params(axis, *kv, g / GRID, 0);
        if (speed_step(axis, &p, NULL) > SPEED_PI_OVERSHOOT || g < 1e-3)
            break;
    }
    *tn = g;
    /* 3. position controller: kv as large as the step allows */
    p = tuning_params(axis, *kv, *tn, 10);
    os0 = position_step(axis, &p, NULL).overshoot;
    for (g = 10;; g *= GRID) {
        p = tuning_params(axis, *kv, *tn, g * GRID);
        if (position_step(axis, &p, NULL).overshoot > os0 + POS_ADDED_OVERSHOOT || g > 1000)
            break;
    }
    *kvp = g;
}

static void tuning_gives_the_file_gains(int axis)
{
    AcoposParams f = file_params(axis);
    double kv, tn, kvp;
    tune(axis, &kv, &tn, &kvp);
    printf("tuning (9.5) on axis %d at home, J = %.4g kg m^2: speed_kv = %.4g A s/rad, "
           "speed_tn = %.4g s, pos_kv = %.4g 1/s\n", axis + 1, axis_plant(axis, 0.6).J, kv, tn, kvp);
    /* The file holds the procedure's result rounded down to two significant digits: within one
     * grid step (x1.1) below it, never above (above is "too much oscillation"). */
    assert_true(f.speed_kv <= kv * 1.0000001 && f.speed_kv > kv / GRID);
    assert_true(f.speed_tn >= tn / 1.0000001 && f.speed_tn < tn * GRID);
    assert_true(f.pos_kv <= kvp * 1.0000001 && f.pos_kv > kvp / GRID);
}

/* Axes 2 and 3 are axis 1 (the same motor, gear and arm at home). */
static void test_tuning_procedure_gives_the_file_gains(void **state)
{
    (void)state;
    tuning_gives_the_file_gains(0);
    tuning_gives_the_file_gains(3);
}

/* The tuned speed loop (P part, the first step of 9.5) as a continuous-time model: the current
 * lag tau_i i' = i_ref - i, J w' = kt i, the measurement as one lag T_m m' = w - m with
 * T_m = T_s (1-c)/c (the discrete filter v += c (v_raw - v), c = 1 - exp(-T_s/tau_f), lags a ramp
 * by that) + T_s/2 (the controller's hold) + T_s/2 (the backward difference is half a sample
 * old), i_ref = -kv m + D/kt. Closed: the third-order loop
 *   w/D = (1 + s T_m) / (J s (1 + s tau_i)(1 + s T_m) + kv kt),
 * near the second-order one of wn^2 = kv kt/(J T_sigma), 2 zeta wn = 1/T_sigma, T_sigma = tau_i + T_m.
 * Its load-step response is computed here (RK4, 1 us steps: exact to far below the tolerances).
 * Tolerances: the lags stand for delays and a sampled controller, which respond later but then
 * faster than lags of the same sum: a few points of overshoot, ~20 % of rise time: 6 points, 30 %. */
static void analytic_load_step(double J, double kt, double kv, double tau_i, double tm, double *os,
                               double *tr)
{
    double x[3] = {0, 0, 0}, h = 1e-6, ymax = 0, t10 = -1, t90 = -1, yf = -1.0 / (kv * kt) * kt;
    int n, j;
    /* x = (i, w, m); D = 1 N m load step, w normalised by its final value -D/(kv kt) * kt/kt */
    for (n = 0; n < 30000; n++) {
        double k[4][3], xs[3], y;
        for (j = 0; j < 4; j++) {
            int m;
            for (m = 0; m < 3; m++)
                xs[m] = x[m] + (j == 0 ? 0 : (j == 3 ? h : h / 2) * k[j - 1][m]);
            k[j][0] = (-kv * xs[2] + 1.0 / kt - xs[0]) / tau_i;
            k[j][1] = kt * xs[0] / J;
            k[j][2] = (xs[1] - xs[2]) / tm;
        }
        for (j = 0; j < 3; j++)
            x[j] += h / 6 * (k[0][j] + 2 * k[1][j] + 2 * k[2][j] + k[3][j]);
        y = x[1] / (1.0 / (kv * kt)); /* final deviation of w: (1/kt)/kv ... normalised to 1 */
        if (y > ymax)
            ymax = y;
        if (t10 < 0 && y >= 0.1)
            t10 = (n + 1) * h;
        if (t90 < 0 && y >= 0.9)
            t90 = (n + 1) * h;
    }
    (void)yf;
    *os = ymax - 1;
    *tr = t90 - t10;
}

static void speed_loop_matches_second_order(int axis)
{
    AcoposParams f = file_params(axis), p = tuning_params(axis, f.speed_kv, 0, 0);
    AxisPlant pl = axis_plant(axis, f.torque_constant);
    double ts = ACOPOS_SPEED_SAMPLE_NS * 1e-9;
    double c = 1 - exp(-ts / ACOPOS_SPEED_FILTER_TAU);
    double tm = ts * (1 - c) / c + ts, tsig = p.current_tau + tm;
    double wn = sqrt(p.speed_kv * p.torque_constant / (pl.J * tsig));
    double zeta = 1 / (2 * wn * tsig), os_a, tr_a, tr;
    double os;
    p.resolver_counts = 16777216; /* the linear loop: quantisation is not in the model */
    os = speed_step(axis, &p, &tr);
    analytic_load_step(pl.J, p.torque_constant, p.speed_kv, p.current_tau, tm, &os_a, &tr_a);
    printf("axis %d speed loop load step (kv %.3g, tn off): overshoot %.1f %% (analytic %.1f %%), rise %.2f ms "
           "(analytic %.2f ms), zeta %.2f\n", axis + 1, p.speed_kv, os * 100, os_a * 100, tr * 1e3, tr_a * 1e3, zeta);
    assert_true(fabs(os - os_a) < 0.06);
    assert_true(fabs(tr - tr_a) < 0.30 * tr_a);
}

static void test_speed_loop_matches_second_order(void **state)
{
    (void)state;
    speed_loop_matches_second_order(0);
    speed_loop_matches_second_order(3);
}

/* The 0.0009 rad step with the file's gains, no feed-forward (10.5): settles at the step within
 * one resolver count (the drive cannot see closer), rises in about the speed loop's peak time,
 * overshoot below what the procedure allowed. Prints the figures and the trace. */
static void position_step_response(int axis)
{
    AcoposParams f = file_params(axis), p = tuning_params(axis, f.speed_kv, f.speed_tn, f.pos_kv), p0;
    FILE *trace = axis == 0 ? fopen("build/tests/twin/acopos_step.dat", "w") : NULL;
    StepResponse r = position_step(axis, &p, trace), r0;
    double count = 6.283185307179586 / p.resolver_counts;
    if (trace)
        fclose(trace);
    p0 = tuning_params(axis, f.speed_kv, f.speed_tn, 10);
    r0 = position_step(axis, &p0, NULL);
    printf("axis %d position step %.4g rad (pos_kv %.3g, speed_kv %.3g, speed_tn %.3g): rise %.2f ms, "
           "overshoot %.0f %%, settling %.1f ms (band +-%.2g rad), final %.4g rad\n", axis + 1, STEP,
           p.pos_kv, p.speed_kv, p.speed_tn, r.rise * 1e3, r.overshoot * 100, r.settle * 1e3,
           fmax(1.5 * count, 0.05 * STEP), r.final);
    assert_true(fabs(r.final - STEP) <= count);
    /* The file's gains are the procedure's rounded: the step's overshoot, which the resolver's
     * counts (one = 11 % of the step) make jitter by a few points from gain to gain, within the
     * criterion plus 5 points. */
    printf("  overshoot with pos_kv 10: %.0f %%\n", r0.overshoot * 100);
    assert_true(r.overshoot <= r0.overshoot + POS_ADDED_OVERSHOOT + 0.05);
    assert_true(r.rise > 0 && r.rise < 2e-3);  /* the speed loop's peak time is ~1.5 ms */
    assert_true(r.settle < 0.02);              /* the speed integrator's tn x a few */
}

static void test_position_step_response(void **state)
{
    (void)state;
    position_step_response(0);
    position_step_response(3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tuning_procedure_gives_the_file_gains),
        cmocka_unit_test(test_speed_loop_matches_second_order),
        cmocka_unit_test(test_position_step_response),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
