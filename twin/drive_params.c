/* drive_params.c -- the drive parameter file (sections [all], [axis1]..[axis4], keys = AcoposParams
 * field names) read with libinih into a work copy, each axis validated against the range table
 * below, and copied into the caller's set only when everything passed (all-or-nothing).
 * Non-cyclic: runs at the twin's init, before the bus starts. */
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "common/finite_number.h"
#include "common/ini_lines.h"
#include "twin/drive_params.h"

#define F(name) #name, offsetof(AcoposParams, name)
/* Ranges: what a servo axis of this class can plausibly have, wide enough for any motor an
 * ACOPOS drives, narrow enough to catch a unit slip (a value in mA, us or rpm lands outside):
 *  - torque_constant 0.01..20 N m/A: small servo motors ~0.1, large ones ~10;
 *  - current_max 0.1..500 A: the ACOPOS family's peak currents;
 *  - current_tau 10 us..10 ms: a current loop faster than 10 us is below the drive's PWM, slower
 *    than 10 ms is no current loop (the speed loop samples every 200 us);
 *  - pos_kv 0..1000 1/s: 0 switches the position controller off (the speed tuning of 9.5); above
 *    1000 the 400 us loop (kv T = 0.4) is near its discrete stability limit;
 *  - pos_tn 0 (off) or 4 ms..100 s; speed_tn 0 (off) or 0.4 ms..100 s: an integral time shorter
 *    than two of its loop's samples makes the discrete integrator oscillate on its own;
 *  - speed_kv 0..100 A s/rad; speed_max 1..2000 rad/s (19000 rpm); torque_max 0.01..500 N m;
 *  - lag_limit 1e-4..1000 rad (and above one resolver count, below);
 *  - ff_kv_torque 0..1 N m s/rad, ff_inertia 0..1 kg m^2 (motor side), ff_torque_pos 0..100 N m,
 *    ff_torque_neg -100..0 N m (a signed torque added while v_feed < 0, so <= 0);
 *  - resolver_counts 64..2^24 per revolution, a whole number;
 *  - brake_delay 0..1 s (holding brakes open or close in 10..200 ms);
 *  - quickstop_decel 1..1e6 rad/s^2 (motor side; 1e6 stops 2000 rad/s in 2 ms, five position
 *    samples: a steeper ramp is a step, not a ramp). */
const DriveParamField drive_param_fields[] = {
    {F(torque_constant), 0.01, 20, 0, 0, "N m/A"},
    {F(current_max), 0.1, 500, 0, 0, "A"},
    {F(current_tau), 10e-6, 10e-3, 0, 0, "s"},
    {F(pos_kv), 0, 1000, 0, 0, "1/s"},
    {F(pos_tn), 4e-3, 100, 1, 0, "s"},
    {F(speed_kv), 0, 100, 0, 0, "A s/rad"},
    {F(speed_tn), 0.4e-3, 100, 1, 0, "s"},
    {F(speed_max), 1, 2000, 0, 0, "rad/s"},
    {F(torque_max), 0.01, 500, 0, 0, "N m"},
    {F(lag_limit), 1e-4, 1000, 0, 0, "rad"},
    {F(ff_kv_torque), 0, 1, 0, 0, "N m s/rad"},
    {F(ff_inertia), 0, 1, 0, 0, "kg m^2"},
    {F(ff_torque_pos), 0, 100, 0, 0, "N m"},
    {F(ff_torque_neg), -100, 0, 0, 0, "N m"},
    {F(resolver_counts), 64, 16777216, 0, 1, "counts/rev"},
    {F(brake_delay), 0, 1, 0, 0, "s"},
    {F(quickstop_decel), 1, 1e6, 0, 0, "rad/s^2"},
};
#undef F
const int drive_param_field_count = (int)(sizeof drive_param_fields / sizeof drive_param_fields[0]);
#define FIELDS ((int)(sizeof drive_param_fields / sizeof drive_param_fields[0]))
#define SECTIONS (DRIVE_AXES + 1) /* 0 = [all], 1..4 = [axisN] */

const DriveParamField *drive_param_find(const char *name)
{
    int i;
    for (i = 0; i < FIELDS; i++)
        if (strcmp(drive_param_fields[i].name, name) == 0)
            return &drive_param_fields[i];
    return NULL;
}

static double *field_ref(AcoposParams *p, const DriveParamField *f)
{
    return (double *)((char *)p + f->offset);
}

static void section_name(int s, char *buf, size_t n)
{
    if (s == 0)
        snprintf(buf, n, "all");
    else
        snprintf(buf, n, "axis%d", s);
}

