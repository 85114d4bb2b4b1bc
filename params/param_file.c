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

/* After a header's ']': only blanks or a comment. */
static int header_rest_empty(const char *rest)
{
    while (*rest == ' ' || *rest == '\t' || *rest == '\r' || *rest == '\n')
        rest++;
    return *rest == '\0' || *rest == ';' || *rest == '#';
}

/* A "[name]" header line: inih takes the text up to the first ']' as it stands. */
static void check_section_header(LoadState *s, const char *text)
{
    char name[64];
    const char *end;
    size_t n;
    while (*text == ' ' || *text == '\t')
        text++;
    if (*text != '[' || (end = strchr(text, ']')) == NULL)
        return; /* not a header, or a malformed one that inih reports */
    if (!header_rest_empty(end + 1)) {
        /* inih would take "[masses] MassLoad = 0.3" as the header alone and drop the key. */
        parse_error_set(&s->err, PARSE_ERR_SYNTAX, s->path, s->line, NULL, NULL,
                        "text after the section header: one '[section]' or 'name = value' "
                        "per line");
        s->failed = 1;
        return;
    }
    n = (size_t)(end - text - 1);
    if (n >= sizeof(name))
        n = sizeof(name) - 1;
    memcpy(name, text + 1, n);
    name[n] = '\0';
    if (!section_known(s, name)) {
        parse_error_set(&s->err, PARSE_ERR_UNKNOWN, s->path, s->line, name, NULL,
                        "unknown section [%s] (known: geometry, masses, inertias, drives, "
                        "friction, limits, workspace)", name);
        s->failed = 1;
    }
}

/* One line into str (at most num - 1 bytes and the NUL), as fgets, but byte by byte so that
 * what fgets would hide is an error naming the line: a NUL byte (inih would end the line
 * there and drop the rest) and a carriage return not followed by a line feed (a file with
 * old Mac line ends would be one long line whose keys inih silently drops). Returns the
 * number of bytes, -1 at the end of the file, -2 on such an error (s->err set). */
static int get_line(LoadState *s, char *str, int num)
{
    int n = 0, c = EOF;
    while (n < num - 1 && (c = getc(s->file)) != EOF) {
        if (c == '\0') {
            parse_error_set(&s->err, PARSE_ERR_SYNTAX, s->path, s->next_line, NULL, NULL,
                            "a NUL byte in the line (not a text file?)");
            return -2;
        }
        if (c == '\r') {
            int next = getc(s->file);
            if (next != '\n') {
                parse_error_set(&s->err, PARSE_ERR_SYNTAX, s->path, s->next_line, NULL, NULL,
                                "a carriage return without a line feed: lines must end in "
                                "LF or CR LF");
                return -2;
            }
            c = '\n'; /* CR LF reads as LF */
        }
        str[n++] = (char)c;
        if (c == '\n')
            break;
    }
    str[n] = '\0';
    return (n == 0 && c == EOF) ? -1 : n;
}

/* The line reader inih calls: counts lines, so errors can name them, and stops at the
 * first error. Lines longer than inih's buffer are an error rather than silently split. */
static char *read_line(char *str, int num, void *stream)
{
    LoadState *s = stream;
    int n;
    if (s->failed)
        return NULL;
    n = get_line(s, str, num);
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

/* Strict: the whole value must be one finite number (strtod, nothing after it). */
static int parse_number(const char *text, double *out)
{
    char *end;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(v))
        return -1;
    *out = v;
    return 0;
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
    } else if (parse_number(value, &v) != 0) {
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

/* Opens PATH for reading only if it is a regular file: a FIFO would block the reader for
 * ever, a directory or device is no parameter file. The open does not block (O_NONBLOCK),
 * the check is on the file opened (fstat, no race with a rename), then reads block again. */
static const char *file_kind(mode_t m)
{
    return S_ISDIR(m) ? "a directory" : S_ISFIFO(m) ? "a FIFO" : S_ISCHR(m) ? "a character device"
         : S_ISBLK(m) ? "a block device" : S_ISSOCK(m) ? "a socket" : "not a regular file";
}

static FILE *open_regular(const char *path, ParseError *err)
{
    struct stat st;
    FILE *f;
    int fd = open(path, O_RDONLY | O_NONBLOCK);
    if (fd < 0) {
        parse_error_set(err, PARSE_ERR_IO, path, 0, NULL, NULL, "cannot open %s: %s", path,
                        strerror(errno));
        return NULL;
    }
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        parse_error_set(err, PARSE_ERR_IO, path, 0, NULL, NULL, "%s: not a regular file (%s)",
                        path, file_kind(st.st_mode));
        close(fd);
        return NULL;
    }
    if (fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK) != 0 || !(f = fdopen(fd, "r"))) {
        parse_error_set(err, PARSE_ERR_IO, path, 0, NULL, NULL, "cannot open %s: %s", path,
                        strerror(errno));
        close(fd);
        return NULL;
    }
    return f;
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
    s.file = open_regular(path, err);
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
