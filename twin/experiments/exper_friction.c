/* exper_friction.c -- the static and friction experiments (thesis 9.1-9.3): the torque
 * constant by the balance of a known weight in torque mode, Coulomb friction and gravity from
 * slow moves up and down (eqs. 46-48), the speed-dependent losses at omega1 and omega2 (eq.
 * 49). Every torque is the drive's torque_act; the plant's file is read only for "true". */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "twin/experiments/exper_internal.h"
#include "robot/dynamics.h"

#define COUNT (6.283185307179586 / 65536.0) /* rad: a resolver count of the shipped table */

/* 9.1, one trial: axis 1 at home in torque mode with torque_load = c (drive units) and the
 * brake released: -1 when it moved up (negative), +1 down, 0 when it stayed (friction held
 * it). "Moved": more than 3 resolver counts within 100 ms of the brake opening -- an excess
 * torque d over the friction moves the axis d/(2J) t^2, so 3 counts in 100 ms resolve
 * d = 6 counts J / t^2 = 3.4e-5 N m. */
static int balance_trial(const ExperSetup *s, const PlantParams *pp, double c)
{
    const double home[4] = {0, 0, 0, 0};
    static Twin tw; /* large: not on the stack */
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus st[DRIVE_AXES];
    if (twin_init(&tw, &s->dp, pp, home, NULL) != 0)
        return 2;
    memset(cmd, 0, sizeof cmd);
    for (int n = 0; n < 4; n++)
        twin_bus_cycle(&tw, cmd, st);
    double s0 = st[0].s_act;
    cmd[0].control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE;
    cmd[0].mode = DRIVE_MODE_TORQUE;
    cmd[0].torque_load = c;
    int n_end = (int)ceil((s->dp.axis[0].brake_delay + 0.1) / 4e-4) + 3, dir = 0;
    for (int n = 0; n < n_end && dir == 0; n++) {
        twin_bus_cycle(&tw, cmd, st);
        double d = st[0].s_act - s0;
        if (fabs(d) > 3 * COUNT || (st[0].status & DRIVE_ST_FAULT))
            dir = d < 0 ? -1 : 1;
    }
    twin_free(&tw);
    return dir;
}

/* The edges of the band of torque_load commands that leave the axis at rest: c_up, below
 * which it moves up, and c_down, above which it moves down. Bisection from +-3 N m (the
 * drive clips at torque_max; either end moves the arm for any plausible factor). */
static int balance_band(const ExperSetup *s, const PlantParams *pp, double *c_up, double *c_down)
{
    for (int edge = 0; edge < 2; edge++) {
        double lo = -3.0, hi = 3.0;
        for (int k = 0; k < 24; k++) { /* 6 N m / 2^24: far below the trial's resolution */
            double mid = 0.5 * (lo + hi);
            int d = balance_trial(s, pp, mid);
            if (d == 2)
                return -1;
            if (edge == 0 ? d == -1 : d != 1)
                lo = mid;
            else
                hi = mid;
        }
        *(edge == 0 ? c_up : c_down) = 0.5 * (lo + hi);
    }
    return 0;
}

/* The controller's (the engineer's) model of the known weight's holding torque on axis 1 at
 * home: gravity is linear in the masses, so the difference with MassLoad + m is the weight's
 * share whatever the (unknown) payload already there. */
static double weight_torque(const RobotParameter *ctrl, double m)
{
    RobotParameter w = *ctrl;
    w.MassLoad += m;
    return truth_holding_torque(&w) - truth_holding_torque(ctrl);
}

int exper_kt_factor(const ExperSetup *s, double *f, double *hold, char *why, size_t nwhy)
{
    /* The thesis attached a 1 kg weight to the arm; here it is hung at the TCP. */
    const double m = 1.0;
    PlantParams loaded = s->pp;
    loaded.robot.MassLoad += m; /* the experimenter hangs the weight on: no truth is read */
    double u0, d0, u1, d1;
    if (balance_band(s, &s->pp, &u0, &d0) != 0 || balance_band(s, &loaded, &u1, &d1) != 0) {
        snprintf(why, nwhy, "torque-constant: the twin refused to start");
        return -1;
    }
    double mid0 = 0.5 * (u0 + d0), mid1 = 0.5 * (u1 + d1);
    if (!(fabs(mid1 - mid0) > 1e-6)) {
        snprintf(why, nwhy, "torque-constant: the weight did not shift the balance");
        return -1;
    }
    *f = weight_torque(&s->ctrl, m) / (mid1 - mid0);
    *hold = *f * mid0;
    return 0;
}

