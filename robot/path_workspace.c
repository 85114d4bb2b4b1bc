/* path_workspace.c -- STATE_CHECK_WORKSPACE over a whole path (see the header): end
 * points of a point-to-point move against the cylinder, every sampled point against the
 * arm limits, a bounded number of points per call. */
#include <string.h>
#include "robot/path_workspace.h"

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

PathWsStatus path_ws_begin(PathWsCheck *c, const RobotParameter *P, const PathSegment *seg,
                           double dt)
{
    PathSampler smp;

    if (!c || !P || !seg || path_sampler_init(&smp, seg, dt) != PATH_OK)
        return PATH_WS_BAD_INPUT;
    memset(c, 0, sizeof(*c));
    c->P = P;
    c->smp = smp;
    c->stage = seg->kind == PATH_KIND_PTP ? 0 : 2;
    c->status = PATH_WS_PENDING;
    return PATH_WS_PENDING;
}

/* Checks one point; on failure fills c->fail and ends the check. Returns 0 or -1. */
static int check(PathWsCheck *c, PathWsWhere where, double t, const double p[3], int cylinder)
{
    int arm;
    KinStatus st = path_ws_point(c->P, p, cylinder, &arm);

    c->checked++;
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

    if (!c || !c->P || budget < 1)
        return PATH_WS_BAD_INPUT;
    ptp = &c->smp.seg.u.ptp;
    line = c->smp.seg.kind == PATH_KIND_PTP;
    for (; c->stage < 3 && budget > 0; budget--) {
        if (c->stage == 0) {
            if (check(c, PATH_WS_START, 0.0, ptp->p0, 1) == 0)
                c->stage = 1;
        } else if (c->stage == 1) {
            if (check(c, PATH_WS_END, c->smp.t_end, ptp->p1, 1) == 0)
                c->stage = 2;
        } else if (!path_sampler_next(&c->smp, &s)) {
            c->status = PATH_WS_OK;
            c->stage = 3;
        } else {
            check(c, PATH_WS_SAMPLE, s.t, s.p, !line);
        }
    }
    return c->status;
}
