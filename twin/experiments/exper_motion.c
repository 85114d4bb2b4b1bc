/* exper_motion.c -- the motion experiments (thesis 9.4-9.5) and the identification: the
 * motor-side inertia from the torque of constant-acceleration phases (eq. 50, least squares),
 * moves with a model as torque_load (9.4.2, and the 80 m/s^2 move of issue 8), the 0.0009 rad
 * position step, and `identify` (9.1-9.4 fitted at once). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "twin/experiments/exper_internal.h"
#include "robot/dynamics.h"
#include "robot/kinematics.h"
#include "robot/path.h"

#define PI 3.141592653589793

/* The measured friction law: Coulomb plus the piecewise-linear speed-dependent part through
 * (0, 0), (w1, sp1), (w2, sp2), held above w2 (what the experiments reach). */
typedef struct FrictionFit {
    double tau_c, w1, sp1, w2, sp2;
} FrictionFit;

static double fit_friction(const FrictionFit *F, double omega)
{
    double w = fabs(omega), sp;
    if (w == 0.0)
        return 0.0;
    if (w <= F->w1)
        sp = F->sp1 * w / F->w1;
    else if (w <= F->w2)
        sp = F->sp1 + (F->sp2 - F->sp1) * (w - F->w1) / (F->w2 - F->w1);
    else
        sp = F->sp2;
    return (omega > 0 ? 1.0 : -1.0) * (F->tau_c + sp);
}

/* The torque the plant needs for axis 1 alone (others clamped) at motor angle, speed and
 * acceleration s, v, a (theta = s / r): the plant's own model, friction included. */
static double needed_torque(const RobotParameter *P, double s, double v, double a)
{
    double r = P->GearRatio;
    const double th[4] = {s / r, 0, 0, 0}, dth[4] = {v / r, 0, 0, 0}, ddth[4] = {a / r, 0, 0, 0};
    double tau[4];
    return dyn_inverse_dynamics(P, th, dth, ddth, 1, tau) == DYN_OK ? tau[0] : NAN;
}

/* One constant-acceleration run (9.4.1): upwards (negative) from rest with acc up to omega,
 * the acceleration phase centred on theta = 0. Least-squares sums of J over its samples from
 * 5 ms after the start to its end (the loops' transient excluded): y = tau_act + tau_g -
 * friction(v_set) = J a. Also the mean drive torque of those samples and the plant's. */
typedef struct AccRun {
    double saa, say;              /* sum a^2, sum a y */
    double tau_mean, tau_true;    /* N m: mean drive torque, the plant's needed torque */
    int n;
} AccRun;

static int acc_run(const ExperSetup *s, const DriveParamSet *dp, double acc, double omega,
                   const FrictionFit *F, double tau_g, AccRun *out, char *why, size_t nwhy)
{
    double r = s->ctrl.GearRatio, d_acc = 0.5 * omega * omega / acc;
    Trapezoid p;
    ExperRig g;
    trapezoid_init(&p, -1.0, acc, omega, 0.002 * omega, truth_inertia(&s->ctrl));
    if (rig_start(&g, dp, &s->pp, 0.5 * d_acc / r, DRIVE_MODE_POSITION, 0.0, why, nwhy) != 0 ||
        rig_run(&g, trapezoid_ref, &p, p.t3 + 0.01, why, nwhy) != 0) {
        rig_free(&g);
        return -1;
    }
    memset(out, 0, sizeof *out);
    double sum = 0.0, sum_true = 0.0;
    for (int i = 0; i < g.nrec; i++) {
        const RigSample *x = &g.rec[i];
        if (x->t < 0.005 || x->t >= p.t1)
            continue;
        double y = x->torque_act + tau_g - fit_friction(F, x->ref.v);
        out->saa += x->ref.a * x->ref.a;
        out->say += x->ref.a * y;
        sum += x->torque_act;
        sum_true += needed_torque(&s->pp.robot, g.s0 + x->ref.s, x->ref.v, x->ref.a);
        out->n++;
    }
    rig_free(&g);
    if (out->n < 5) {
        snprintf(why, nwhy, "acceleration %g: only %d samples", acc, out->n);
        return -1;
    }
    out->tau_mean = sum / out->n;
    out->tau_true = sum_true / out->n;
    return 0;
}

