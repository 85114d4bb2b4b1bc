/* param_file.c -- the human-editable parameter file: INI sections and keys exactly as in
 * the field table robot_param_fields[], read with libinih over a copy of the current set
 * and validated before use; written atomically (common/atomic_file.h). Errors
 * are ParseError records (file, line, section, key, code, reason). */
#include <errno.h>
#include <fcntl.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>
#include "common/atomic_file.h"
#include "common/finite_number.h"
#include "common/ini_lines.h"
#include "params/param_file.h"

/* Enough for the table (about 60 fields); a larger table is caught at load time. */
#define PARAM_FILE_MAX_FIELDS 256

typedef struct LoadState {
    FILE *file;
    const char *path;
    int line;          /* line of the text last handed to inih */
    int next_line;
    int failed;
    ParseError err;
    int set_on_line[PARAM_FILE_MAX_FIELDS]; /* line each field was set on, 0 = not set */
    const char *const *extra; /* sections skipped for the caller, NULL-terminated */
    RobotParameter work;
} LoadState;

static int section_extra(const LoadState *s, const char *section)
{
    const char *const *e;
    for (e = s->extra; e && *e; e++)
        if (strcmp(*e, section) == 0)
            return 1;
    return 0;
}

static int section_known(const LoadState *s, const char *section)
{
    int i;
    if (section_extra(s, section))
        return 1;
    for (i = 0; i < robot_param_field_count; i++)
        if (strcmp(robot_param_fields[i].section, section) == 0)
            return 1;
    return 0;
}

/* A "[name]" header line: inih takes the text up to the first ']' as it stands. */
static void check_section_header(LoadState *s, const char *text)
{
    char name[64];
    int h = ini_header(text, name, sizeof name, s->path, s->line, &s->err);
    if (h < 0) {
        s->failed = 1;
    } else if (h > 0 && !section_known(s, name)) {
        parse_error_set(&s->err, PARSE_ERR_UNKNOWN, s->path, s->line, name, NULL,
                        "unknown section [%s] (known: geometry, masses, inertias, drives, "
                        "friction, limits, workspace)", name);
        s->failed = 1;
    }
}

/* The line reader inih calls: counts lines, so errors can name them, and stops at the
 * first error. Lines longer than inih's buffer are an error rather than silently split. */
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
    const RobotParamField *elsewhere = robot_param_find(NULL, name);
    int i;
    if (elsewhere) {
        parse_error_set(&s->err, PARSE_ERR_UNKNOWN, s->path, s->line, section, name,
                        "unknown key '%s' in [%s] (did you mean [%s] %s?)", name, section,
                        elsewhere->section, name);
        return;
    }
    for (i = 0; i < robot_param_field_count; i++) {
        const RobotParamField *f = &robot_param_fields[i];
        if (strcasecmp(f->name, name) == 0) {
            parse_error_set(&s->err, PARSE_ERR_UNKNOWN, s->path, s->line, section, name,
                            "unknown key '%s' in [%s] (did you mean [%s] %s?)", name,
                            section, f->section, f->name);
            return;
        }
    }
    parse_error_set(&s->err, PARSE_ERR_UNKNOWN, s->path, s->line, section, name,
                    "unknown key '%s' in [%s]", name, section);
}

static int on_key(void *user, const char *section, const char *name, const char *value)
{
    LoadState *s = user;
    const RobotParamField *f;
    int idx;
    double v;

    if (s->failed)
        return 1;
    if (section[0] == '\0') {
        parse_error_set(&s->err, PARSE_ERR_SYNTAX, s->path, s->line, NULL, name,
                        "key '%s' before any [section]", name);
        s->failed = 1;
        return 1;
    }
    if (section_extra(s, section))
        return 1; /* the caller's section */
    f = robot_param_find(section, name);
    if (!f) {
        unknown_key(s, section, name);
        s->failed = 1;
        return 1;
    }
    idx = (int)(f - robot_param_fields);
    if (s->set_on_line[idx]) {
        parse_error_set(&s->err, PARSE_ERR_DUPLICATE, s->path, s->line, f->section, f->name,
                        "duplicate key (first set on line %d)", s->set_on_line[idx]);
        s->failed = 1;
    } else if (parse_finite_number(value, &v) != 0) {
        parse_error_set(&s->err, PARSE_ERR_VALUE, s->path, s->line, f->section, f->name,
                        "'%.60s' is not a finite number", value);
        s->failed = 1;
    } else {
        *robot_param_ref(&s->work, f) = v;
        s->set_on_line[idx] = s->line;
    }
    return 1;
}

/* A validation error names a field; when the file set that field, it is on that line. */
static void add_line_of_field(const LoadState *s, ParseError *err)
{
    const RobotParamField *f = robot_param_find(err->section, err->key);
    snprintf(err->file, sizeof(err->file), "%s", s->path);
    if (f && s->set_on_line[f - robot_param_fields])
        err->line = s->set_on_line[f - robot_param_fields];
}

