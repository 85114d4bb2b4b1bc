/* fk_bound.c -- the bound of FK's Hessian over the workspace cylinder on a grid (fk_bound.h):
 * IK at each grid point, then FK's second differences in the arm angles there. */
#include "tests/support/fk_bound.h"

#include <math.h>
#include <stddef.h>

#include "robot/kinematics.h"

#define FK_H 1e-4 /* rad: the difference step */

/* FK at theta + a e_j + b e_k; 0 or -1. */
static int fk_at(const RobotParameter *P, const double th[3], int j, double a, int k, double b,
                 double p[3])
{
    double t[3] = {th[0], th[1], th[2]};
    t[j] += a;
    t[k] += b;
    return kin_forward(P, t, p, NULL) == KIN_OK ? 0 : -1;
}

/* The Frobenius norm of FK's Hessian at th, or -1 when FK fails near it. */
static double hessian_norm(const RobotParameter *P, const double th[3])
{
    double sum = 0.0;
    for (int j = 0; j < 3; j++)
        for (int k = 0; k < 3; k++) {
            double pp[3], pm[3], mp[3], mm[3];
            if (fk_at(P, th, j, FK_H, k, FK_H, pp) || fk_at(P, th, j, FK_H, k, -FK_H, pm) ||
                fk_at(P, th, j, -FK_H, k, FK_H, mp) || fk_at(P, th, j, -FK_H, k, -FK_H, mm))
                return -1.0;
            for (int c = 0; c < 3; c++) {
                double h = (pp[c] - pm[c] - mp[c] + mm[c]) / (4.0 * FK_H * FK_H);
                sum += h * h;
            }
        }
    return sqrt(sum);
}

double fk_hessian_bound(const RobotParameter *P, int n, double margin_m)
{
    double r = P->WorkspaceRadius + margin_m, y0 = P->WorkspaceYMin - margin_m;
    double y1 = P->WorkspaceYMax + margin_m, best = -1.0;
    if (n < 2)
        return -1.0;
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++)
            for (int c = 0; c < n; c++) {
                double p[3] = {-r + 2.0 * r * a / (n - 1), y0 + (y1 - y0) * b / (n - 1),
                               -r + 2.0 * r * c / (n - 1)}, th[3];
                if (hypot(p[0], p[2]) > r || kin_inverse(P, p, th, NULL) != KIN_OK)
                    continue;
                double h = hessian_norm(P, th);
                if (h > best)
                    best = h;
            }
    return best;
}

double fk_segment_bow(const RobotParameter *P, const double th0[3], const double dth[3],
                      const double dir[3], int n)
{
    double len = sqrt(dth[0] * dth[0] + dth[1] * dth[1] + dth[2] * dth[2]), best = 0.0;
    if (n < 1)
        return -1.0;
    if (len == 0.0)
        return 0.0;
    for (int k = 0; k <= n; k++) {
        double u = (double)k / n, t[3], tp[3], tm[3], p[3], pp[3], pm[3], c2[3], along = 0.0;
        for (int i = 0; i < 3; i++) {
            t[i] = th0[i] + u * dth[i];
            tp[i] = t[i] + FK_H * dth[i] / len;
            tm[i] = t[i] - FK_H * dth[i] / len;
        }
        if (kin_forward(P, t, p, NULL) != KIN_OK || kin_forward(P, tp, pp, NULL) != KIN_OK ||
            kin_forward(P, tm, pm, NULL) != KIN_OK)
            return -1.0;
        for (int i = 0; i < 3; i++) {
            c2[i] = (pp[i] - 2.0 * p[i] + pm[i]) / (FK_H * FK_H) * len * len;
            along += dir ? c2[i] * dir[i] : 0.0;
        }
        double nrm = 0.0;
        for (int i = 0; i < 3; i++) {
            double q = c2[i] - (dir ? along * dir[i] : 0.0);
            nrm += q * q;
        }
        if (sqrt(nrm) > best)
            best = sqrt(nrm);
    }
    return best / 2.0;
}
