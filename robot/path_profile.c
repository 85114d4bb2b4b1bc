/* path_profile.c -- the velocity change of thesis 5.2 (cubic) and its jerk-continuous
 * quintic variant: speed, acceleration, jerk and the exactly integrated distance. */
#include <stddef.h>
#include "robot/path_internal.h"

/* Peak |V'|·tf/|Δv| of each shape g(τ), reached at τ = 1/2: cubic 6τ(1-τ) -> 3/2,
 * quintic 30τ²(1-τ)² -> 15/8. tf = factor·|Δv|/Acc. */
#define PATH_CUBIC_PEAK 1.5
#define PATH_QUINTIC_PEAK 1.875

const char *path_profile_name(PathProfile profile)
{
    switch (profile) {
    case PATH_PROFILE_CUBIC: return "cubic";
    case PATH_PROFILE_QUINTIC: return "quintic";
    }
    return NULL;
}

PathStatus path_velocity_change_init(PathVelocityChange *vc, double vs, double vf,
                                     double acc, PathProfile profile)
{
    double dv, peak, tf;

    if (!vc || !isfinite(vs) || !isfinite(vf))
        return PATH_BAD_INPUT;
    dv = vf - vs;
    if (!isfinite(dv))
        return PATH_BAD_INPUT;
    if (!path_acc_ok(acc))
        return PATH_BAD_ACCEL;
    switch (profile) {
    case PATH_PROFILE_CUBIC: peak = PATH_CUBIC_PEAK; break;
    case PATH_PROFILE_QUINTIC: peak = PATH_QUINTIC_PEAK; break;
    default: return PATH_BAD_PROFILE;
    }
    tf = peak * fabs(dv) / acc;
    if (!isfinite(tf))
        return PATH_BAD_ACCEL; /* acc so small that the change never ends */
    if (!path_end_time_usable(tf))
        return PATH_BAD_INPUT;
    vc->profile = profile;
    vc->vs = vs;
    vc->vf = vf;
    vc->acc = acc;
    vc->tf = tf;
    return PATH_OK;
}

double path_velocity_change_distance(const PathVelocityChange *vc)
{
    return 0.5 * vc->tf * (vc->vs + vc->vf);
}

/* The shape g and its integral G = ∫0^x g on x in [0, 1/2]. Both shapes are point
 * symmetric, g(τ) = 1 - g(1 - τ), so the second half is evaluated from the end with
 * u = 1 - τ: no cancellation near τ = 1, and the end speed is approached to the ulp. */
static void shape(PathProfile profile, double x, double *g, double *G)
{
    double x3 = x * x * x;
    if (profile == PATH_PROFILE_QUINTIC) {
        *g = x3 * (10.0 + x * (-15.0 + 6.0 * x));
        *G = x3 * x * (2.5 + x * (-3.0 + x));
    } else {
        *g = x * x * (3.0 - 2.0 * x);
        *G = x3 * (1.0 - 0.5 * x);
    }
}

PathStatus path_velocity_change_eval(const PathVelocityChange *vc, double t,
                                     PathScalar *out)
{
    PathStatus st = path_check_time(t);
    PathScalar r;
    double dv, tf, tau, u, g, G, g1, g2;

    if (st != PATH_OK)
        return st;
    if (!vc || !out)
        return PATH_BAD_INPUT;
    tf = vc->tf;
    if (t >= tf) {
        /* Constant end speed; the value at tf itself is the exact end speed. */
        r.s = path_velocity_change_distance(vc) + vc->vf * (t - tf);
        r.v = vc->vf;
        r.a = 0.0;
        r.j = 0.0;
        /* A time so late that the distance overflows (t ~ 1e308 s) has no answer. */
        if (!isfinite(r.s))
            return PATH_BAD_TIME;
        *out = r;
        return PATH_OK;
    }
    dv = vc->vf - vc->vs;
    tau = t / tf;
    u = (tf - t) / tf; /* tf - t is exact for t >= tf/2 */
    if (tau <= 0.5) {
        shape(vc->profile, tau, &g, &G);
        r.s = vc->vs * t + dv * tf * G;
        r.v = vc->vs + dv * g;
    } else {
        /* ∫0^τ g = τ - 1/2 + G(u), so s = D - vf·(tf - t) + Δv·tf·G(u), D = tf(vs+vf)/2 */
        shape(vc->profile, u, &g, &G);
        r.s = path_velocity_change_distance(vc) - vc->vf * (tf - t) + dv * tf * G;
        r.v = vc->vf - dv * g;
    }
    if (vc->profile == PATH_PROFILE_QUINTIC) {
        g1 = 30.0 * tau * tau * u * u;
        g2 = 60.0 * tau * u * (1.0 - 2.0 * tau);
    } else {
        g1 = 6.0 * tau * u;
        g2 = 6.0 * (1.0 - 2.0 * tau);
    }
    r.a = dv * g1 / tf;
    r.j = dv * g2 / (tf * tf);
    *out = r;
    return PATH_OK;
}
