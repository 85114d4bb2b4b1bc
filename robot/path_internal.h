/* path_internal.h -- helpers shared by the path_*.c files; not part of the public API. */
#ifndef PATH_INTERNAL_H
#define PATH_INTERNAL_H

#include <math.h>
#include "robot/finite.h"
#include "robot/path.h"

#define PATH_SQRT3 1.7320508075688772935274463
#define PATH_PI 3.14159265358979323846264338

/* The check every eval makes on its time argument. */
static inline PathStatus path_check_time(double t)
{
    if (!isfinite(t))
        return PATH_BAD_INPUT;
    if (t < 0.0)
        return PATH_BAD_TIME;
    return PATH_OK;
}

static inline int path_acc_ok(double acc)
{
    return isfinite(acc) && acc > 0.0;
}

/* The evals divide shape values up to 60 by tf²: an end time so short (tf < ~1e-153 s,
 * a move of 1e-310 m, say) that 60/tf² overflows would turn a finite input into an
 * infinite or NaN acceleration or jerk, so init refuses it. tf = 0 is never divided by. */
static inline int path_end_time_usable(double tf)
{
    return tf == 0.0 || isfinite(60.0 / (tf * tf));
}

#endif
