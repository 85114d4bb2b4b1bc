/* finite.h -- the one check for non-finite values that every entry point of the robot
 * library runs on its inputs and results, so a NaN is refused with a status, never passed on.
 * Inline: the cyclic programs call it a few dozen times a cycle (~700 instructions as a call). */
#ifndef FINITE_H
#define FINITE_H

#include <math.h>

/* 1 when all n values are finite (neither NaN nor infinite), else 0. */
static inline int robot_all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

#endif
