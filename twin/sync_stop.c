/* sync_stop.c -- the bus master's path-keeping safe stop (sync_stop.h): the history of the
 * frames class #1 handed over, the common time-scaled ramp planned from it at the first
 * service-mode bus cycle, and its samples in closed form. No heap, no loop over the ramp. */
#include "twin/sync_stop.h"

#include <math.h>
#include <string.h>

void sync_stop_reset(SyncStop *s)
{
    memset(s, 0, sizeof *s);
}

void sync_stop_observe(SyncStop *s, const double s_set[DRIVE_AXES], double bus_s)
{
    int fresh = !s->have_last;
    for (int i = 0; i < DRIVE_AXES && !fresh; i++)
        fresh = s_set[i] != s->s_last[i];
    s->bus_s = bus_s;
    s->planned = 0;
    if (!fresh) {
        if (s->age < UINT32_MAX)
            s->age++;
        return;
    }
    /* A speed only from two fresh frames one bus cycle apart: after a stale frame the
     * difference may span one path sample or two (a late cycle's output is taken or skipped). */
    if (s->have_last && s->age == 0) {
        for (int i = 0; i < DRIVE_AXES; i++)
            s->v_last[i] = (s_set[i] - s->s_last[i]) / bus_s;
        s->have_speed = 1;
    }
    memcpy(s->s_last, s_set, sizeof s->s_last);
    s->have_last = 1;
    s->age = 0;
}

int sync_stop_plan(SyncStop *s, const double a_q[DRIVE_AXES])
{
    double t_s = 0.0;
    s->planned = 0;
    if (!s->have_last || !s->have_speed || s->age >= SYNC_STOP_STALE_MAX || !(s->bus_s > 0))
        return -1;
    for (int i = 0; i < DRIVE_AXES; i++) {
        if (!isfinite(s->s_last[i]) || !isfinite(s->v_last[i]) || !(a_q[i] > 0) || !isfinite(a_q[i]))
            return -1;
        double t_i = fabs(s->v_last[i]) / a_q[i];
        if (t_i > t_s)
            t_s = t_i;
    }
    /* A whole number of bus cycles (rounded up: each deceleration |v_i| / T_s stays <= a_q,i),
     * so every axis' sampled set speed is exactly 0 from the same sample on. */
    double n = ceil(t_s / s->bus_s - 1e-9);
    if (!(n < 1e7)) /* 4000 s of ramp: a speed no drive has; the numbers are not a plan */
        return -1;
    memcpy(s->s0, s->s_last, sizeof s->s0);
    memcpy(s->v0, s->v_last, sizeof s->v0);
    s->n = (uint32_t)n;
    s->t_s = s->n * s->bus_s;
    s->j = s->age + 1; /* this bus cycle's sample: t from the frame s0 was taken in */
    s->planned = 1;
    return 0;
}

double sync_stop_position(const SyncStop *s, int i, uint32_t j)
{
    if (s->n == 0)
        return s->s0[i];
    if (j >= s->n)
        return s->s0[i] + s->v0[i] * s->t_s * 0.5;
    double t = j * s->bus_s;
    return s->s0[i] + s->v0[i] * (t - t * t / (2.0 * s->t_s));
}

int sync_stop_next(SyncStop *s, double s_set[DRIVE_AXES])
{
    for (int i = 0; i < DRIVE_AXES; i++)
        s_set[i] = sync_stop_position(s, i, s->j);
    int ended = s->j > s->n + SYNC_STOP_SETTLE;
    if (!ended)
        s->j++;
    return ended;
}
