/* test_acopos_drive.c -- the simulated ACOPOS drive on its own rigid-axis plant (MODEL.md's axis 1
 * at home with gravity, Coulomb and viscous friction, tests/twin/acopos_axis.h): feed-forward, the
 * current lag, the limits (warning, not fault), the lag-error and overspeed faults, the resolver,
 * the brake, disabling mid-move, the encoder fault and its reset, homing, torque mode, and the
 * sample times of the three loops. Parameters: twin/acopos.params, axis 1. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>
#include "twin/drive_params.h"
#include "tests/twin/acopos_axis.h"

#define TS (ACOPOS_CURRENT_SAMPLE_NS * 1e-9)
#define TP (ACOPOS_POSITION_SAMPLE_NS * 1e-9)
#define PI 3.141592653589793
#define ON (DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE)

static AcoposParams P;  /* axis 1 of the file */
static AxisPlant PL;    /* axis 1 at home, with gravity */

static int setup(void **state)
{
    (void)state;
    if (acopos_axis1_load(&P, &PL) != 0)
        return -1;
    return PL.J > 0 ? 0 : -1;
}

static uint32_t status_of(const AcoposDrive *d)
{
    DriveStatus st;
    acopos_status(d, &st);
    return st.status;
}

/* Runs n samples with the command held. */
static void run(AcoposDrive *d, AxisPlant *pl, const DriveCommand *c, int n)
{
    int k;
    for (k = 0; k < n; k++)
        axis_sample(d, pl, c);
}

/* Enabled with the brake open (brake_delay waited out), holding s_set = 0 with gravity taken. */
static void start(AcoposDrive *d, AxisPlant *pl, const AcoposParams *p, DriveCommand *c)
{
    *pl = PL;
    acopos_init(d, p);
    memset(c, 0, sizeof *c);
    c->control = ON;
    c->torque_load = -pl->tau_ext; /* gravity, as the PLC's model would send it */
    run(d, pl, c, ((int)(p->brake_delay / TS) / 8 + 100) * 8); /* whole bus cycles */
}

/* The reference move: the cycloid s = S (t/T - sin(2 pi t/T)/(2 pi)), S = 20 rad, T = 0.2 s
 * (200 rad/s, 3140 rad/s^2, 1.8 N m peak: inside every limit; its acceleration starts and ends
 * at 0, as a robot's path does), and the exact torque the plant needs for it. */
#define MOVE_S 20.0
#define MOVE_T 0.2
static void move_ref(double t, double *s, double *v, double *a)
{
    double w = 2 * PI / MOVE_T;
    if (t <= 0) {
        *s = *v = *a = 0;
    } else if (t >= MOVE_T) {
        *s = MOVE_S, *v = *a = 0;
    } else {
        *s = MOVE_S * (t / MOVE_T - sin(w * t) / (2 * PI));
        *v = MOVE_S / MOVE_T * (1 - cos(w * t));
        *a = MOVE_S / MOVE_T * w * sin(w * t);
    }
}

static double plant_torque(const AxisPlant *pl, double v, double a)
{
    return pl->J * a + pl->b * v + (v > 0 ? pl->fc : v < 0 ? -pl->fc : 0) - pl->tau_ext;
}

typedef struct MoveResult {
    double lag_max;     /* rad, max |lag error| the drive reports over the move and 0.1 s after */
    double torque_rms;  /* N m, rms of (drive torque - the torque the plant needed) */
    double torque_peak; /* N m, peak of the needed torque */
} MoveResult;

