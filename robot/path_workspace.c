/* path_workspace.c -- STATE_CHECK_WORKSPACE over a whole path (see the header): end
 * points of a point-to-point move against the cylinder, every sampled point against the
 * arm limits (a fast test, kin_inverse where it cannot decide), a bounded work per call. */
#include <math.h>
#include <string.h>
#include "robot/path_workspace.h"

#define WS_TWO_PI_3 2.0943951023931954923 /* 2 pi / 3: arm i at i * 120 deg (kinematics.c) */
#define WS_PI 3.14159265358979323846
/* Margin of the fast test on g = cos(theta - mid) - cos(half width): a point counts as
 * inside without kin_inverse only when g > 1e-9, i.e. theta at least ~1e-9 rad inside a
 * limit; both angle computations agree to ~1e-15 rad where the fast test is used. */
#define WS_LIMIT_MARGIN 1e-9
/* The fast test needs cos s = sqrt(1 - (K/rho)^2) (how far from the edge of the reach) and
 * |dy| / rho (which elbow branch kin_inverse picks: cos q1 - cos q2 = 2 dy cos s / rho) both
 * at least this: then its angle has no cancellation and the branch is that of kin_inverse. */
#define WS_BRANCH_MIN 1e-3

const char *path_ws_status_str(PathWsStatus s)
{
    switch (s) {
    case PATH_WS_OK: return "ok";
    case PATH_WS_PENDING: return "pending";
    case PATH_WS_FAILED: return "a point of the path is not reachable";
    case PATH_WS_BAD_INPUT: return "bad input";
    }
    return "unknown status";
}

KinStatus path_ws_point(const RobotParameter *P, const double p[3], int cylinder, int *arm)
{
    double theta[3];
    KinInfo info = {0};
    KinStatus st;

    *arm = 0;
    if (cylinder && (st = kin_workspace_check(P, p)) != KIN_OK)
        return st;
    st = kin_inverse(P, p, theta, &info);
    if (st != KIN_OK)
        *arm = info.arm;
    return st;
}

void path_ws_fast_init(PathWsFast *f, const RobotParameter *P)
{
    memset(f, 0, sizeof(*f));
    f->P = P;
    for (int i = 0; i < 3; i++) {   /* the expressions of kin_to_arm: the same rotation */
        double a = i * WS_TWO_PI_3;
        f->c[i] = cos(a);
        f->s[i] = sin(a);
    }
    f->L = sqrt(P->l4 * P->l4 + P->l4r * P->l4r);
    f->cphi = P->l4 / f->L;       /* phi = atan2(l4r, l4) */
    f->sphi = P->l4r / f->L;
    double mid = 0.5 * (P->ThetaMin + P->ThetaMax), half = 0.5 * (P->ThetaMax - P->ThetaMin);
    f->cmid = cos(mid);
    f->smid = sin(mid);
    f->cwid = cos(half);
    /* theta in (-pi, pi] (kin_inverse) against [ThetaMin, ThetaMax] inside [-pi, pi]: the
     * circular test |theta - mid| <= half is the same interval */
    f->usable = f->L > 0.0 && isfinite(f->L) && isfinite(f->cmid) && isfinite(f->cwid) &&
                P->ThetaMin >= -WS_PI && P->ThetaMax <= WS_PI && P->ThetaMin < P->ThetaMax;
}

/* Arm i's angle at p (base frame) as a unit vector (*ct, *st) = (cos, sin) theta: 1, or 0
 * when kin_inverse must decide. inverse_arm of kinematics.c without atan2 / asin: the elbow
 * angle q solves dy sin q - dz cos q = K, so with s = asin(K / rho), delta = atan2(dz, dy) and
 * sigma the branch (+1: q = delta + s, -1: q = delta + pi - s; kin_inverse takes the larger
 * cos q, i.e. sigma = sign(dy)): cos q = (sigma dy cos s - dz sin s) / rho,
 * sin q = (sigma dz cos s + dy sin s) / rho, and theta = q - phi. */
