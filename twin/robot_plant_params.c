/* robot_plant_params.c -- the plant's "true robot" file (plant.params): the robot
 * parameter file's sections, read and validated by params/, plus [motors] with the
 * motors' true torque constants and brake torques and [solver] (the integrator), read here
 * with libinih. All or nothing. */
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "common/finite_number.h"
#include "params/param_file.h"
#include "twin/robot_plant.h"

#define MOTORS "motors"
#define KT_MAX 100.0     /* N m/A: far above any servo motor; catches unit slips (mN m/A) */
#define BRAKE_MAX 1000.0 /* N m motor side */
#define SOLVER "solver"
#define RTOL_MIN 1e-13   /* near the double precision of a state of order 1 */
#define RTOL_MAX 1e-6    /* looser would not resolve a resolver count (robot_plant.c) */

void plant_params_default(PlantParams *pp)
{
    int i;
    robot_param_default(&pp->robot);
    for (i = 0; i < PLANT_AXES; i++) {
        pp->torque_constant[i] = PLANT_DEFAULT_TORQUE_CONSTANT;
        pp->brake_torque[i] = i < 3 ? PLANT_DEFAULT_BRAKE_TORQUE : PLANT_DEFAULT_BRAKE_TORQUE4;
    }
    pp->integrator = PLANT_ERK;
    pp->rtol = PLANT_CVODE_RTOL;
}

int plant_params_validate(const PlantParams *pp, ParseError *err)
{
    char key[32];
    int i;
    if (robot_param_validate(&pp->robot, err) != 0)
        return -1;
    for (i = 0; i < PLANT_AXES; i++) {
        double kt = pp->torque_constant[i], tb = pp->brake_torque[i];
        if (!isfinite(kt) || !(kt > 0.0) || kt > KT_MAX) {
            snprintf(key, sizeof key, "TorqueConstant%d", i + 1);
            parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, MOTORS, key,
                            "%s = %g: must be in (0, %g] N m/A", key, kt, KT_MAX);
            return -1;
        }
        if (!isfinite(tb) || tb < 0.0 || tb > BRAKE_MAX) {
            snprintf(key, sizeof key, "BrakeTorque%d", i + 1);
            parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, MOTORS, key,
                            "%s = %g: must be in [0, %g] N m (motor side)", key, tb, BRAKE_MAX);
            return -1;
        }
    }
    if (pp->integrator != PLANT_ERK && pp->integrator != PLANT_CVODE) {
        parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, SOLVER, "integrator",
                        "integrator %d: must be erk or cvode", (int)pp->integrator);
        return -1;
    }
    if (!(pp->rtol >= RTOL_MIN && pp->rtol <= RTOL_MAX)) {
        parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, SOLVER, "rtol",
                        "rtol = %g: must be in [%g, %g]", pp->rtol, RTOL_MIN, RTOL_MAX);
        return -1;
    }
    return 0;
}

typedef struct MotorsLoad {
    FILE *file;
    const char *path;
    int line, next_line, failed;
    int set_on_line[2][PLANT_AXES];
    int solver_line[2];  /* [solver] integrator, rtol */
    ParseError err;
    PlantParams work;
} MotorsLoad;

static char *read_line(char *str, int num, void *stream)
{
    MotorsLoad *s = stream;
    size_t n;
    if (s->failed || fgets(str, num, s->file) == NULL)
        return NULL;
    s->line = s->next_line;
    n = strlen(str);
    if (n > 0 && str[n - 1] == '\n')
        s->next_line++;
    return str;
}

/* "TorqueConstant3" -> kind 0, axis 2; "BrakeTorque1" -> kind 1, axis 0; else -1. */
static int motor_key(const char *name, int *axis)
{
    static const char *const prefix[2] = {"TorqueConstant", "BrakeTorque"};
    int k;
    for (k = 0; k < 2; k++) {
        size_t n = strlen(prefix[k]);
        if (strncmp(name, prefix[k], n) == 0 && name[n] >= '1' &&
            name[n] <= '0' + PLANT_AXES && name[n + 1] == '\0') {
            *axis = name[n] - '1';
            return k;
        }
    }
    return -1;
}