static MoveResult do_move(int feed_forward)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    MoveResult r = {0, 0, 0};
    double sum = 0;
    int k, n = 0;
    start(&d, &pl, &P, &c);
    if (!feed_forward)
        c.torque_load = 0;
    for (k = 0; k < (int)((MOVE_T + 0.1) / TS); k++) {
        double t = k * TS, s, v, a;
        DriveStatus st;
        if (k % ACOPOS_POSITION_DIV == 0) {
            move_ref(t, &s, &v, &a);
            c.s_set = s;
            if (feed_forward)
                c.torque_load = plant_torque(&pl, v, a);
        }
        axis_sample(&d, &pl, &c);
        acopos_status(&d, &st);
        assert_int_equal(st.status & DRIVE_ST_FAULT, 0);
        if (fabs(st.lag_error) > r.lag_max)
            r.lag_max = fabs(st.lag_error);
        move_ref(t, &s, &v, &a);
        if (t < MOVE_T) {
            double need = plant_torque(&pl, v, a);
            sum += (st.torque_act - need) * (st.torque_act - need), n++;
            if (fabs(need) > r.torque_peak)
                r.torque_peak = fabs(need);
        }
    }
    r.torque_rms = sqrt(sum / n);
    return r;
}

/* Fig. 6.4 with torque_load = the exact torque: the speed loop has nothing left to correct but
 * the loops' delays, so the lag error must drop; the issue asks >= 5x. The drive's torque then
 * follows the needed torque up to the current lag and the 400 us steps of the set values (the
 * torque ramps by at most a_max' J TP ~ 0.03 N m per step) and the resolver's speed noise
 * through speed_kv (~0.5 rad/s x 1.1 A s/rad x 0.6 N m/A = 0.3 N m peak): rms < 10 % of peak. */
static void test_feed_forward_divides_lag_error(void **state)
{
    MoveResult with = do_move(1), without = do_move(0);
    (void)state;
    printf("reference move %.0f rad in %.1f s: lag error max %.3g rad with torque_load, %.3g rad "
           "without (x%.1f); drive torque - needed torque: rms %.3g N m (peak need %.3g N m)\n",
           MOVE_S, MOVE_T, with.lag_max, without.lag_max, without.lag_max / with.lag_max,
           with.torque_rms, with.torque_peak);
    assert_true(without.lag_max >= 5 * with.lag_max);
    assert_true(with.torque_rms < 0.1 * with.torque_peak);
}

/* Fig. 6.4's own parameters do the same job as torque_load: with ff_inertia = J, ff_kv_torque = b,
 * ff_torque_pos/neg = +-Fc and torque_load = gravity, the lag error is within 2x of the exact
 * torque_load case (the drive differentiates s_set twice by backward differences: a_feed is
 * half a position sample late, 2470 rad/s^2 x 0.2 ms x J = a few 1e-4 N m, small but not zero). */
static void test_fig64_parameters(void **state)
{
    AcoposParams p = P;
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    double lag = 0;
    int k;
    MoveResult exact = do_move(1);
    (void)state;
    p.ff_inertia = PL.J;
    p.ff_kv_torque = PL.b;
    p.ff_torque_pos = PL.fc;
    p.ff_torque_neg = -PL.fc;
    start(&d, &pl, &p, &c);
    for (k = 0; k < (int)((MOVE_T + 0.1) / TS); k++) {
        double s, v, a;
        DriveStatus st;
        if (k % ACOPOS_POSITION_DIV == 0) {
            move_ref(k * TS, &s, &v, &a);
            c.s_set = s;
        }
        axis_sample(&d, &pl, &c);
        acopos_status(&d, &st);
        if (fabs(st.lag_error) > lag)
            lag = fabs(st.lag_error);
    }
    printf("Fig. 6.4 parameters instead of torque_load: lag error max %.3g rad (exact torque_load "
           "%.3g rad)\n", lag, exact.lag_max);
    assert_true(lag < 2 * exact.lag_max + 2 * 6.283185307179586 / P.resolver_counts);
}

/* The parameter channel (drive_frame.h): a new par_seq writes one Fig. 6.4 parameter in any
 * state and is answered with its read-back in the same bus cycle's status; the same seq again
 * is not a new write; a value outside the drive table's range (drive_params.c), a non-finite
 * one or an unknown ParID is refused and the old value stays; a power-on (acopos_init) brings
 * the table's values back. Written over the channel, the four parameters act exactly as the
 * same values in the table (the move of test_fig64_parameters, bit for bit). */
