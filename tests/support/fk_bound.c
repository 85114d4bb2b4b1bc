/* fk_bound.c -- the bound of FK's second derivative along a straight joint segment
 * (fk_bound.h): central second differences of FK at points of the segment. */
#include "tests/support/fk_bound.h"

#include <math.h>
#include <stddef.h>

#include "robot/kinematics.h"

#define FK_H 1e-4 /* rad: the difference step */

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
