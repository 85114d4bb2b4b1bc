/* robot_param.c -- look-ups over the field table of the parameter set (the table, the
 * struct and the defaults are generated from codegen/robot_param.schema into
 * generated/delta_param.c). The table is the single list of fields. */
#include <stddef.h>
#include <string.h>
#include "robot/robot_param.h"

/* robot_param_ref / _get address a field as a double at its offset: the struct must be
 * DELTA_PARAM_COUNT doubles and nothing else (a schema row of another type would break
 * them). A negative array size stops the build otherwise. */
typedef char robot_param_all_doubles[sizeof(RobotParameter) == DELTA_PARAM_COUNT * sizeof(double)
                                     ? 1 : -1];

const RobotParamField *robot_param_find(const char *section, const char *name)
{
    int i;
    for (i = 0; i < robot_param_field_count; i++) {
        const RobotParamField *f = &robot_param_fields[i];
        if ((section == NULL || strcmp(f->section, section) == 0) &&
            strcmp(f->name, name) == 0)
            return f;
    }
    return NULL;
}

double *robot_param_ref(RobotParameter *p, const RobotParamField *f)
{
    return (double *)((char *)p + f->offset);
}

double robot_param_get(const RobotParameter *p, const RobotParamField *f)
{
    return *(const double *)((const char *)p + f->offset);
}
