/* path_sampler.c -- steps a path at the cycle time: rows at t = 0, dt, 2dt, ... and a
 * last row exactly at the end time, as the 0.4 ms task class of the PLC consumes them. */
#include <stddef.h>
#include "robot/path_internal.h"

PathStatus path_sampler_init_span(PathSampler *s, const PathSegment *seg, double dt,
                                  double t_end)
{
    PathSample probe;
    PathStatus st;
    double tf, q, m;

    if (!s || !seg || (st = path_end_time(seg, &tf)) != PATH_OK)
        return PATH_BAD_INPUT;
    if (!isfinite(dt) || dt <= 0.0)
        return PATH_BAD_DT;
    if ((st = path_check_time(t_end)) != PATH_OK)
        return st;
    q = t_end / dt;
    if (!(q <= PATH_SAMPLER_MAX_STEPS))
        return PATH_TOO_MANY_STEPS;
    /* Rows k·dt for k < m, then t_end as row m. A grid time within MERGE·dt of t_end is
     * t_end itself (t_end/dt = 2.0000000000000004 gives rows 0, dt, t_end, not 4). */
    m = ceil(q - PATH_SAMPLER_MERGE);
    if (m < 0.0)
        m = 0.0;
    /* Both ends evaluate, so no row between them fails (a jog's |distance| only grows). */
    if ((st = path_eval(seg, 0.0, &probe)) != PATH_OK ||
        (st = path_eval(seg, t_end, &probe)) != PATH_OK)
        return st;
    s->seg = *seg;
    s->dt = dt;
    s->t_end = t_end;
    s->next = 0;
    s->last = (long long)m;
    return PATH_OK;
}

PathStatus path_sampler_init(PathSampler *s, const PathSegment *seg, double dt)
{
    double tf;
    if (!s || !seg || path_end_time(seg, &tf) != PATH_OK)
        return PATH_BAD_INPUT;
    return path_sampler_init_span(s, seg, dt, tf);
}

long long path_sampler_count(const PathSampler *s)
{
    return s ? s->last + 1 : 0;
}

int path_sampler_next(PathSampler *s, PathSample *out)
{
    double t;
    if (!s || !out || s->next > s->last)
        return 0;
    if (s->next == s->last) {
        t = s->t_end;
    } else {
        t = (double)s->next * s->dt;
        if (t > s->t_end) /* only for grids so fine that rounding reaches t_end */
            t = s->t_end;
    }
    if (path_eval(&s->seg, t, out) != PATH_OK)
        return 0;
    s->next++;
    return 1;
}
