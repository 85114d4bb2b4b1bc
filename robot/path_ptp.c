/* path_ptp.c -- the quintic point-to-point move of thesis 5.1: rest to rest along the
 * straight line in the time-optimal end time for a maximum acceleration (5.1.1). */
#include <stddef.h>
#include "robot/path_internal.h"

PathStatus path_ptp_end_time(double d, double acc, double *tf)
{
    double t;
    if (!tf || !isfinite(d) || d < 0.0)
        return PATH_BAD_INPUT;
    if (!path_acc_ok(acc))
        return PATH_BAD_ACCEL;
    /* Peak of σ'' = 60τ - 180τ² + 120τ³ at τ = 1/2 ∓ √3/6 is ±10√3/3, so
     * Acc = 10·d·√3/(3·tf²). */
    t = sqrt(10.0 * d * PATH_SQRT3 / (3.0 * acc));
    if (!isfinite(t))
        return PATH_BAD_ACCEL;
    *tf = t;
    return PATH_OK;
}

PathStatus path_ptp_init(PathPtp *m, const double p0[3], const double p1[3], double acc)
{
    double e[3], d, tf;
    PathStatus st;
    int i;

    if (!m || !p0 || !p1 || !robot_all_finite(p0, 3) || !robot_all_finite(p1, 3))
        return PATH_BAD_INPUT;
    for (i = 0; i < 3; i++)
        e[i] = p1[i] - p0[i];
    d = hypot(hypot(e[0], e[1]), e[2]);
    if (!robot_all_finite(e, 3) || !isfinite(d))
        return PATH_BAD_INPUT;
    if ((st = path_ptp_end_time(d, acc, &tf)) != PATH_OK)
        return st;
    if (!path_end_time_usable(tf))
        return PATH_BAD_INPUT;
    for (i = 0; i < 3; i++) {
        m->p0[i] = p0[i];
        m->p1[i] = p1[i];
        m->e[i] = e[i];
    }
    m->d = d;
    m->acc = acc;
    m->tf = tf;
    return PATH_OK;
}

PathStatus path_ptp_eval(const PathPtp *m, double t, PathSample *out)
{
    PathStatus st = path_check_time(t);
    double tau, u, s, s1, s2;
    int i;

    if (st != PATH_OK)
        return st;
    if (!m || !out)
        return PATH_BAD_INPUT;
    out->t = t;
    if (t >= m->tf) {
        /* At rest at the target: exactly p1, not p0 + e·1 with its rounding. */
        for (i = 0; i < 3; i++) {
            out->p[i] = m->p1[i];
            out->v[i] = 0.0;
            out->a[i] = 0.0;
        }
        return PATH_OK;
    }
    tau = t / m->tf;
    u = (m->tf - t) / m->tf; /* m->tf - t is exact for t >= tf/2 */
    /* σ is point symmetric, σ(τ) = 1 - σ(1 - τ): the second half is evaluated from the
     * target, so the plate approaches p1 without cancellation. σ' and σ'' in factored
     * form: exact zeros at τ = 0 and 1. */
    if (tau <= 0.5) {
        s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
        for (i = 0; i < 3; i++)
            out->p[i] = m->p0[i] + m->e[i] * s;
    } else {
        s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
        for (i = 0; i < 3; i++)
            out->p[i] = m->p1[i] - m->e[i] * s;
    }
    s1 = 30.0 * tau * tau * u * u / m->tf;
    s2 = 60.0 * tau * u * (1.0 - 2.0 * tau) / (m->tf * m->tf);
    for (i = 0; i < 3; i++) {
        out->v[i] = m->e[i] * s1;
        out->a[i] = m->e[i] * s2;
    }
    return PATH_OK;
}
