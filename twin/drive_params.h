/* drive_params.h -- the drive parameter table of the four simulated ACOPOS drives (thesis 2.3.2:
 * the NC init module and parameter table the NC manager sends to the drives), read from an INI file
 * (twin/acopos.params) with libinih, every value validated, all-or-nothing. */
#ifndef DRIVE_PARAMS_H
#define DRIVE_PARAMS_H

#include "drive/drive_frame.h"
#include "common/parse_error.h"
#include "twin/acopos_drive.h"

typedef struct DriveParamSet {
    AcoposParams axis[DRIVE_AXES]; /* axis i (0..3) is section [axis<i+1>], gAxis0<i+1> */
} DriveParamSet;

/* The file format: sections [all] (values shared by every axis) and [axis1]..[axis4]; keys are the
 * AcoposParams field names (torque_constant, ..., brake_delay), one number each. A key in [axisN]
 * overrides [all] wherever it stands in the file. Every field must be given for every axis (in
 * [all] or its own section): there are no hidden defaults. Comments start with ';' or '#'. */

/* Reads PATH, validates each axis, and only then copies the result into *set. Returns 0, or -1
 * with *err filled (file, line, section, key, code, reason) and *set untouched. *err may be NULL.
 * Codes: IO (cannot open/read), SYNTAX, UNKNOWN (section or key), DUPLICATE (a key twice in one
 * section), VALUE (not a finite number, or outside its range), MISSING (a field no section gives
 * for an axis; named by [axisN]), INVALID (fields that do not fit together). */
int drive_params_load(const char *path, DriveParamSet *set, ParseError *err);

/* Checks one axis' parameters (axis 0..3, for the message): every field finite and inside its
 * documented range (drive_params.c, the table), and the whole-set rules. Returns 0 or -1 with
 * *err (section "axisN", the key; no file, line 0). */
int drive_params_validate(const AcoposParams *p, int axis, ParseError *err);

/* The field table, for readers and tests: name, where it lives, and its range. A value must be
 * in [min, max]; when zero_off is set, 0 is also allowed (the function is off). */
typedef struct DriveParamField {
    const char *name;
    size_t offset;      /* in AcoposParams */
    double min, max;
    int zero_off;
    int integer;        /* must be a whole number */
    const char *unit;
} DriveParamField;
extern const DriveParamField drive_param_fields[];
extern const int drive_param_field_count;
const DriveParamField *drive_param_find(const char *name);

#endif