int drive_params_validate(const AcoposParams *p, int axis, ParseError *err)
{
    char sec[16];
    int i;
    section_name(axis + 1, sec, sizeof sec);
    for (i = 0; i < FIELDS; i++) {
        const DriveParamField *f = &drive_param_fields[i];
        double v = *field_ref((AcoposParams *)p, f);
        if (!isfinite(v)) {
            parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, sec, f->name, "[%s] %s is not finite",
                            sec, f->name);
            return -1;
        }
        if (f->zero_off && v == 0)
            continue;
        if (v < f->min || v > f->max) {
            parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, sec, f->name,
                            "[%s] %s = %g %s is outside %g..%g%s", sec, f->name, v, f->unit,
                            f->min, f->max, f->zero_off ? " (or 0: off)" : "");
            return -1;
        }
        if (f->integer && v != floor(v)) {
            parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, sec, f->name,
                            "[%s] %s = %g is not a whole number", sec, f->name, v);
            return -1;
        }
    }
    /* One resolver count must not trip the lag monitor on its own. */
    if (p->lag_limit <= 2 * 6.283185307179586 / p->resolver_counts) {
        parse_error_set(err, PARSE_ERR_INVALID, NULL, 0, sec, "lag_limit",
                        "[%s] lag_limit = %g rad is not above two resolver counts (%g rad)", sec,
                        p->lag_limit, 2 * 6.283185307179586 / p->resolver_counts);
        return -1;
    }
    /* A torque limit the drive cannot deliver is a unit slip, not a limit. */
    if (p->torque_max > 1.5 * p->torque_constant * p->current_max) {
        parse_error_set(err, PARSE_ERR_INVALID, NULL, 0, sec, "torque_max",
                        "[%s] torque_max = %g N m is far above what current_max gives "
                        "(torque_constant x current_max = %g N m)",
                        sec, p->torque_max, p->torque_constant * p->current_max);
        return -1;
    }
    return 0;
}

typedef struct LoadState {
    FILE *file;
    const char *path;
    int line, next_line, failed;
    int section;                       /* -1: before any section */
    ParseError err;
    double value[SECTIONS][FIELDS];
    int set_on_line[SECTIONS][FIELDS]; /* 0 = not set */
} LoadState;

static int section_index(const char *name)
{
    if (strcmp(name, "all") == 0)
        return 0;
    if (strncmp(name, "axis", 4) == 0 && name[4] >= '1' && name[4] < '1' + DRIVE_AXES &&
        name[5] == '\0')
        return name[4] - '0';
    return -1;
}

/* A "[name]" header: checked here, where the line is known (inih only reports keys). */
static void check_section_header(LoadState *s, const char *text)
{
    char name[PARSE_ERROR_NAME_MAX];
    int h = ini_header(text, name, sizeof name, s->path, s->line, &s->err);
    if (h < 0) {
        s->failed = 1;
        return;
    }
    if (h == 0)
        return;
    s->section = section_index(name);
    if (s->section < 0) {
        parse_error_set(&s->err, PARSE_ERR_UNKNOWN, s->path, s->line, name, NULL,
                        "unknown section [%s] (known: all, axis1..axis%d)", name, DRIVE_AXES);
        s->failed = 1;
    }
}

/* The line reader inih calls (common/ini_lines.h): counts lines, so errors can name them,
 * stops at the first error; a line longer than inih's buffer is an error, not split. */
static char *read_line(char *str, int num, void *stream)
{
    LoadState *s = stream;
    int n;
    if (s->failed)
        return NULL;
    n = ini_get_line(s->file, str, num, s->path, s->next_line, &s->err);
    if (n == -1)
        return NULL;
    if (n == -2) {
        s->failed = 1;
        return NULL;
    }
    s->line = s->next_line;
    if (n > 0 && str[n - 1] == '\n') {
        s->next_line++;
    } else if (!feof(s->file)) {
        parse_error_set(&s->err, PARSE_ERR_SYNTAX, s->path, s->line, NULL, NULL,
                        "line longer than %d characters", num - 3);
        s->failed = 1;
        return NULL;
    }
    check_section_header(s, str);
    return s->failed ? NULL : str;
}

static void unknown_key(LoadState *s, const char *section, const char *name)
{
    int i;
    for (i = 0; i < FIELDS; i++)
        if (strcasecmp(drive_param_fields[i].name, name) == 0) {
            parse_error_set(&s->err, PARSE_ERR_UNKNOWN, s->path, s->line, section, name,
                            "unknown key '%s' in [%s] (did you mean %s?)", name, section,
                            drive_param_fields[i].name);
            return;
        }
    parse_error_set(&s->err, PARSE_ERR_UNKNOWN, s->path, s->line, section, name,
                    "unknown key '%s' in [%s] (keys are the AcoposParams fields: torque_constant, "
                    "current_max, ..., brake_delay)", name, section);
}