int exper_torque_constant(const ExperSetup *s, ExperResult *r)
{
    double f, hold;
    if (exper_kt_factor(s, &f, &hold, r->why, sizeof r->why) != 0)
        return -1;
    double kt_drive = s->dp.axis[0].torque_constant, kt_true = s->pp.torque_constant[0];
    exper_put(r, "torque_constant_factor", f, kt_true / kt_drive);
    exper_put(r, "torque_constant", f * kt_drive, kt_true);
    exper_put(r, "holding_torque", hold, truth_holding_torque(&s->pp.robot));
    return 0;
}

/* A constant-speed pass through theta = 0 at motor speed omega in direction dir (+1 down,
 * -1 up): the drive's mean torque while the actual position is within +-w of the zero
 * (motor rad), at least settle [s] after the acceleration acc ended. */
static int pass_torque(const ExperSetup *s, const DriveParamSet *dp, double dir, double omega,
                       double acc, double w, double settle, double s_w, double *tau, char *why,
                       size_t nwhy)
{
    double r = s->ctrl.GearRatio; /* the engineer's gear ratio, to place the pass */
    double d_acc = 0.5 * omega * omega / acc, margin = 0.2 + 0.002 * omega;
    double d_const = 2.0 * (settle * omega + w + margin);
    double s_start = s_w - dir * (d_acc + 0.5 * d_const); /* motor rad from theta = 0 */
    Trapezoid p;
    ExperRig g;
    trapezoid_init(&p, dir, acc, omega, d_const, truth_inertia(&s->ctrl));
    if (rig_start(&g, dp, &s->pp, s_start / r, DRIVE_MODE_POSITION, 0.0, why, nwhy) != 0 ||
        rig_run(&g, trapezoid_ref, &p, p.t3 + 0.01, why, nwhy) != 0) {
        rig_free(&g);
        return -1;
    }
    /* The window around s_w: s_act is relative to the start. */
    int n = rig_mean_torque_window(&g, &p, s_w - g.s0, w, settle, truth_inertia(&s->ctrl), tau);
    rig_free(&g);
    if (n < 10) {
        snprintf(why, nwhy, "only %d samples at constant speed %g rad/s", n, omega);
        return -1;
    }
    return 0;
}

int exper_friction_at(const ExperSetup *s, const DriveParamSet *dp, double omega,
                      ExperFriction *out, char *why, size_t nwhy)
{
    /* Slow passes (9.2) through theta = 0: a gentle start (1000 rad/s^2) and a +-0.5 motor
     * rad window (0.023 rad at the arm, where gravity is linear in theta and averages to its
     * value at 0). Fast passes (9.3): 8000 rad/s^2 (the torque stays well inside its limit:
     * a saturated start leaves a lag error that decays with 1/pos_kv = 14 ms, into the
     * window) and a +-1 rad window centred at 9 motor rad (theta = 0.41 rad), where the arm
     * has room to reach 400 rad/s and settle; up and down through the same window cancel
     * gravity and the centrifugal torque (even in the speed), so the window need not be at
     * 0. Settle: 20 ms after the ramp (10 ms left a payload plant's transient in the window),
     * 50 ms for the slow ones (the speed loop's integral). */
    int slow = omega <= 50;
    double acc = slow ? 1000.0 : 8000.0, w = slow ? 0.5 : 1.0, settle = slow ? 0.05 : 0.02;
    double s_w = slow ? 0.0 : 9.0;
    /* A fast pair scatters by about 0.01 N m (sd, measured at 400 rad/s over 12 pairs on
     * three plants): the window lasts 5 ms, a dozen samples, and the resolver's count phase
     * and the ramp's decaying transient do not average out. Four pairs with their windows
     * a fraction of a count apart in phase halve it. */
    double up = 0, down = 0;
    static const double shift[] = {-0.75, -0.25, 0.25, 0.75}; /* motor rad */
    int npairs = slow ? 1 : (int)(sizeof shift / sizeof shift[0]);
    for (int k = 0; k < npairs; k++) {
        double c = slow ? s_w : s_w + shift[k], u, d;
        if (pass_torque(s, dp, -1.0, omega, acc, w, settle, c, &u, why, nwhy) != 0 ||
            pass_torque(s, dp, +1.0, omega, acc, w, settle, c, &d, why, nwhy) != 0)
            return -1;
        up += u / npairs;
        down += d / npairs;
    }
    out->omega = omega;
    out->tau_up = up;
    out->tau_down = down;
    out->friction = 0.5 * (down - up); /* eq. 48 at this speed: what is odd in the speed */
    out->gravity = -0.5 * (down + up); /* tau_g: what is even (gravity, centrifugal) */
    return 0;
}

