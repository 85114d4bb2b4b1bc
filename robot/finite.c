/* finite.c -- robot_all_finite(), shared by kinematics, dynamics and the dynamic models. */
#include <math.h>
#include "robot/finite.h"

int robot_all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}