static int arm_unit(const PathWsFast *f, int i, const double p[3], double *ct, double *st)
{
    const RobotParameter *P = f->P;
    double dx = p[0] * f->c[i] - p[2] * f->s[i];
    double dy = p[1];
    double dz = p[0] * f->s[i] + p[2] * f->c[i] + P->lmitt - P->RAD;
    double L = f->L;
    double K = (P->l3 * P->l3 - dx * dx - dy * dy - dz * dz - L * L) / (2.0 * L);
    double rho = sqrt(dy * dy + dz * dz);
    if (!isfinite(K) || !isfinite(rho) || !(rho > 0.0) || !(fabs(K) < rho))
        return 0;
    double sk = K / rho, cs2 = 1.0 - sk * sk;
    if (!(cs2 > WS_BRANCH_MIN * WS_BRANCH_MIN) || !(fabs(dy) > WS_BRANCH_MIN * rho))
        return 0;
    double cs = sqrt(cs2), sg = dy > 0.0 ? 1.0 : -1.0;
    double cq = (sg * dy * cs - dz * sk) / rho, sq = (sg * dz * cs + dy * sk) / rho;
    *ct = cq * f->cphi + sq * f->sphi;
    *st = sq * f->cphi - cq * f->sphi;
    return 1;
}

/* Arm i at p clearly reachable within the limits: 1, with (cos, sin) of its angle; 0 when
 * kin_inverse must decide. */
static int arm_inside(const PathWsFast *f, int i, const double p[3], double *ct, double *st)
{
    return arm_unit(f, i, p, ct, st) && *ct * f->cmid + *st * f->smid - f->cwid > WS_LIMIT_MARGIN;
}

KinStatus path_ws_point_fast_cs(PathWsFast *f, const double p[3], int cylinder, int *arm,
                               int *ik, double c[3], double s[3])
{
    KinStatus st;
    *arm = 0;
    if (ik)
        *ik = 0;
    if (cylinder && (st = kin_workspace_check(f->P, p)) != KIN_OK)
        return st;
    if (f->usable && arm_inside(f, 0, p, &c[0], &s[0]) && arm_inside(f, 1, p, &c[1], &s[1]) &&
        arm_inside(f, 2, p, &c[2], &s[2]))
        return KIN_OK;
    if (ik)
        *ik = 1;
    f->ik_points++;
    double th[3];   /* path_ws_point without the cylinder (it passed already) */
    KinInfo info = {0};
    st = kin_inverse(f->P, p, th, &info);
    if (st != KIN_OK) {
        *arm = info.arm;
        return st;
    }
    for (int i = 0; i < 3; i++) {
        c[i] = cos(th[i]);
        s[i] = sin(th[i]);
    }
    return KIN_OK;
}

KinStatus path_ws_point_fast(PathWsFast *f, const double p[3], int cylinder, int *arm, int *ik)
{
    double c[3], s[3];
    return path_ws_point_fast_cs(f, p, cylinder, arm, ik, c, s);
}

double path_ws_excess(const RobotParameter *P, const double p[3])
{
    double r = sqrt(p[0] * p[0] + p[2] * p[2]);
    double e = r > P->WorkspaceRadius ? r - P->WorkspaceRadius : 0.0;
    if (p[1] > P->WorkspaceYMax)
        e += p[1] - P->WorkspaceYMax;
    if (p[1] < P->WorkspaceYMin)
        e += P->WorkspaceYMin - p[1];
    return e;
}

KinStatus path_ws_arm_cs(PathWsFast *f, const double p[3], double c[3], double s[3], int *ik)
{
    double th[3];
    int i;
    if (ik)
        *ik = 0;
    for (i = 0; f->usable && i < 3 && arm_unit(f, i, p, &c[i], &s[i]); i++)
        ;
    if (i == 3)
        return KIN_OK;
    if (ik)
        *ik = 1;
    KinStatus st = kin_inverse_raw(f->P, p, th, NULL);
    for (i = 0; st == KIN_OK && i < 3; i++) {
        c[i] = cos(th[i]);
        s[i] = sin(th[i]);
    }
    return st;
}

