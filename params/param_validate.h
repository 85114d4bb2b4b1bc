/* param_validate.h -- the rules a parameter set must pass before it is used: robot_param_validate.
 * Not cyclic code (about 7 ms, text messages), but no file I/O: the application's low-priority
 * ParamCheck program (tasks/app_params.c) calls it, as do the parameter file and the CLI. */
#ifndef PARAM_VALIDATE_H
#define PARAM_VALIDATE_H

#include "common/parse_error.h"
#include "robot/robot_param.h"

/* Checks the whole set: finite values, signs by field kind, plausible ranges
 * (params/param_ranges.h), a home pose that has a solution, the workspace fully reachable
 * within the arm limits, the 4th-axis shaft length range covering the workspace. Returns 0
 * or -1 with *err naming the field (section, key; line 0, no file): PARSE_ERR_VALUE for one
 * field's value, PARSE_ERR_INVALID for fields that do not fit together. */
int robot_param_validate(const RobotParameter *param, ParseError *err);

#endif