static int parse_file(LoadState *s, const char *path)
{
    int rc;
    /* Indented lines are ordinary keys here, not continuations of the previous value; the
     * line buffer is inih's default (another reader in the process may have changed it). */
    ini_allow_multiline = false;
    ini_use_stack = true;
    ini_max_line = INI_MAX_LINE;
    rc = ini_parse_stream(read_line, s, on_key, s);
    if (ferror(s->file)) {
        parse_error_set(&s->err, PARSE_ERR_IO, path, s->line, NULL, NULL, "cannot read %s: %s",
                        path, strerror(errno));
        return -1;
    }
    if (rc > 0 && (!s->failed || rc < s->err.line)) {
        parse_error_set(&s->err, PARSE_ERR_SYNTAX, path, rc, NULL, NULL,
                        "syntax error, expected '[section]' or 'name = value'");
        return -1;
    }
    if (rc < 0 && !s->failed) {
        parse_error_set(&s->err, PARSE_ERR_IO, path, 0, NULL, NULL,
                        "cannot parse %s (out of memory)", path);
        return -1;
    }
    return s->failed ? -1 : 0;
}

int robot_param_load(const char *path, RobotParameter *param, ParseError *err)
{
    return robot_param_load_sections(path, param, NULL, err);
}

int robot_param_load_sections(const char *path, RobotParameter *param,
                              const char *const *extra, ParseError *err)
{
    LoadState s;
    int rc;

    if (robot_param_field_count > PARAM_FILE_MAX_FIELDS) {
        parse_error_set(err, PARSE_ERR_LIMIT, path, 0, NULL, NULL,
                        "parameter table larger than PARAM_FILE_MAX_FIELDS");
        return -1;
    }
    memset(&s, 0, sizeof(s));
    s.next_line = 1;
    s.path = path;
    s.work = *param;
    s.extra = extra;
    s.file = ini_open_regular(path, err);
    if (!s.file)
        return -1;
    rc = parse_file(&s, path);
    fclose(s.file);
    if (rc != 0) {
        if (err)
            *err = s.err;
        return -1;
    }
    if (robot_param_validate(&s.work, err) != 0) {
        if (err)
            add_line_of_field(&s, err);
        return -1;
    }
    *param = s.work;
    return 0;
}

/* --- writing --------------------------------------------------------------------- */

/* The shortest of %.15g..%.17g that reads back to the same bits: "0.2", not
 * "0.20000000000000001", and still exact (17 significant digits always are). */
static void format_exact(double v, char *buf, size_t n)
{
    int prec;
    for (prec = 15; prec < 17; prec++) {
        double back;
        snprintf(buf, n, "%.*g", prec, v);
        back = strtod(buf, NULL);
        if (memcmp(&back, &v, sizeof(v)) == 0)
            return;
    }
    snprintf(buf, n, "%.17g", v);
}

static int write_params(FILE *f, const RobotParameter *param)
{
    const char *section = "";
    char num[40];
    int i;

    if (fprintf(f, "; Delta robot parameter set (shared/MODEL.md), SI units.\n"
                   "; Sections and names as in robot_param_fields[]; a field left out keeps "
                   "its current value.\n"
                   "; Every value is written so that it reads back bit-exactly.\n") < 0)
        return -1;
    for (i = 0; i < robot_param_field_count; i++) {
        const RobotParamField *fd = &robot_param_fields[i];
        if (strcmp(fd->section, section) != 0) {
            section = fd->section;
            if (fprintf(f, "\n[%s]\n", section) < 0)
                return -1;
        }
        format_exact(robot_param_get(param, fd), num, sizeof(num));
        if (fprintf(f, "; %s [%s]\n%s = %s\n", fd->help, fd->unit, fd->name, num) < 0)
            return -1;
    }
    return 0;
}

/* The text is made in memory, then common/atomic_file.h replaces PATH with it (exclusive
 * temporary in the target's folder, mode kept, a symlink written through, a FIFO, folder or
 * device refused, stale temporaries of killed saves removed). */
int robot_param_save(const char *path, const RobotParameter *param, ParseError *err)
{
    char why[PARSE_ERROR_REASON_MAX];
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    int bad;

    if (!f) {
        parse_error_set(err, PARSE_ERR_IO, path, 0, NULL, NULL, "cannot save %s: %s", path,
                        strerror(errno));
        return -1;
    }
    bad = write_params(f, param) != 0;
    bad = fclose(f) != 0 || bad;
    if (bad) {
        free(text);
        parse_error_set(err, PARSE_ERR_IO, path, 0, NULL, NULL, "cannot save %s: out of memory",
                        path);
        return -1;
    }
    bad = atomic_file_replace(path, text, len, why, sizeof why) != 0;
    free(text);
    if (bad) {
        parse_error_set(err, PARSE_ERR_IO, path, 0, NULL, NULL, "%s", why);
        return -1;
    }
    parse_error_set(err, PARSE_OK, path, 0, NULL, NULL, "ok");
    return 0;
}