/* 9.1, 9.2, 9.3 in order: the corrected drive table and the friction law measured. */
static int measure_friction(const ExperSetup *s, DriveParamSet *dp, double *f, FrictionFit *F,
                            double *tau_g, char *why, size_t nwhy)
{
    ExperFriction w1, w2;
    if (exper_calibrated(s, dp, f, why, nwhy) != 0 ||
        exper_coulomb_fit(s, dp, &F->tau_c, tau_g, why, nwhy) != 0 ||
        exper_friction_at(s, dp, EXPER_OMEGA1, &w1, why, nwhy) != 0 ||
        exper_friction_at(s, dp, EXPER_OMEGA2, &w2, why, nwhy) != 0)
        return -1;
    F->w1 = EXPER_OMEGA1;
    F->sp1 = w1.friction - F->tau_c;
    F->w2 = EXPER_OMEGA2;
    F->sp2 = w2.friction - F->tau_c;
    return 0;
}

static int inertia_from(const ExperSetup *s, const DriveParamSet *dp, const FrictionFit *F,
                        double tau_g, AccRun *a1, AccRun *a2, double *J, char *why, size_t nwhy)
{
    if (acc_run(s, dp, EXPER_ACC1, EXPER_OMEGA1, F, tau_g, a1, why, nwhy) != 0 ||
        acc_run(s, dp, EXPER_ACC2, EXPER_OMEGA2, F, tau_g, a2, why, nwhy) != 0)
        return -1;
    *J = (a1->say + a2->say) / (a1->saa + a2->saa);
    return 0;
}

int exper_acceleration(const ExperSetup *s, ExperResult *r)
{
    DriveParamSet dp;
    FrictionFit F;
    AccRun a1, a2;
    double f, tau_g, J;
    if (measure_friction(s, &dp, &f, &F, &tau_g, r->why, sizeof r->why) != 0 ||
        inertia_from(s, &dp, &F, tau_g, &a1, &a2, &J, r->why, sizeof r->why) != 0)
        return -1;
    exper_put(r, "inertia", J, truth_inertia(&s->pp.robot));
    exper_put(r, "torque_acc1", a1.tau_mean, a1.tau_true);
    exper_put(r, "torque_acc2", a2.tau_mean, a2.tau_true);
    /* eq. 50 with the engineer's model of the inertia (the controller's set), as the thesis
     * compared theory and measurement (10.4.1). */
    double Jm = truth_inertia(&s->ctrl);
    exper_fig(r, "torque_acc1_eq50", -tau_g - F.tau_c - F.sp1 - Jm * EXPER_ACC1);
    exper_fig(r, "torque_acc2_eq50", -tau_g - F.tau_c - F.sp2 - Jm * EXPER_ACC2);
    exper_fig(r, "torque_constant_factor", f);
    return 0;
}

/* A move of axis 1 with a model's torque as torque_load: reference in motor rad from the
 * start, the model's parameter set (NULL: no feed-forward), the start angle s0 (motor rad). */
typedef struct SineMove {
    double dir, amax, vmax, dist, Ta, t2, s0;  /* sine-shaped acceleration, cruise, mirror */
    const RobotParameter *model;
} SineMove;

static void sine_init(SineMove *m, double dir, double amax, double vmax, double dist, double s0,
                      const RobotParameter *model)
{
    m->dir = dir, m->amax = amax, m->vmax = vmax, m->dist = dist, m->s0 = s0, m->model = model;
    m->Ta = PI * vmax / (2.0 * amax);               /* int_0^Ta amax sin(pi t/Ta) = vmax */
    m->t2 = m->Ta + (dist - vmax * m->Ta) / vmax;     /* each ramp covers vmax Ta / 2 */
}

/* Distance, speed, acceleration of the ramp-up at time u in [0, Ta]. */
static void sine_ramp(const SineMove *m, double u, double *s, double *v, double *a)
{
    double w = PI / m->Ta;
    *a = m->amax * sin(w * u);
    *v = m->amax / w * (1.0 - cos(w * u));
    *s = m->amax / w * (u - sin(w * u) / w);
}