static DriveStatus par_write(AcoposDrive *d, AxisPlant *pl, DriveCommand *c, uint32_t seq, int id,
                             double v)
{
    DriveStatus st;
    c->par_seq = seq;
    c->par_id = id;
    c->par_value = v;
    run(d, pl, c, ACOPOS_POSITION_DIV);
    acopos_status(d, &st);
    return st;
}

static double fig64_move(AcoposDrive *d, AxisPlant *pl, DriveCommand *c)
{
    double lag = 0;
    for (int k = 0; k < (int)((MOVE_T + 0.1) / TS); k++) {
        double s, v, a;
        DriveStatus st;
        if (k % ACOPOS_POSITION_DIV == 0) {
            move_ref(k * TS, &s, &v, &a);
            c->s_set = s;
        }
        axis_sample(d, pl, c);
        acopos_status(d, &st);
        lag = fmax(lag, fabs(st.lag_error));
    }
    return lag;
}

static void test_parameter_channel(void **state)
{
    AcoposDrive d;
    AxisPlant pl = PL;
    DriveCommand c = {0};
    DriveStatus st;
    (void)state;
    acopos_init(&d, &P);   /* the table: all four 0 (thesis 6.2) */
    st = par_write(&d, &pl, &c, 1, DRIVE_PAR_FF_INERTIA, PL.J);   /* disabled: taken too */
    assert_int_equal(st.par_ack, 1);
    assert_int_equal(st.par_result, DRIVE_PAR_OK);
    assert_true(st.par_value == PL.J && d.p.ff_inertia == PL.J);
    st = par_write(&d, &pl, &c, 1, DRIVE_PAR_FF_INERTIA, 2 * PL.J);  /* same seq: no write */
    assert_true(st.par_value == PL.J && d.p.ff_inertia == PL.J);
    st = par_write(&d, &pl, &c, 2, DRIVE_PAR_FF_INERTIA, 1.5);       /* over 1 kg m^2 */
    assert_int_equal(st.par_ack, 2);
    assert_int_equal(st.par_result, DRIVE_PAR_OUT_OF_RANGE);
    assert_true(st.par_value == PL.J && d.p.ff_inertia == PL.J);
    st = par_write(&d, &pl, &c, 3, DRIVE_PAR_FF_TORQUE_NEG, 0.17);   /* torque_neg must be <= 0 */
    assert_int_equal(st.par_result, DRIVE_PAR_OUT_OF_RANGE);
    assert_true(d.p.ff_torque_neg == 0.0);
    st = par_write(&d, &pl, &c, 4, DRIVE_PAR_FF_KV_TORQUE, NAN);
    assert_int_equal(st.par_result, DRIVE_PAR_OUT_OF_RANGE);
    assert_true(d.p.ff_kv_torque == 0.0);
    st = par_write(&d, &pl, &c, 5, 99, 1.0);
    assert_int_equal(st.par_result, DRIVE_PAR_UNKNOWN_ID);
    /* a read reports the value in force and writes nothing (the value sent is ignored) */
    st = par_write(&d, &pl, &c, 6, DRIVE_PAR_FF_INERTIA | DRIVE_PAR_READ, 0.5);
    assert_int_equal(st.par_ack, 6);
    assert_int_equal(st.par_result, DRIVE_PAR_OK);
    assert_true(st.par_value == PL.J && d.p.ff_inertia == PL.J);
    /* the quick-stop deceleration: the drive table's, read only */
    st = par_write(&d, &pl, &c, 7, DRIVE_PAR_QUICKSTOP_DECEL | DRIVE_PAR_READ, 0.0);
    assert_int_equal(st.par_result, DRIVE_PAR_OK);
    assert_true(st.par_value == P.quickstop_decel);
    st = par_write(&d, &pl, &c, 8, DRIVE_PAR_QUICKSTOP_DECEL, 100.0);
    assert_int_equal(st.par_result, DRIVE_PAR_READ_ONLY);
    assert_true(st.par_value == P.quickstop_decel && d.p.quickstop_decel == P.quickstop_decel);
    acopos_init(&d, &P);
    assert_true(d.p.ff_inertia == 0.0);

    /* the move with the values written over the channel == the same values in the table */
    AcoposParams p = P;
    AcoposDrive d1, d2;
    AxisPlant pl1, pl2;
    DriveCommand c1, c2;
    p.ff_inertia = PL.J;
    p.ff_kv_torque = PL.b;
    p.ff_torque_pos = PL.fc;
    p.ff_torque_neg = -PL.fc;
    start(&d1, &pl1, &p, &c1);
    start(&d2, &pl2, &P, &c2);
    static const int ids[4] = {DRIVE_PAR_FF_INERTIA, DRIVE_PAR_FF_KV_TORQUE,
                               DRIVE_PAR_FF_TORQUE_POS, DRIVE_PAR_FF_TORQUE_NEG};
    const double vals[4] = {PL.J, PL.b, PL.fc, -PL.fc};
    for (int k = 0; k < 4; k++) {   /* at rest: the same bus cycles for the first drive */
        st = par_write(&d2, &pl2, &c2, (uint32_t)k + 1, ids[k], vals[k]);
        assert_int_equal(st.par_result, DRIVE_PAR_OK);
        run(&d1, &pl1, &c1, ACOPOS_POSITION_DIV);
    }
    assert_true(memcmp(&d1.p, &d2.p, sizeof d1.p) == 0);
    double lag1 = fig64_move(&d1, &pl1, &c1), lag2 = fig64_move(&d2, &pl2, &c2);
    assert_true(lag1 == lag2);
    assert_true(pl1.theta == pl2.theta);
}

