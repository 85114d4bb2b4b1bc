/* param_file.h -- the human-editable parameter file (INI: sections geometry, masses,
 * inertias, drives, friction, limits, workspace), read and written atomically, and the
 * validator every parameter set passes before it is put in force. */
#ifndef PARAM_FILE_H
#define PARAM_FILE_H

#include "robot/robot_param.h"

typedef struct ParamError {
    char field[64];     /* offending field ("section.name"), "" when not field-specific */
    int line;           /* line in the file, 0 when not from a file */
    char message[256];  /* one line, names the field and the reason */
} ParamError;

/* Reads FILE over a copy of *param (fields the file omits keep their value), validates
 * the result, and only then copies it into *param. Returns 0, or -1 with *err filled
 * and *param untouched. */
int robot_param_load(const char *path, RobotParameter *param, ParamError *err);

/* Writes every field, grouped by section, with full double precision. Written to a
 * temporary file that is renamed over PATH, so PATH is never left half-written.
 * Returns 0 or -1 with *err. */
int robot_param_save(const char *path, const RobotParameter *param, ParamError *err);

/* Checks the whole set: finite values, signs by field kind, a home pose that has a
 * solution, the workspace fully reachable within the arm limits, the 4th-axis shaft
 * length range covering the workspace. Returns 0 or -1 with *err naming the field. */
int robot_param_validate(const RobotParameter *param, ParamError *err);

/* Fills *err (if not NULL): field "section.name" or NULL, line or 0, and the message
 * "line N: section.name: reason" (parts left out when absent). */
void param_error_set(ParamError *err, const char *field, int line, const char *fmt, ...);

#endif
