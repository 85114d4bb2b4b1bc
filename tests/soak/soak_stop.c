/* soak_stop.c -- the operator's prediction of the safe-stop rule (soak_stop.h): the quintic
 * move and the circle sampled here, the common ramp's end by kin_forward, the cylinder. */
#include "tests/soak/soak_stop.h"

#include <math.h>

#include "robot/kinematics.h"
#include "tests/soak/soak_check.h"
#include "tests/soak/soak_gen.h"

/* Where the ramp from arm angles th at rates w ends; -1 when it is no pose. */
static int ramp_end(const RobotParameter *P, const double th[3], const double w[3], double a_q,
                    double dt, double pe[3])
{
    double wmax = fmax(fabs(w[0]), fmax(fabs(w[1]), fabs(w[2])));
    double n = ceil(wmax * P->GearRatio / a_q / dt - 1e-9), ts[3];
    for (int i = 0; i < 3; i++)
        ts[i] = th[i] + w[i] * (n > 0 ? n : 0) * dt / 2.0;
    return kin_forward(P, ts, pe, NULL) == KIN_OK ? 0 : -1;
}

int soak_stop_move_leaves(const RobotParameter *P, const double p0[3], const double p1[3],
                          double acc, double a_q, double dt, double *t_s, double *excess)
{
    double d = sqrt((p1[0] - p0[0]) * (p1[0] - p0[0]) + (p1[1] - p0[1]) * (p1[1] - p0[1]) +
                    (p1[2] - p0[2]) * (p1[2] - p0[2]));
    double tf = soak_move_tf(d, acc), prev[3], t = 0.0;
    *t_s = *excess = 0.0;
    if (!(d > 0.0) || kin_inverse_raw(P, p0, prev, NULL) != KIN_OK)
        return 0;   /* no path, or one the point test refuses anyway */
    for (long k = 1; t < tf; k++) {   /* at most tf / dt + 1 rows */
        t = k * dt > tf - 1e-9 * dt ? tf : k * dt;
        double u = t / tf, s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u)), p[3], th[3], w[3], pe[3];
        for (int i = 0; i < 3; i++)
            p[i] = p0[i] + s * (p1[i] - p0[i]);
        if (kin_inverse_raw(P, p, th, NULL) != KIN_OK)
            return 0;
        for (int i = 0; i < 3; i++) {
            w[i] = (th[i] - prev[i]) / dt;
            prev[i] = th[i];
        }
        double e = ramp_end(P, th, w, a_q, dt, pe) == 0 ? soak_ws_excess(P, pe) : INFINITY;
        if (e > 0.0) {
            *t_s = t;
            *excess = e;
            return 1;
        }
    }
    return 0;
}

int soak_stop_circle_leaves(const RobotParameter *P, const double centre[3], double r,
                            double phi0, double w, double a_q, double dt, double *excess)
{
    *excess = 0.0;
    for (int k = 0; k < 360; k++) {
        double phi = phi0 + 6.283185307179586 * k / 360.0, th[3], dth[3], pe[3];
        double p[3] = {centre[0] + r * sin(phi), centre[1], centre[2] + r * cos(phi)};
        double v[3] = {w * r * cos(phi), 0.0, -w * r * sin(phi)};
        if (kin_joint_velocity(P, p, v, th, dth, NULL) != KIN_OK)
            return 0;   /* the point test refuses it anyway */
        double e = ramp_end(P, th, dth, a_q, dt, pe) == 0 ? soak_ws_excess(P, pe) : INFINITY;
        if (e > 0.0) {
            *excess = e;
            return 1;
        }
    }
    return 0;
}