/* The current loop is the lag i_n = i_ref (1 - exp(-n TS / current_tau)) exactly (the drive
 * discretises it exactly): 1e-12 relative. Torque mode (9.1): the loops are off, the current is
 * torque_load / torque_constant, whatever s_set says; a plant whose true torque constant is 3x
 * the drive's (10.1) accelerates 3x as fast while the drive reports its own torque. */
static void test_torque_mode_and_current_lag(void **state)
{
    AcoposDrive d;
    AxisPlant pl = PL;
    DriveCommand c = {.control = ON, .mode = DRIVE_MODE_TORQUE, .s_set = 5.0, .torque_load = 1.5};
    DriveStatus st;
    double iref = 1.5 / P.torque_constant, i = 0, w0, t_run;
    int n;
    (void)state;
    pl.kt = 3 * P.torque_constant;
    pl.tau_ext = 0;
    pl.brake_torque = 0;
    acopos_init(&d, &P);
    for (n = 1; n <= 40; n++) {
        i = axis_sample(&d, &pl, &c);
        assert_true(fabs(i - iref * (1 - exp(-n * TS / P.current_tau))) < 1e-12 * iref);
    }
    w0 = pl.omega;
    run(&d, &pl, &c, 40);
    t_run = 40 * TS;
    acopos_status(&d, &st);
    assert_true(fabs(st.torque_act - 1.5) < 1e-9);
    assert_true(fabs(st.lag_error) == 0); /* no position control, nothing monitored */
    assert_true(st.status & DRIVE_ST_ENABLED);
    /* J dw/dt = 3 kt i - Fc - b w: over 2 ms (17 rad/s) the speed term b w is 0.3 % of the torque */
    {
        double acc = (pl.omega - w0) / t_run, expect = (3 * 1.5 - pl.fc) / pl.J;
        assert_true(fabs(acc - expect) < 0.01 * expect);
    }
}

/* A brief saturation: a 0.05 rad step asks for far more than torque_max for a moment. The drive
 * clips (current never above torque_max / torque_constant), reports TORQUE_LIMIT + WARNING, no
 * fault; once the axis is there, both clear. */
