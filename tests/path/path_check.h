/* path_check.h -- helpers shared by the path tests: the cmocka includes and assert_close
 * of tests/dynamics/tolerance.h, a status assertion, and output-untouched checks. */
#ifndef PATH_CHECK_H
#define PATH_CHECK_H

#include <string.h>
#include "tests/dynamics/tolerance.h"
#include "robot/path.h"

#define EPS 2.220446049250313e-16

#define assert_status(expr, want)                                                       \
    do {                                                                                \
        PathStatus got_ = (expr);                                                       \
        if (got_ != (want))                                                             \
            fail_msg("%s returned %d (%s), expected %s", #expr, (int)got_,             \
                     path_status_str(got_), #want);                                     \
    } while (0)

static inline double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

static inline double dist3(const double a[3], const double b[3])
{
    double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return norm3(d);
}

/* A sample filled with a marker, to check that a rejected call leaves it untouched. */
static inline void fill_marker(void *p, size_t n)
{
    memset(p, 0xA5, n);
}

static inline int is_marker(const void *p, size_t n)
{
    const unsigned char *c = p;
    size_t i;
    for (i = 0; i < n; i++)
        if (c[i] != 0xA5)
            return 0;
    return 1;
}

#endif