static int sine_ref(void *ctx, double t, RigRef *ref)
{
    const SineMove *m = ctx;
    double s, v, a, half = 0.5 * m->vmax * m->Ta;
    if (t <= 0) {
        s = v = a = 0;
    } else if (t < m->Ta) {
        sine_ramp(m, t, &s, &v, &a);
    } else if (t < m->t2) {
        s = half + m->vmax * (t - m->Ta), v = m->vmax, a = 0;
    } else if (t < m->t2 + m->Ta) {
        sine_ramp(m, m->t2 + m->Ta - t, &s, &v, &a);
        s = m->dist - s, a = -a;
    } else {
        s = m->dist, v = a = 0;
    }
    ref->s = m->dir * s, ref->v = m->dir * v, ref->a = m->dir * a;
    ref->torque_load = m->model ? needed_torque(m->model, m->s0 + ref->s, ref->v, ref->a) : 0.0;
    return isfinite(ref->torque_load) ? 0 : -1;
}

/* Statistics of a run: peak and rms of the drive torque and of the plant's needed torque,
 * the rms of their difference, the largest lag error. */
typedef struct MoveStats {
    double peak, rms, peak_true, rms_true, rms_err, lag_max;
} MoveStats;

static void move_stats(const ExperRig *g, const RobotParameter *plant, MoveStats *m)
{
    double ss = 0, st = 0, se = 0;
    int n = 0;
    memset(m, 0, sizeof *m);
    for (int i = 0; i < g->nrec; i++) {
        const RigSample *x = &g->rec[i];
        double need = needed_torque(plant, g->s0 + x->ref.s, x->ref.v, x->ref.a);
        m->peak = fmax(m->peak, fabs(x->torque_act));
        m->peak_true = fmax(m->peak_true, fabs(need));
        m->lag_max = fmax(m->lag_max, fabs(x->lag_error));
        ss += x->torque_act * x->torque_act;
        st += need * need;
        se += (x->torque_act - need) * (x->torque_act - need);
        n++;
    }
    m->rms = sqrt(ss / n), m->rms_true = sqrt(st / n), m->rms_err = sqrt(se / n);
}

static int run_move(const ExperSetup *s, const DriveParamSet *dp, RigRefFn fn, void *ctx,
                    double s_start, double t_end, MoveStats *ms, char *why, size_t nwhy)
{
    ExperRig g;
    int rc = rig_start(&g, dp, &s->pp, s_start / s->ctrl.GearRatio, DRIVE_MODE_POSITION, 0.0,
                       why, nwhy);
    if (rc == 0)
        rc = rig_run(&g, fn, ctx, t_end, why, nwhy);
    if (rc == 0)
        move_stats(&g, &s->pp.robot, ms);
    rig_free(&g);
    return rc;
}

/* 9.4.2: the thesis' two moves of 13.2 motor rad, with the engineer's one-axis model as
 * torque_load. The thesis' accelerations (23100 and 19800 rad/s^2) were for an upper arm
 * alone; the whole robot with the other arms clamped has about twice the inertia (5.2e-4
 * against 2.4e-4 kg m^2), so they are scaled by 0.45 to stay inside the 8 N m limit. */
