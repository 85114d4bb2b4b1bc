/* path_jog.c -- jogging (thesis 5.2, 5.3, 7.2): a velocity change along a line in space
 * or of the angular velocity around a circle in the zx-plane, continued at constant
 * speed after the change. The position is the exact integral of the velocity profile. */
#include <stddef.h>
#include "robot/path_internal.h"

PathStatus path_line_jog_init(PathLineJog *j, const double p0[3], const double dir[3],
                              double vs, double vf, double acc, PathProfile profile)
{
    PathVelocityChange vc;
    PathStatus st;
    double m, w[3], n;
    int i;

    if (!j || !p0 || !dir || !robot_all_finite(p0, 3) || !robot_all_finite(dir, 3))
        return PATH_BAD_INPUT;
    /* Scale by the largest component first so that neither huge nor tiny directions
     * overflow or underflow in the norm. */
    m = fmax(fabs(dir[0]), fmax(fabs(dir[1]), fabs(dir[2])));
    if (m == 0.0)
        return PATH_BAD_DIRECTION;
    for (i = 0; i < 3; i++)
        w[i] = dir[i] / m;
    n = hypot(hypot(w[0], w[1]), w[2]);
    if ((st = path_velocity_change_init(&vc, vs, vf, acc, profile)) != PATH_OK)
        return st;
    for (i = 0; i < 3; i++) {
        j->p0[i] = p0[i];
        j->u[i] = w[i] / n;
    }
    j->vc = vc;
    return PATH_OK;
}

PathStatus path_line_jog_eval(const PathLineJog *j, double t, PathSample *out)
{
    PathScalar sc;
    PathSample r;
    PathStatus st;
    int i;

    if (!j || !out)
        return PATH_BAD_INPUT;
    if ((st = path_velocity_change_eval(&j->vc, t, &sc)) != PATH_OK)
        return st;
    r.t = t;
    for (i = 0; i < 3; i++) {
        r.p[i] = j->p0[i] + j->u[i] * sc.s;
        r.v[i] = j->u[i] * sc.v;
        r.a[i] = j->u[i] * sc.a;
    }
    if (!robot_all_finite(r.p, 3))
        return PATH_BAD_TIME; /* so late that the position overflows */
    *out = r;
    return PATH_OK;
}

PathStatus path_line_jog_change(PathLineJog *j, double t, double vf, double acc)
{
    double p[3];
    PathScalar sc;
    PathVelocityChange vc;
    PathStatus st;
    int i;

    if (!j)
        return PATH_BAD_INPUT;
    /* the position as path_line_jog_eval computes it, from one evaluation of the profile
     * (the Main1 border check plans a stop every jogging cycle) */
    if ((st = path_velocity_change_eval(&j->vc, t, &sc)) != PATH_OK)
        return st;
    for (i = 0; i < 3; i++)
        p[i] = j->p0[i] + j->u[i] * sc.s;
    if (!robot_all_finite(p, 3))
        return PATH_BAD_TIME; /* so late that the position overflows */
    if ((st = path_velocity_change_init(&vc, sc.v, vf, acc, j->vc.profile)) != PATH_OK)
        return st;
    for (i = 0; i < 3; i++)
        j->p0[i] = p[i];
    j->vc = vc;
    return PATH_OK;
}

PathStatus path_circle_jog_init(PathCircleJog *j, const double c[3], double r, double phi0,
                                double ws, double wf, double acc, PathProfile profile)
{
    PathVelocityChange vc;
    PathStatus st;
    int i;

    if (!j || !c || !robot_all_finite(c, 3) || !isfinite(phi0))
        return PATH_BAD_INPUT;
    if (!isfinite(r) || r <= 0.0)
        return PATH_BAD_RADIUS;
    if ((st = path_velocity_change_init(&vc, ws, wf, acc, profile)) != PATH_OK)
        return st;
    /* The largest plate speed r·|ω| and acceleration r·(α + ω²) must be numbers. */
    {
        double w = fmax(fabs(ws), fabs(wf));
        if (!isfinite(r * w) || !isfinite(r * (acc + w * w)))
            return PATH_BAD_INPUT;
    }
    for (i = 0; i < 3; i++)
        j->c[i] = c[i];
    j->r = r;
    j->phi0 = phi0;
    j->vc = vc;
    return PATH_OK;
}

PathStatus path_circle_jog_polar(const PathCircleJog *j, double t, PathScalar *out)
{
    PathScalar r;
    PathStatus st;
    if (!j || !out)
        return PATH_BAD_INPUT;
    if ((st = path_velocity_change_eval(&j->vc, t, &r)) != PATH_OK)
        return st;
    r.s += j->phi0;
    if (!isfinite(r.s))
        return PATH_BAD_TIME; /* so late that the angle overflows */
    *out = r;
    return PATH_OK;
}

PathStatus path_circle_jog_eval(const PathCircleJog *j, double t, PathSample *out)
{
    PathScalar ph;
    PathStatus st;
    double sn, cs, rw, rw2, ra;

    if (!out)
        return PATH_BAD_INPUT;
    if ((st = path_circle_jog_polar(j, t, &ph)) != PATH_OK)
        return st;
    sn = sin(ph.s);
    cs = cos(ph.s);
    rw = j->r * ph.v;          /* tangential speed */
    rw2 = j->r * ph.v * ph.v;  /* centripetal acceleration */
    ra = j->r * ph.a;          /* tangential acceleration */
    out->t = t;
    out->p[0] = j->c[0] + j->r * sn;
    out->p[1] = j->c[1];
    out->p[2] = j->c[2] + j->r * cs;
    out->v[0] = rw * cs;
    out->v[1] = 0.0;
    out->v[2] = -rw * sn;
    out->a[0] = ra * cs - rw2 * sn;
    out->a[1] = 0.0;
    out->a[2] = -ra * sn - rw2 * cs;
    return PATH_OK;
}

PathStatus path_circle_jog_change(PathCircleJog *j, double t, double wf, double acc)
{
    PathScalar ph;
    PathVelocityChange vc;
    PathStatus st;
    double phi;

    if (!j)
        return PATH_BAD_INPUT;
    if ((st = path_circle_jog_polar(j, t, &ph)) != PATH_OK)
        return st;
    phi = remainder(ph.s, 2.0 * PATH_PI); /* keeps the angle small on long jogs */
    if (!isfinite(phi))
        return PATH_BAD_INPUT;
    if ((st = path_velocity_change_init(&vc, ph.v, wf, acc, j->vc.profile)) != PATH_OK)
        return st;
    j->phi0 = phi;
    j->vc = vc;
    return PATH_OK;
}