/* 9.1 first (the torque constant), then the drive table corrected by its factor. */
int exper_calibrated(const ExperSetup *s, DriveParamSet *dp, double *f, char *why, size_t nwhy)
{
    double hold;
    if (exper_kt_factor(s, f, &hold, why, nwhy) != 0)
        return -1;
    rig_drive_corrected(&s->dp, *f, dp);
    return 0;
}

int exper_coulomb_fit(const ExperSetup *s, const DriveParamSet *dp, double *tau_c,
                      double *tau_g, char *why, size_t nwhy)
{
    /* The speed-dependent part is linear below omega1 (MODEL.md's law, (0,0)-(omega1,
     * tau_sp1)): a least-squares line through six slow speeds, F = tau_c + k omega, takes
     * it away (eq. 48 alone at 5 rad/s would carry tau_sp1 * 5/200 = 2.3 % of tau_c) and
     * averages the passes' scatter (+-0.002 N m each: the speed loop's ripple over a window);
     * extrapolating from two speeds tripled it. */
    static const double speeds[] = {4, 6, 8, 10, 12, 15};
    enum { N = sizeof speeds / sizeof speeds[0] };
    double sx = 0, sy = 0, sxx = 0, sxy = 0, sg = 0;
    for (int i = 0; i < N; i++) {
        ExperFriction x;
        if (exper_friction_at(s, dp, speeds[i], &x, why, nwhy) != 0)
            return -1;
        sx += x.omega, sy += x.friction, sxx += x.omega * x.omega, sxy += x.omega * x.friction;
        sg += x.gravity;
    }
    double k = (N * sxy - sx * sy) / (N * sxx - sx * sx);
    *tau_c = (sy - k * sx) / N;
    *tau_g = sg / N;
    return 0;
}

int exper_coulomb(const ExperSetup *s, ExperResult *r)
{
    DriveParamSet dp;
    double f, tau_c, tau_g;
    if (exper_calibrated(s, &dp, &f, r->why, sizeof r->why) != 0 ||
        exper_coulomb_fit(s, &dp, &tau_c, &tau_g, r->why, sizeof r->why) != 0)
        return -1;
    exper_put(r, "FrictionCoulomb", tau_c, s->pp.robot.FrictionCoulomb);
    exper_put(r, "tau_g", tau_g, -truth_holding_torque(&s->pp.robot));
    exper_fig(r, "torque_constant_factor", f);
    return 0;
}

int exper_speed_friction(const ExperSetup *s, ExperResult *r)
{
    DriveParamSet dp;
    double f, tau_c, tau_g;
    ExperFriction w1, w2;
    if (exper_calibrated(s, &dp, &f, r->why, sizeof r->why) != 0 ||
        exper_coulomb_fit(s, &dp, &tau_c, &tau_g, r->why, sizeof r->why) != 0 ||
        exper_friction_at(s, &dp, EXPER_OMEGA1, &w1, r->why, sizeof r->why) != 0 ||
        exper_friction_at(s, &dp, EXPER_OMEGA2, &w2, r->why, sizeof r->why) != 0)
        return -1;
    const RobotParameter *P = &s->pp.robot;
    /* Up and down at each speed: (down - up)/2 = tau_c + tau_sp exactly, gravity and the
     * centrifugal torque (even in the speed) cancel. */
    exper_put(r, "tau_sp1", w1.friction - tau_c, dyn_friction(P, EXPER_OMEGA1) - P->FrictionCoulomb);
    exper_put(r, "tau_sp2", w2.friction - tau_c, dyn_friction(P, EXPER_OMEGA2) - P->FrictionCoulomb);
    /* The thesis' eq. 49, the upward pass alone with the slow passes' tau_g: it also holds
     * the centrifugal torque of the fast pass. */
    exper_fig(r, "tau_sp1_eq49", -w1.tau_up - tau_g - tau_c);
    exper_fig(r, "tau_sp2_eq49", -w2.tau_up - tau_g - tau_c);
    exper_fig(r, "FrictionCoulomb", tau_c);
    exper_fig(r, "torque_constant_factor", f);
    return 0;
}