static void test_torque_limit_is_a_warning(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    double i_lim = P.torque_max / P.torque_constant;
    int k, seen = 0, last_clip = -1, last_flag = -1;
    (void)state;
    start(&d, &pl, &P, &c);
    c.s_set = 0.05;
    for (k = 0; k < 4000; k++) {
        double i = axis_sample(&d, &pl, &c);
        uint32_t s = status_of(&d);
        assert_true(fabs(i) <= i_lim * (1 + 1e-12));
        assert_int_equal(s & DRIVE_ST_FAULT, 0);
        if (d.limit_mask & 1u) /* clipped in this sample */
            last_clip = k;
        if (s & DRIVE_ST_TORQUE_LIMIT) {
            assert_true(s & DRIVE_ST_WARNING);
            seen = 1;
            last_flag = k;
        }
    }
    assert_true(seen);
    /* the flag covers the bus cycle of the clip: it ends 7 samples after the last one */
    assert_int_equal(last_flag - last_clip, ACOPOS_POSITION_DIV - 1);
    assert_int_equal(status_of(&d) & (DRIVE_ST_TORQUE_LIMIT | DRIVE_ST_WARNING), 0);
    /* and the axis got there: the drive holds s_act = s_set, so the true angle is within the
     * one count the floor of the resolver leaves, plus one of the speed noise's jitter */
    assert_true(fabs(pl.theta - 0.05) < 2 * 6.283185307179586 / P.resolver_counts);
}

/* Lag error while the torque is saturated: a set position accelerating at 50000 rad/s^2 needs
 * 26 N m, the drive has 8: the lag grows past lag_limit -> LAG fault, the controller off at once
 * (current 0), the brake holding brake_delay later, the plant finite and at rest. */
static void test_lag_error_fault(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    DriveStatus st;
    int k, k_fault = -1, k_brake = -1, brake_closed;
    double lag_before = 0;
    (void)state;
    start(&d, &pl, &P, &c);
    for (k = 0; k < 20000; k++) {
        double t = k * TS;
        if (k % ACOPOS_POSITION_DIV == 0)
            c.s_set = 0.5 * 50000 * t * t;
        brake_closed = 0;
        {
            double i = acopos_sample(&d, &c, pl.theta, pl.omega, &brake_closed);
            axis_step(&pl, i, brake_closed, TS);
            acopos_status(&d, &st);
            if (k_fault < 0 && (st.status & DRIVE_ST_FAULT)) {
                k_fault = k;
                assert_int_equal(st.error_id, DRIVE_ERR_LAG);
                assert_true(fabs(st.lag_error) > P.lag_limit);
                assert_true(lag_before <= P.lag_limit); /* not earlier than the limit */
            }
            lag_before = fabs(st.lag_error);
            if (k_fault >= 0) {
                assert_true(i == 0);
                assert_int_equal(st.status & DRIVE_ST_ENABLED, 0);
            }
            if (k_fault >= 0 && k_brake < 0 && brake_closed)
                k_brake = k;
        }
    }
    assert_true(k_fault > 0);
    /* the brake: it closes brake_delay (brake_samples) after the fault; the count starts in the
     * sample after the fault's (the fault is found inside the sample), so +-1 sample */
    assert_true(k_brake - k_fault >= (int)d.brake_samples - 1 && k_brake - k_fault <= (int)d.brake_samples + 1);
    assert_true(isfinite(pl.theta) && pl.omega == 0.0);
}

/* Speed limit: a set position running at 700 rad/s > speed_max: the set speed is clamped
 * (WARNING), the axis runs at speed_max (within 2 %: the speed loop's noise), the lag grows and
 * ends in the LAG fault, not in overspeed. Overspeed: torque mode, 8 N m: the axis passes
 * 1.2 speed_max -> OVERSPEED fault. */
static void test_speed_limit_and_overspeed(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    DriveStatus st;
    int k, warned = 0;
    double wmax = 0;
    (void)state;
    start(&d, &pl, &P, &c);
    for (k = 0; k < 20000 && !(status_of(&d) & DRIVE_ST_FAULT); k++) {
        if (k % ACOPOS_POSITION_DIV == 0)
            c.s_set = 700.0 * k * TS;
        axis_sample(&d, &pl, &c);
        if (status_of(&d) & DRIVE_ST_WARNING)
            warned = 1;
        if (pl.omega > wmax)
            wmax = pl.omega;
    }
    acopos_status(&d, &st);
    assert_true(warned);
    assert_int_equal(st.error_id, DRIVE_ERR_LAG);
    assert_true(wmax < 1.02 * P.speed_max);

    start(&d, &pl, &P, &c);
    c.mode = DRIVE_MODE_TORQUE;
    c.torque_load = P.torque_max;
    run(&d, &pl, &c, 40000);
    acopos_status(&d, &st);
    assert_int_equal(st.error_id, DRIVE_ERR_OVERSPEED);
    assert_true(isfinite(pl.omega));
}