static int on_key(void *user, const char *section, const char *name, const char *value)
{
    LoadState *s = user;
    const DriveParamField *f;
    int idx, sec = s->section;
    double v;

    if (s->failed)
        return 1;
    if (section[0] == '\0' || sec < 0) {
        parse_error_set(&s->err, PARSE_ERR_SYNTAX, s->path, s->line, NULL, name,
                        "key '%s' before any [section]", name);
        s->failed = 1;
        return 1;
    }
    f = drive_param_find(name);
    if (!f) {
        unknown_key(s, section, name);
        s->failed = 1;
        return 1;
    }
    idx = (int)(f - drive_param_fields);
    if (s->set_on_line[sec][idx]) {
        parse_error_set(&s->err, PARSE_ERR_DUPLICATE, s->path, s->line, section, name,
                        "duplicate key %s in [%s] (first set on line %d)", name, section,
                        s->set_on_line[sec][idx]);
        s->failed = 1;
    } else if (parse_finite_number(value, &v) != 0) {
        parse_error_set(&s->err, PARSE_ERR_VALUE, s->path, s->line, section, name,
                        "[%s] %s: '%.60s' is not a finite number", section, name, value);
        s->failed = 1;
    } else {
        s->value[sec][idx] = v;
        s->set_on_line[sec][idx] = s->line;
    }
    return 1;
}

static int parse_file(LoadState *s)
{
    int rc;
    ini_allow_multiline = false; /* an indented line is a key, not a continuation */
    ini_use_stack = true;
    ini_max_line = INI_MAX_LINE;
    rc = ini_parse_stream(read_line, s, on_key, s);
    if (ferror(s->file)) {
        parse_error_set(&s->err, PARSE_ERR_IO, s->path, s->line, NULL, NULL, "cannot read %s: %s",
                        s->path, strerror(errno));
        return -1;
    }
    if (rc > 0 && (!s->failed || rc < s->err.line)) {
        parse_error_set(&s->err, PARSE_ERR_SYNTAX, s->path, rc, NULL, NULL,
                        "syntax error, expected '[section]' or 'name = value'");
        return -1;
    }
    if (rc < 0 && !s->failed) {
        parse_error_set(&s->err, PARSE_ERR_IO, s->path, 0, NULL, NULL, "cannot parse %s", s->path);
        return -1;
    }
    return s->failed ? -1 : 0;
}

/* [axisN] over [all]; a field neither gives is MISSING; validation errors get the line. */
static int assemble(LoadState *s, DriveParamSet *out)
{
    int a, i;
    for (a = 0; a < DRIVE_AXES; a++) {
        for (i = 0; i < FIELDS; i++) {
            const DriveParamField *f = &drive_param_fields[i];
            int src = s->set_on_line[a + 1][i] ? a + 1 : s->set_on_line[0][i] ? 0 : -1;
            if (src < 0) {
                char sec[16];
                section_name(a + 1, sec, sizeof sec);
                parse_error_set(&s->err, PARSE_ERR_MISSING, s->path, 0, sec, f->name,
                                "%s is given for axis %d neither in [%s] nor in [all]", f->name,
                                a + 1, sec);
                return -1;
            }
            *field_ref(&out->axis[a], f) = s->value[src][i];
        }
        if (drive_params_validate(&out->axis[a], a, &s->err) != 0) {
            const DriveParamField *f = drive_param_find(s->err.key);
            snprintf(s->err.file, sizeof s->err.file, "%s", s->path);
            if (f) {
                int k = (int)(f - drive_param_fields);
                s->err.line = s->set_on_line[a + 1][k] ? s->set_on_line[a + 1][k]
                                                       : s->set_on_line[0][k];
                if (!s->set_on_line[a + 1][k]) { /* the value came from [all]: name that section */
                    size_t n = strlen(s->err.reason);
                    snprintf(s->err.section, sizeof s->err.section, "all");
                    snprintf(s->err.reason + n, sizeof s->err.reason - n, " (set in [all])");
                }
            }
            return -1;
        }
    }
    return 0;
}

int drive_params_load(const char *path, DriveParamSet *set, ParseError *err)
{
    LoadState s;
    DriveParamSet work;
    int rc;

    memset(&s, 0, sizeof s);
    memset(&work, 0, sizeof work);
    s.next_line = 1;
    s.path = path;
    s.section = -1;
    s.file = ini_open_regular(path, err);
    if (!s.file)
        return -1;
    rc = parse_file(&s);
    fclose(s.file);
    if (rc == 0)
        rc = assemble(&s, &work);
    if (rc != 0) {
        if (err)
            *err = s.err;
        return -1;
    }
    *set = work;
    return 0;
}
