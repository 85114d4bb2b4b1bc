/* robot_param.h -- the one parameter set of the Delta robot (shared/MODEL.md): struct
 * RobotParameter, its field table and defaults come from the schema
 * (codegen/robot_param.schema -> generated/delta_param.h); this adds the look-ups. */
#ifndef ROBOT_PARAM_H
#define ROBOT_PARAM_H

#include "generated/delta_param.h"

#define ROBOT_GRAVITY DELTA_GRAVITY /* m/s^2, along -y of the base frame {R} */

/* The field of that section (NULL: any section) and name, or NULL. */
const RobotParamField *robot_param_find(const char *section, const char *name);
/* The field's value in p, to read or write in place. */
double *robot_param_ref(RobotParameter *p, const RobotParamField *f);
double robot_param_get(const RobotParameter *p, const RobotParamField *f);

#endif