/* The resolver: s_act is a whole number of counts 2 pi / resolver_counts (plus the homing
 * offset, 0 here); moving slowly, each change of s_act is one count. */
static void test_resolver_quantisation(void **state)
{
    AcoposDrive d;
    DriveCommand c = {0};
    DriveStatus st;
    double q = 2 * PI / P.resolver_counts, prev = 0;
    int k, closed, steps = 0;
    (void)state;
    acopos_init(&d, &P);
    for (k = 0; k < 1000; k++) {
        double theta = 0.37 * q * k; /* 0.37 counts per sample */
        acopos_sample(&d, &c, theta, 0, &closed);
        acopos_status(&d, &st);
        assert_true(fabs(st.s_act / q - floor(theta / q)) < 1e-6);
        if (k > 0 && st.s_act != prev) {
            assert_true(fabs(st.s_act - prev - q) < 1e-12);
            steps++;
        }
        prev = st.s_act;
    }
    assert_true(abs(steps - 370) <= 1);
}

/* Powered up at a pose away from 0 (a twin started at theta0, arm 1 at 0.5 rad = 11 motor rad):
 * the first resolver reading starts the speed difference, so the drive sees no speed and
 * raises no OVERSPEED fault; it measures v_act = 0 and can be enabled at once. */
static void test_power_up_away_from_zero(void **state)
{
    AcoposDrive d;
    DriveCommand c = {0};
    DriveStatus st;
    const double theta = 11.0; /* rad, motor side */
    int k, closed;
    (void)state;
    acopos_init(&d, &P);
    for (k = 0; k < 8 * 10; k++) /* 10 bus cycles, still disabled */
        acopos_sample(&d, &c, theta, 0, &closed);
    acopos_status(&d, &st);
    assert_int_equal(st.error_id, DRIVE_ERR_NONE);
    assert_true((st.status & DRIVE_ST_FAULT) == 0 && (st.status & DRIVE_ST_READY) != 0);
    assert_true(fabs(st.v_act) < 1e-12); /* a resting axis: exactly no speed */
}

/* The brake: enabled and asked to open, it holds for brake_delay (the axis under gravity does not
 * move, BRAKE_OPEN clear), then opens; asked to close (ENABLE dropped), the controller holds the
 * position until the brake holds, then switches off. */
static void test_brake_delay(void **state)
{
    AcoposDrive d;
    AxisPlant pl = PL;
    DriveCommand c = {.control = DRIVE_CTRL_ENABLE};
    int k, closed = 0, n;
    (void)state;
    acopos_init(&d, &P);
    n = (int)ceil(P.brake_delay / TS - 1e-9);
    run(&d, &pl, &c, 100); /* enabled, brake not asked: closed */
    assert_true((status_of(&d) & DRIVE_ST_ENABLED) && !(status_of(&d) & DRIVE_ST_BRAKE_OPEN));
    c.control = ON;
    for (k = 1; k <= n + 1; k++) {
        acopos_sample(&d, &c, pl.theta, pl.omega, &closed);
        if (k < n)
            assert_true(closed && !(status_of(&d) & DRIVE_ST_BRAKE_OPEN));
    }
    assert_true(!closed && (status_of(&d) & DRIVE_ST_BRAKE_OPEN));
    pl = PL;
    c.torque_load = -pl.tau_ext;
    run(&d, &pl, &c, 4000);
    c.control = 0;
    for (k = 1; k <= n + 1; k++) {
        double i = acopos_sample(&d, &c, pl.theta, pl.omega, &closed);
        axis_step(&pl, i, closed, TS);
        if (k < n)
            assert_true(!closed && (status_of(&d) & DRIVE_ST_ENABLED) && i != 0);
    }
    assert_true(closed && !(status_of(&d) & DRIVE_ST_ENABLED));
    /* held by the controller then the brake: within a few counts of 0 */
    run(&d, &pl, &c, 2000);
    assert_true(fabs(pl.theta) < 5 * 2 * PI / P.resolver_counts && pl.omega == 0);
}

