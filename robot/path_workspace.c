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

/* Arm i at p (base frame) clearly reachable within the limits: 1; 0 when kin_inverse must
 * decide. inverse_arm of kinematics.c without atan2 / asin: the elbow angle q solves
 * dy sin q - dz cos q = K, so with s = asin(K / rho), delta = atan2(dz, dy) and sigma the
 * branch (+1: q = delta + s, -1: q = delta + pi - s; kin_inverse takes the larger cos q,
 * i.e. sigma = sign(dy)): cos q = (sigma dy cos s - dz sin s) / rho,
 * sin q = (sigma dz cos s + dy sin s) / rho, and theta = q - phi. */
static int arm_inside(const PathWsFast *f, int i, const double p[3])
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
    double ct = cq * f->cphi + sq * f->sphi, st = sq * f->cphi - cq * f->sphi;
    return ct * f->cmid + st * f->smid - f->cwid > WS_LIMIT_MARGIN;
}

KinStatus path_ws_point_fast(PathWsFast *f, const double p[3], int cylinder, int *arm, int *ik)
{
    KinStatus st;
    *arm = 0;
    if (ik)
        *ik = 0;
    if (cylinder && (st = kin_workspace_check(f->P, p)) != KIN_OK)
        return st;
    if (f->usable && arm_inside(f, 0, p) && arm_inside(f, 1, p) && arm_inside(f, 2, p))
        return KIN_OK;
    if (ik)
        *ik = 1;
    f->ik_points++;
    return path_ws_point(f->P, p, 0, arm);   /* the cylinder passed already */
}

PathWsStatus path_ws_begin(PathWsCheck *c, const RobotParameter *P, const PathSegment *seg,
                           double dt)
{
    PathSampler smp;

    if (!c || !P || !seg || path_sampler_init(&smp, seg, dt) != PATH_OK)
        return PATH_WS_BAD_INPUT;
    memset(c, 0, sizeof(*c));
    c->P = P;
    path_ws_fast_init(&c->fast, P);
    c->smp = smp;
    c->stage = seg->kind == PATH_KIND_PTP ? 0 : 2;
    c->status = PATH_WS_PENDING;
    return PATH_WS_PENDING;
}

/* Checks one point; on failure fills c->fail and ends the check. Returns 0 or -1; *units
 * grows by the point's cost (1, or PATH_WS_IK_UNITS when it needed kin_inverse). */
static int check(PathWsCheck *c, PathWsWhere where, double t, const double p[3], int cylinder,
                 long long *units)
{
    int arm, ik;
    KinStatus st = path_ws_point_fast(&c->fast, p, cylinder, &arm, &ik);

    c->checked++;
    *units += ik ? PATH_WS_IK_UNITS : 1;
    if (st == KIN_OK)
        return 0;
    c->fail.where = where;
    c->fail.reason = st;
    c->fail.arm = arm;
    c->fail.t = t;
    memcpy(c->fail.p, p, sizeof(c->fail.p));
    c->status = PATH_WS_FAILED;
    c->stage = 3;
    return -1;
}

/* Start, end, then the samples; the cylinder test on samples only for paths that are not
 * straight lines (for a line, the end points decide it). */
PathWsStatus path_ws_run(PathWsCheck *c, long long budget)
{
    const PathPtp *ptp;
    PathSample s;
    int line;
    long long units = 0;

    if (!c || !c->P || budget < 1)
        return PATH_WS_BAD_INPUT;
    ptp = &c->smp.seg.u.ptp;
    line = c->smp.seg.kind == PATH_KIND_PTP;
    while (c->stage < 3 && units < budget) {
        if (c->stage == 0) {
            if (check(c, PATH_WS_START, 0.0, ptp->p0, 1, &units) == 0)
                c->stage = 1;
        } else if (c->stage == 1) {
            if (check(c, PATH_WS_END, c->smp.t_end, ptp->p1, 1, &units) == 0)
                c->stage = 2;
        } else if (!path_sampler_next(&c->smp, &s)) {
            c->status = PATH_WS_OK;
            c->stage = 3;
        } else {
            check(c, PATH_WS_SAMPLE, s.t, s.p, !line, &units);
        }
    }
    return c->status;
}