int exper_varying_acceleration(const ExperSetup *s, ExperResult *r)
{
    DriveParamSet dp;
    double f;
    if (exper_calibrated(s, &dp, &f, r->why, sizeof r->why) != 0)
        return -1;
    SineMove m1, m2;
    MoveStats a, b;
    sine_init(&m1, +1.0, 0.45 * 23100.0, 200.0, 13.2, -6.6, &s->ctrl);
    sine_init(&m2, -1.0, 0.45 * 19800.0, 132.0, 13.2, +6.6, &s->ctrl);
    if (run_move(s, &dp, sine_ref, &m1, m1.s0, m1.t2 + m1.Ta + 0.02, &a, r->why, sizeof r->why) ||
        run_move(s, &dp, sine_ref, &m2, m2.s0, m2.t2 + m2.Ta + 0.02, &b, r->why, sizeof r->why))
        return -1;
    exper_put(r, "torque_peak1", a.peak, a.peak_true);
    exper_put(r, "torque_rms1", a.rms, a.rms_true);
    exper_put(r, "torque_peak2", b.peak, b.peak_true);
    exper_put(r, "torque_rms2", b.rms, b.rms_true);
    exper_fig(r, "torque_rms_error1", a.rms_err);
    exper_fig(r, "torque_rms_error2", b.rms_err);
    exper_fig(r, "lag_max1", a.lag_max);
    exper_fig(r, "lag_max2", b.lag_max);
    exper_fig(r, "torque_constant_factor", f);
    return 0;
}

/* Axis 1 of the 80 m/s^2 move of MODEL.md (home -> (-0.1, -0.75, 0.3), thesis 9.6.1) in joint
 * space, the others clamped at home; torque_load the exact model (dyn_inverse_dynamics with
 * friction, motor side) of the engineer's parameter set, or none. */
typedef struct JointMove {
    PathSegment seg;
    const RobotParameter *P;
    int ff;
} JointMove;

static int joint_ref(void *ctx, double t, RigRef *ref)
{
    const JointMove *m = ctx;
    PathSample ps;
    double th[3], dth[3], ddth[3], r = m->P->GearRatio;
    if (path_eval(&m->seg, t, &ps) != PATH_OK ||
        kin_joint_acceleration(m->P, ps.p, ps.v, ps.a, th, dth, ddth, NULL) != KIN_OK)
        return -1;
    ref->s = r * th[0], ref->v = r * dth[0], ref->a = r * ddth[0];
    ref->torque_load = m->ff ? needed_torque(m->P, ref->s, ref->v, ref->a) : 0.0;
    return isfinite(ref->torque_load) ? 0 : -1;
}

int exper_feedforward(const ExperSetup *s, ExperResult *r)
{
    static const double zero[3] = {0, 0, 0}, target[3] = {-0.1, -0.75, 0.3};
    double home[3];
    JointMove m = {.P = &s->ctrl, .ff = 1};
    m.seg.kind = PATH_KIND_PTP;
    if (kin_forward(&s->ctrl, zero, home, NULL) != KIN_OK ||
        path_ptp_init(&m.seg.u.ptp, home, target, 80.0) != PATH_OK) {
        snprintf(r->why, sizeof r->why, "feedforward: the 80 m/s^2 move cannot be planned");
        return -1;
    }
    /* The torque constant as the engineer has it after 9.1 (the factor is 1 unless the
     * plant's motors differ). */
    DriveParamSet dp;
    double f;
    if (exper_calibrated(s, &dp, &f, r->why, sizeof r->why) != 0)
        return -1;
    double t_end = m.seg.u.ptp.tf + 0.05;
    MoveStats with, without;
    if (run_move(s, &dp, joint_ref, &m, 0.0, t_end, &with, r->why, sizeof r->why) != 0)
        return -1;
    m.ff = 0;
    if (run_move(s, &dp, joint_ref, &m, 0.0, t_end, &without, r->why, sizeof r->why) != 0)
        return -1;
    exper_put(r, "torque_peak", with.peak, with.peak_true);
    exper_put(r, "torque_rms", with.rms, with.rms_true);
    exper_fig(r, "torque_rms_error", with.rms_err);
    exper_fig(r, "lag_max_ff", with.lag_max);
    exper_fig(r, "lag_max_no_ff", without.lag_max);
    exper_fig(r, "lag_ratio", without.lag_max / with.lag_max);
    exper_fig(r, "move_time", m.seg.u.ptp.tf);
    return 0;
}

/* 9.5: the 0.0009 rad step of the set position, no feed-forward (as 10.5 shows it): rise
 * time (10-90 %), overshoot, settling time into +-1.5 resolver counts, from the drive's s_act
 * ("measured") and from the plant's true motor angle ("true") of the same run. */