/* ENABLE dropped mid-move (100 rad/s): the drive stops following s_set, holds the last set
 * position until the brake has closed (brake_delay), then switches off; the axis ends at rest,
 * finite, where it was told to stop (within the braking distance at the torque limit, below
 * lag_limit, so no fault). */
static void test_disable_mid_move(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    DriveStatus st;
    int k;
    double s_hold = 0;
    (void)state;
    start(&d, &pl, &P, &c);
    for (k = 0; k < 4000; k++) {
        if (k % ACOPOS_POSITION_DIV == 0)
            c.s_set = 100.0 * k * TS;
        axis_sample(&d, &pl, &c);
    }
    s_hold = c.s_set;
    c.control = 0;
    for (k = 0; k < 4000; k++) {
        if (k % ACOPOS_POSITION_DIV == 0)
            c.s_set = 100.0 * (k + 4000) * TS; /* the PLC keeps sending: ignored */
        axis_sample(&d, &pl, &c);
    }
    acopos_status(&d, &st);
    assert_int_equal(st.status & (DRIVE_ST_ENABLED | DRIVE_ST_FAULT | DRIVE_ST_BRAKE_OPEN), 0);
    /* it stops at the torque limit: 100 rad/s under (torque_max - gravity) / J at most
     * v^2 / (2 a) = 0.33 rad past the held set position, and comes back to it */
    assert_true(pl.omega == 0);
    assert_true(fabs(pl.theta - s_hold) < 100.0 * 100.0 * PL.J / (2 * (P.torque_max + PL.tau_ext)));
}

/* Encoder fault mid-move: at once no current, FAULT with ENCODER, HOMED lost, brake closing. A
 * reset while the cause is still reported is refused; once it is gone the reset clears it, but
 * the controller comes on only after ENABLE was low. A non-finite angle is the same fault. */
static void test_encoder_fault_and_reset(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    DriveStatus st;
    int k;
    double i;
    (void)state;
    start(&d, &pl, &P, &c);
    c.control |= DRIVE_CTRL_SET_HOME;
    run(&d, &pl, &c, 8);
    assert_true(status_of(&d) & DRIVE_ST_HOMED);
    for (k = 0; k < 800; k++) {
        if (k % ACOPOS_POSITION_DIV == 0)
            c.s_set = 50.0 * k * TS;
        axis_sample(&d, &pl, &c);
    }
    acopos_fault(&d, DRIVE_ERR_ENCODER);
    i = axis_sample(&d, &pl, &c);
    acopos_status(&d, &st);
    assert_true(i == 0);
    assert_int_equal(st.error_id, DRIVE_ERR_ENCODER);
    assert_int_equal(st.status & (DRIVE_ST_FAULT | DRIVE_ST_READY | DRIVE_ST_ENABLED | DRIVE_ST_HOMED),
                     DRIVE_ST_FAULT);
    /* still reported every bus cycle: reset refused */
    for (k = 0; k < 80; k++) {
        if (k % 8 == 0)
            acopos_fault(&d, DRIVE_ERR_ENCODER);
        c.control = (k / 8) % 2 ? ON | DRIVE_CTRL_FAULT_RESET : ON;
        axis_sample(&d, &pl, &c);
        assert_true(status_of(&d) & DRIVE_ST_FAULT);
    }
    /* gone: the next reset edge clears; ENABLE still high does not switch on */
    run(&d, &pl, &c, 1000);
    c.control = ON;
    run(&d, &pl, &c, 8);
    c.control = ON | DRIVE_CTRL_FAULT_RESET;
    run(&d, &pl, &c, 8);
    acopos_status(&d, &st);
    assert_int_equal(st.error_id, DRIVE_ERR_NONE);
    assert_int_equal(st.status & (DRIVE_ST_READY | DRIVE_ST_ENABLED | DRIVE_ST_FAULT), DRIVE_ST_READY);
    c.control = 0;
    run(&d, &pl, &c, 8);
    c.control = ON;
    c.s_set = d.s_act;
    run(&d, &pl, &c, 8);
    assert_true(status_of(&d) & DRIVE_ST_ENABLED);
    /* a NaN from the plant's side is the resolver fault too, never a NaN current */
    i = acopos_sample(&d, &c, NAN, 0, &k);
    acopos_status(&d, &st);
    assert_true(i == 0 && k == 1 - (int)d.brake_open && st.error_id == DRIVE_ERR_ENCODER);
}

