/* dynmodel_check.h -- small helpers shared by the dynamic-model tests (each
 * tests/dynmodel/test_*.c is its own program), with the assertions of dynamics/tolerance.h. */
#ifndef DYNMODEL_CHECK_H
#define DYNMODEL_CHECK_H

#include <stdio.h>
#include <string.h>
#include "tests/dynamics/tolerance.h"
#include "tests/dynmodel/dynmodel_study.h"

static const double check_zero[4] = {0.0, 0.0, 0.0, 0.0};

/* An output that must not be published: invalid and all-zero (never NaN). */
static inline void assert_unpublished(const DynModelOutput *o)
{
    int i;
    assert_int_equal(o->valid, 0);
    for (i = 0; i < 4; i++)
        assert_true(o->tau[i] == 0.0);
    for (i = 0; i < 3; i++)
        assert_true(o->lambda[i] == 0.0);
}

#endif