static int step_ref(void *ctx, double t, RigRef *ref)
{
    (void)ctx;
    memset(ref, 0, sizeof *ref);
    ref->s = t > 0 ? 0.0009 : 0.0;
    return 0;
}

static void step_figures(const ExperRig *g, int use_true, double *rise, double *over,
                         double *settle, double *final)
{
    const double step = 0.0009, band = 1.5 * 6.283185307179586 / 65536.0;
    int n = g->nrec;
    double y0 = use_true ? g->rec[0].theta_m_true : g->rec[0].s_act, fin = 0, peak = -1e9;
    for (int i = n - 25; i < n; i++) /* the last 10 ms */
        fin += (use_true ? g->rec[i].theta_m_true : g->rec[i].s_act) - y0;
    fin /= 25;
    double t10 = NAN, t90 = NAN, ts = 0;
    for (int i = 1; i < n; i++) {
        double y = (use_true ? g->rec[i].theta_m_true : g->rec[i].s_act) - y0;
        if (isnan(t10) && y >= 0.1 * step)
            t10 = g->rec[i].t;
        if (isnan(t90) && y >= 0.9 * step)
            t90 = g->rec[i].t;
        peak = fmax(peak, y);
        if (fabs(y - fin) > band)
            ts = g->rec[i].t;
    }
    *rise = t90 - t10;
    *over = (peak - fin) / step;
    *settle = ts;
    *final = fin;
}

int exper_step(const ExperSetup *s, ExperResult *r)
{
    DriveParamSet dp;
    double f;
    ExperRig g;
    if (exper_calibrated(s, &dp, &f, r->why, sizeof r->why) != 0)
        return -1;
    int rc = rig_start(&g, &dp, &s->pp, 0.0, DRIVE_MODE_POSITION, 0.0, r->why, sizeof r->why);
    if (rc == 0)
        rc = rig_run(&g, step_ref, NULL, 0.1, r->why, sizeof r->why);
    if (rc == 0) {
        double m[4], t[4];
        step_figures(&g, 0, &m[0], &m[1], &m[2], &m[3]);
        step_figures(&g, 1, &t[0], &t[1], &t[2], &t[3]);
        exper_put(r, "rise_time", m[0], t[0]);
        exper_put(r, "overshoot", m[1], t[1]);
        exper_put(r, "settling_time", m[2], t[2]);
        exper_put(r, "final", m[3], t[3]);
    }
    rig_free(&g);
    return rc;
}

/* The inertia at theta = 0 from an oscillation s = A sin(w t) about it (identify): over whole
 * periods the acceleration (-A w^2 sin) is orthogonal to everything even in the speed
 * (centrifugal, ~cos^2) and odd in it (friction, sign cos), and gravity's variation over +-A is
 * linear in s, i.e. in a/w^2 (negligible: dg/ds / w^2 ~ 1e-7 kg m^2). So J = sum a tau / sum
 * a^2 over whole periods, without the friction law -- what eq. 50 cannot separate. */
typedef struct Oscillation {
    double A, w, j_ff;
} Oscillation;

static int osc_ref(void *ctx, double t, RigRef *ref)
{
    const Oscillation *o = ctx;
    ref->s = o->A * sin(o->w * t);
    ref->v = o->A * o->w * cos(o->w * t);
    ref->a = -o->A * o->w * o->w * sin(o->w * t);
    ref->torque_load = o->j_ff * ref->a;
    return 0;
}

static int inertia_oscillation(const ExperSetup *s, const DriveParamSet *dp, double *J,
                               char *why, size_t nwhy)
{
    /* 0.5 motor rad at 20 Hz: 7900 rad/s^2 and 63 rad/s peak (4 N m, inside the limit;
     * 0.023 rad at the arm, where M11 is M11(0)); 10 periods after 2 to settle. */
    Oscillation o = {0.5, 2 * PI * 20.0, truth_inertia(&s->ctrl)};
    ExperRig g;
    double periods = 12, T = 1.0 / 20.0;
    int rc = rig_start(&g, dp, &s->pp, 0.0, DRIVE_MODE_POSITION, 0.0, why, nwhy);
    if (rc == 0)
        rc = rig_run(&g, osc_ref, &o, periods * T, why, nwhy);
    if (rc == 0) {
        double saa = 0, sat = 0;
        for (int i = 0; i < g.nrec; i++) {
            const RigSample *x = &g.rec[i];
            if (x->t < 2 * T || x->t >= periods * T - 1e-9)
                continue;
            saa += x->ref.a * x->ref.a;
            sat += x->ref.a * x->torque_act;
        }
        *J = sat / saa;
    }
    rig_free(&g);
    return rc;
}