/* SET_HOME's edge: s_act = home_position (to rounding); enabled, with s_set of the new frame in
 * the same command, no lag fault and no speed spike. */
static void test_set_home(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    DriveStatus st;
    int k;
    (void)state;
    start(&d, &pl, &P, &c);
    c.control |= DRIVE_CTRL_SET_HOME;
    c.home_position = 123.456;
    c.s_set = 123.456;
    for (k = 0; k < 800; k++) {
        axis_sample(&d, &pl, &c);
        acopos_status(&d, &st);
        assert_true(fabs(st.v_act) < 5); /* 5 rad/s: a few counts of noise, not 123 rad / 200 us */
        assert_int_equal(st.status & DRIVE_ST_FAULT, 0);
    }
    assert_true(st.status & DRIVE_ST_HOMED);
    assert_true(fabs(st.s_act - 123.456) < 2 * 2 * PI / P.resolver_counts);
    assert_true(fabs(pl.theta) < 2 * 2 * PI / P.resolver_counts); /* the axis did not move */
}

/* Sample times: on a moving axis, the current changes every 50 us sample, the measured speed
 * only every 4th (200 us), the lag error and torque_feed only every 8th (400 us), at k % 8 == 0. */
static void test_sample_times(void **state)
{
    AcoposDrive d;
    AxisPlant pl;
    DriveCommand c;
    DriveStatus prev, st;
    int k, cur = 0;
    (void)state;
    start(&d, &pl, &P, &c);
    acopos_status(&d, &prev);
    assert_int_equal(d.k, 0);
    for (k = 0; k < 400; k++) {
        double t = k * TS;
        c.s_set = 100 * t * t; /* changes every sample: only the position loop's samples take it */
        c.torque_load = -pl.tau_ext + 0.001 * k;
        axis_sample(&d, &pl, &c);
        acopos_status(&d, &st);
        if (k % ACOPOS_SPEED_DIV != 0)
            assert_true(st.v_act == prev.v_act);
        if (k % ACOPOS_POSITION_DIV != 0) {
            assert_true(st.lag_error == prev.lag_error);
            assert_true(st.torque_feed == prev.torque_feed);
        } else if (k > 0) {
            assert_true(st.torque_feed != prev.torque_feed);
        }
        if (k % ACOPOS_SPEED_DIV != 0)
            cur += st.torque_act != prev.torque_act;
        prev = st;
    }
    /* the current lag moves between the speed samples (its reference is held there); the
     * first samples of the move leave it where it was (a set position of 100 t^2 moves by less
     * than a resolver count in the first ms): 290 of the 300 */
    assert_true(cur >= 290);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_feed_forward_divides_lag_error),
        cmocka_unit_test(test_fig64_parameters),
        cmocka_unit_test(test_parameter_channel),
        cmocka_unit_test(test_torque_mode_and_current_lag),
        cmocka_unit_test(test_torque_limit_is_a_warning),
        cmocka_unit_test(test_lag_error_fault),
        cmocka_unit_test(test_speed_limit_and_overspeed),
        cmocka_unit_test(test_resolver_quantisation),
        cmocka_unit_test(test_power_up_away_from_zero),
        cmocka_unit_test(test_brake_delay),
        cmocka_unit_test(test_disable_mid_move),
        cmocka_unit_test(test_encoder_fault_and_reset),
        cmocka_unit_test(test_set_home),
        cmocka_unit_test(test_sample_times),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