KinStatus path_ws_arm_rates(const RobotParameter *P, const double c[3], const double s[3],
                            const double p[3], const double v[3], double dtheta[3])
{
    for (int i = 0; i < 3; i++) {
        double pa[3], va[3];
        kin_to_arm(i, p, pa);
        kin_to_arm(i, v, va);
        /* d = p - C_i (arm frame, C_i the virtual elbow), dC_i/dtheta; the closure's rate
         * d . (v - dC w) = 0 gives w = d . v / d . dC */
        double d1 = pa[1] + P->l4 * s[i] + P->l4r * c[i];
        double d2 = pa[2] - (P->RAD + P->l4 * c[i] - P->l4r * s[i] - P->lmitt);
        double den = d1 * (-P->l4 * c[i] + P->l4r * s[i]) + d2 * (-P->l4 * s[i] - P->l4r * c[i]);
        double num = pa[0] * va[0] + d1 * va[1] + d2 * va[2];
        if (!(fabs(den) > 1e-9 * P->l3 * P->l4))   /* the arm's row vanishes: singular */
            return KIN_SINGULAR;
        dtheta[i] = num / den;
        if (!isfinite(dtheta[i]))
            return KIN_BAD_INPUT;
    }
    return KIN_OK;
}

KinStatus path_ws_stop_end(const RobotParameter *P, const double c[3], const double s[3],
                           const double dtheta[3], double stop_decel, double dt,
                           double p_end[3])
{
    double w = 0.0, ce[3], se[3];
    if (!(stop_decel > 0.0) || !(dt > 0.0))
        return KIN_BAD_INPUT;
    for (int i = 0; i < 3; i++)
        if (fabs(dtheta[i]) > w)
            w = fabs(dtheta[i]);
    /* sync_stop_plan: T_s = max |v_i| / a_q (motor side), whole bus cycles, rounded up */
    double n = ceil(w * P->GearRatio / stop_decel / dt - 1e-9);
    if (!(n < 1e7))
        return KIN_BAD_INPUT;
    double t_s = (n > 0.0 ? n : 0.0) * dt;
    for (int i = 0; i < 3; i++) {   /* theta + dtheta T_s / 2 by the angle sum */
        double h = dtheta[i] * t_s * 0.5, ch = cos(h), sh = sin(h);
        ce[i] = c[i] * ch - s[i] * sh;
        se[i] = s[i] * ch + c[i] * sh;
    }
    return kin_forward_cs(P, ce, se, p_end, NULL);
}

PathWsStatus path_ws_begin(PathWsCheck *c, const RobotParameter *P, const PathSegment *seg,
                           double dt)
{
    return path_ws_begin_stop(c, P, seg, dt, 0.0);
}

PathWsStatus path_ws_begin_stop(PathWsCheck *c, const RobotParameter *P, const PathSegment *seg,
                                double dt, double stop_decel)
{
    PathSampler smp;
    PathSample s0;

    if (!c || !P || !seg || !(stop_decel >= 0.0) || !isfinite(stop_decel) ||
        path_sampler_init(&smp, seg, dt) != PATH_OK)
        return PATH_WS_BAD_INPUT;
    memset(c, 0, sizeof(*c));
    c->P = P;
    path_ws_fast_init(&c->fast, P);
    c->smp = smp;
    c->stage = seg->kind == PATH_KIND_PTP ? 0 : 2;
    c->stop_decel = stop_decel;
    c->dt = dt;
    c->status = PATH_WS_PENDING;
    /* the set speed before the first sample: at rest at the path's start (its sample at t = 0) */
    if (stop_decel > 0.0 && path_eval(seg, 0.0, &s0) == PATH_OK &&
        path_ws_arm_cs(&c->fast, s0.p, c->c_prev, c->s_prev, NULL) != KIN_OK)
        return PATH_WS_PENDING;   /* the start fails the point test itself */
    return PATH_WS_PENDING;
}

static void fail(PathWsCheck *c, PathWsWhere where, double t, const double p[3], KinStatus st,
                 int arm);

/* Checks one point; on failure fills c->fail and ends the check. Returns 0 or -1; *units
 * grows by the point's cost (1, or PATH_WS_IK_UNITS when it needed kin_inverse). cs, sn: cos
 * and sin of its arm angles when it passed. */