/* Least squares of the friction law through the passes at several speeds: unknowns tau_c,
 * tau_sp1, tau_sp2 (breakpoints omega1, omega2 of the thesis), regressors the hat functions
 * of the piecewise-linear law. */
static void fit_law(const ExperFriction *x, int n, FrictionFit *F)
{
    double A[3][4] = {{0}};
    F->w1 = EXPER_OMEGA1, F->w2 = EXPER_OMEGA2;
    for (int i = 0; i < n; i++) {
        double w = x[i].omega, phi[3] = {1.0, 0.0, 0.0};
        if (w <= F->w1)
            phi[1] = w / F->w1;
        else
            phi[1] = (F->w2 - w) / (F->w2 - F->w1), phi[2] = (w - F->w1) / (F->w2 - F->w1);
        for (int j = 0; j < 3; j++) {
            for (int k = 0; k < 3; k++)
                A[j][k] += phi[j] * phi[k];
            A[j][3] += phi[j] * x[i].friction;
        }
    }
    for (int c = 0; c < 3; c++) /* Gauss-Jordan on the 3x3 normal equations */
        for (int rr = 0; rr < 3; rr++)
            if (rr != c) {
                double q = A[rr][c] / A[c][c];
                for (int k = 0; k < 4; k++)
                    A[rr][k] -= q * A[c][k];
            }
    F->tau_c = A[0][3] / A[0][0];
    F->sp1 = A[1][3] / A[1][1];
    F->sp2 = A[2][3] / A[2][2];
}

int exper_identify(const ExperSetup *s, ExperResult *r)
{
    static const double speeds[] = {4, 6, 8, 10, 12, 15, 50, 100, 150, 200, 300, 400};
    enum { NS = sizeof speeds / sizeof speeds[0] };
    DriveParamSet dp;
    ExperFriction x[NS];
    FrictionFit F;
    AccRun a1, a2;
    double f, J;
    if (exper_calibrated(s, &dp, &f, r->why, sizeof r->why) != 0)
        return -1;
    for (int i = 0; i < NS; i++)
        if (exper_friction_at(s, &dp, speeds[i], &x[i], r->why, sizeof r->why) != 0)
            return -1;
    fit_law(x, NS, &F);
    double tau_g = 0; /* the slow passes through theta = 0: no centrifugal torque */
    for (int i = 0; i < 6; i++)
        tau_g += x[i].gravity / 6;
    if (inertia_from(s, &dp, &F, tau_g, &a1, &a2, &J, r->why, sizeof r->why) != 0)
        return -1;
    const RobotParameter *P = &s->pp.robot;
    exper_put(r, "torque_constant_factor", f, s->pp.torque_constant[0] / s->dp.axis[0].torque_constant);
    exper_put(r, "FrictionCoulomb", F.tau_c, P->FrictionCoulomb);
    exper_put(r, "FrictionTorque1", F.sp1, dyn_friction(P, EXPER_OMEGA1) - P->FrictionCoulomb);
    exper_put(r, "FrictionTorque2", F.sp2, dyn_friction(P, EXPER_OMEGA2) - P->FrictionCoulomb);
    exper_put(r, "tau_g", tau_g, -truth_holding_torque(P));
    double Jo;
    if (inertia_oscillation(s, &dp, &Jo, r->why, sizeof r->why) != 0)
        return -1;
    exper_put(r, "inertia", Jo, truth_inertia(P));
    exper_fig(r, "inertia_eq50", J);
    exper_fig(r, "FrictionSpeed1", F.w1);
    exper_fig(r, "FrictionSpeed2", F.w2);
    return 0;
}
