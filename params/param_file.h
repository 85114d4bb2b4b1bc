/* param_file.h -- the human-editable parameter file (INI: sections geometry, masses,
 * inertias, drives, friction, limits, workspace), read and written atomically; every set it
 * reads passes the validator (params/param_validate.h) before it is put in force. */
#ifndef PARAM_FILE_H
#define PARAM_FILE_H

#include "common/parse_error.h"
#include "robot/robot_param.h"
#include "params/param_validate.h"

/* Errors are ParseError (common/parse_error.h): file and line, section and key (the
 * field "section.key" when one is at fault), a code and the reason; the caller makes the
 * text (cli/ prints "line N: section.key: reason"). *err may be NULL. */

/* Reads FILE over a copy of *param (fields the file omits keep their value), validates
 * the result, and only then copies it into *param. Returns 0, or -1 with *err filled
 * and *param untouched. A validation error names the line the file set its field on. */
int robot_param_load(const char *path, RobotParameter *param, ParseError *err);

/* The same for a file that carries more than the robot: the sections named in extra
 * (NULL-terminated; NULL = none) are accepted and skipped, for the caller to read (the
 * twin's plant file adds [motors]). */
int robot_param_load_sections(const char *path, RobotParameter *param,
                              const char *const *extra, ParseError *err);

/* Writes every field, grouped by section, with full double precision. Written to a
 * temporary file that is renamed over PATH, so PATH is never left half-written.
 * Returns 0 or -1 with *err (code PARSE_ERR_IO). */
int robot_param_save(const char *path, const RobotParameter *param, ParseError *err);

#endif