static int check(PathWsCheck *c, PathWsWhere where, double t, const double p[3], int cylinder,
                 long long *units, double cs[3], double sn[3])
{
    int arm, ik;
    KinStatus st = path_ws_point_fast_cs(&c->fast, p, cylinder, &arm, &ik, cs, sn);

    c->checked++;
    *units += ik ? PATH_WS_IK_UNITS : 1;
    if (st == KIN_OK)
        return 0;
    fail(c, where, t, p, st, arm);
    return -1;
}

/* The arm angle's step from (cp, sp) to (c, s): asin of its sine by the series while it is
 * small (|x| < 0.02 rad: the first omitted term 5 x^7 / 112 < 6e-14 rad; a cycle of
 * MotorSpeedMax is 0.011 rad of arm), else atan2. */
static double angle_step(double c, double s, double cp, double sp)
{
    double x = s * cp - c * sp, y = c * cp + s * sp;
    if (fabs(x) < 0.02 && y > 0.0)
        return x * (1.0 + x * x * (1.0 / 6.0 + x * x * (3.0 / 40.0)));
    return atan2(x, y);
}

/* The safe stop from sample s with arm angles (cs, sn) (its speed: the angles' step from the
 * previous sample over the cycle, as the bus master measures it) ends inside the cylinder: 0,
 * else -1 (c->fail). */
static int check_stop(PathWsCheck *c, const PathSample *s, const double cs[3],
                      const double sn[3], long long *units)
{
    double w[3], pe[3];
    *units += PATH_WS_STOP_UNITS;
    for (int i = 0; i < 3; i++)
        w[i] = angle_step(cs[i], sn[i], c->c_prev[i], c->s_prev[i]) / c->dt;
    KinStatus st = path_ws_stop_end(c->P, cs, sn, w, c->stop_decel, c->dt, pe);
    if (st == KIN_OK && (st = kin_workspace_check(c->P, pe)) == KIN_OK) {
        memcpy(c->c_prev, cs, sizeof c->c_prev);
        memcpy(c->s_prev, sn, sizeof c->s_prev);
        return 0;
    }
    fail(c, PATH_WS_STOP, s->t, s->p, st, 0);
    if (st == KIN_OUTSIDE_WORKSPACE) {
        memcpy(c->fail.p_stop, pe, sizeof pe);
        c->fail.excess = path_ws_excess(c->P, pe);
    }
    return -1;
}

static void fail(PathWsCheck *c, PathWsWhere where, double t, const double p[3], KinStatus st,
                 int arm)
{
    c->fail.where = where;
    c->fail.reason = st;
    c->fail.arm = arm;
    c->fail.t = t;
    memcpy(c->fail.p, p, sizeof(c->fail.p));
    c->status = PATH_WS_FAILED;
    c->stage = 3;
}

/* Start, end, then the samples; the cylinder test on samples only for paths that are not
 * straight lines (for a line, the end points decide it). */
PathWsStatus path_ws_run(PathWsCheck *c, long long budget)
{
    const PathPtp *ptp;
    PathSample s;
    double cs[3], sn[3];
    int line;
    long long units = 0;

    if (!c || !c->P || budget < 1)
        return PATH_WS_BAD_INPUT;
    ptp = &c->smp.seg.u.ptp;
    line = c->smp.seg.kind == PATH_KIND_PTP;
    while (c->stage < 3 && units < budget) {
        if (c->stage == 0) {
            if (check(c, PATH_WS_START, 0.0, ptp->p0, 1, &units, cs, sn) == 0)
                c->stage = 1;
        } else if (c->stage == 1) {
            if (check(c, PATH_WS_END, c->smp.t_end, ptp->p1, 1, &units, cs, sn) == 0)
                c->stage = 2;
        } else if (!path_sampler_next(&c->smp, &s)) {
            c->status = PATH_WS_OK;
            c->stage = 3;
        } else {
            if (check(c, PATH_WS_SAMPLE, s.t, s.p, !line, &units, cs, sn) == 0 &&
                c->stop_decel > 0.0)
                check_stop(c, &s, cs, sn, &units);
        }
    }
    return c->status;
}