/* [solver] integrator = erk | cvode, rtol = number. */
static int on_solver_key(MotorsLoad *s, const char *name, const char *value)
{
    int k = strcmp(name, "integrator") == 0 ? 0 : strcmp(name, "rtol") == 0 ? 1 : -1;
    char *end;
    double v;
    if (k < 0) {
        parse_error_set(&s->err, PARSE_ERR_UNKNOWN, s->path, s->line, SOLVER, name,
                        "unknown key '%s' in [solver] (known: integrator, rtol)", name);
        s->failed = 1;
        return 1;
    }
    if (s->solver_line[k]) {
        parse_error_set(&s->err, PARSE_ERR_DUPLICATE, s->path, s->line, SOLVER, name,
                        "duplicate key (first set on line %d)", s->solver_line[k]);
        s->failed = 1;
        return 1;
    }
    s->solver_line[k] = s->line;
    if (k == 0) {
        if (strcmp(value, "erk") == 0)
            s->work.integrator = PLANT_ERK;
        else if (strcmp(value, "cvode") == 0)
            s->work.integrator = PLANT_CVODE;
        else {
            parse_error_set(&s->err, PARSE_ERR_VALUE, s->path, s->line, SOLVER, name,
                            "'%.60s' is not an integrator (erk, cvode)", value);
            s->failed = 1;
        }
        return 1;
    }
    v = strtod(value, &end);
    if (end == value || *end != '\0' || !isfinite(v)) {
        parse_error_set(&s->err, PARSE_ERR_VALUE, s->path, s->line, SOLVER, name,
                        "'%.60s' is not a finite number", value);
        s->failed = 1;
        return 1;
    }
    s->work.rtol = v;
    return 1;
}

static int on_key(void *user, const char *section, const char *name, const char *value)
{
    MotorsLoad *s = user;
    double v;
    int kind, axis = 0;
    if (!s->failed && strcmp(section, SOLVER) == 0)
        return on_solver_key(s, name, value);
    if (s->failed || strcmp(section, MOTORS) != 0)
        return 1; /* the robot's sections: params/ read them */
    kind = motor_key(name, &axis);
    if (kind < 0) {
        parse_error_set(&s->err, PARSE_ERR_UNKNOWN, s->path, s->line, MOTORS, name,
                        "unknown key '%s' in [motors] (known: TorqueConstant1..4, "
                        "BrakeTorque1..4)", name);
        s->failed = 1;
        return 1;
    }
    if (s->set_on_line[kind][axis]) {
        parse_error_set(&s->err, PARSE_ERR_DUPLICATE, s->path, s->line, MOTORS, name,
                        "duplicate key (first set on line %d)", s->set_on_line[kind][axis]);
        s->failed = 1;
        return 1;
    }
    if (parse_finite_number(value, &v) != 0) {
        parse_error_set(&s->err, PARSE_ERR_VALUE, s->path, s->line, MOTORS, name,
                        "'%.60s' is not a finite number", value);
        s->failed = 1;
        return 1;
    }
    if (kind == 0)
        s->work.torque_constant[axis] = v;
    else
        s->work.brake_torque[axis] = v;
    s->set_on_line[kind][axis] = s->line;
    return 1;
}

static int load_motors(MotorsLoad *s, ParseError *err)
{
    int rc;
    s->file = fopen(s->path, "r");
    if (!s->file) {
        parse_error_set(err, PARSE_ERR_IO, s->path, 0, NULL, NULL, "cannot open %s: %s", s->path,
                        strerror(errno));
        return -1;
    }
    ini_allow_multiline = false;
    ini_use_stack = true;
    ini_max_line = INI_MAX_LINE;
    rc = ini_parse_stream(read_line, s, on_key, s);
    fclose(s->file);
    if (s->failed) {
        if (err)
            *err = s->err;
        return -1;
    }
    if (rc != 0) { /* params/ has already accepted the syntax: only I/O is left */
        parse_error_set(err, PARSE_ERR_IO, s->path, rc > 0 ? rc : 0, NULL, NULL,
                        "cannot read %s", s->path);
        return -1;
    }
    return 0;
}

int plant_params_load(const char *path, PlantParams *pp, ParseError *err)
{
    static const char *const extra[] = {MOTORS, SOLVER, NULL};
    MotorsLoad *s;
    int rc = -1;
    /* heap, not stack: a ParseError and a parameter set are ~1.5 kB together */
    s = calloc(1, sizeof *s);
    if (!s) {
        parse_error_set(err, PARSE_ERR_LIMIT, path, 0, NULL, NULL, "out of memory");
        return -1;
    }
    s->path = path;
    s->next_line = 1;
    s->work = *pp;
    if (robot_param_load_sections(path, &s->work.robot, extra, err) == 0 &&
        load_motors(s, err) == 0) {
        if (plant_params_validate(&s->work, err) != 0) {
            int kind, axis = 0;
            if (err) {
                snprintf(err->file, sizeof err->file, "%s", path);
                kind = motor_key(err->key, &axis);
                if (kind >= 0)
                    err->line = s->set_on_line[kind][axis];
                else if (strcmp(err->section, SOLVER) == 0)
                    err->line = s->solver_line[strcmp(err->key, "rtol") == 0];
            }
        } else {
            *pp = s->work;
            rc = 0;
        }
    }
    free(s);
    return rc;
}
