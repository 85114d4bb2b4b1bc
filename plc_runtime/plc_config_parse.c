/* plc_config_parse.c -- reads the task configuration file with libinih. The line reader
 * handed to inih counts lines, cuts '#'/';' comments and takes the section headers itself
 * (so empty and repeated sections are seen); inih splits and trims 'key = value'. Checks
 * that need the whole file (tick multiples, programs in no class) run after the last line.
 * Every refusal is a ParseError (file, line, section, key, code, reason). */
#include "plc_runtime/plc_config.h"

#include "common/finite_number.h"
#include "common/ini_lines.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <ini.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define PLC_CONFIG_MAX_KEYS 32 /* distinct keys remembered per section (duplicate check) */

typedef enum {
    SEC_NONE, SEC_SYSTEM, SEC_CLASS, SEC_PROGRAM, SEC_FAULT, SEC_IO, SEC_FORCE, SEC_SERVICE
} SectionKind;

typedef struct Parser {
    PlcConfig *cfg;
    const char *source;
    const char *text;       /* the text being read, when a string (then file reads it) */
    FILE *file;             /* what the line reader reads */
    long bytes;             /* read so far from file */
    int line;               /* line last handed to inih */
    int failed;
    SectionKind sec;
    int index;              /* class index, program index or fault index */
    char section[PARSE_ERROR_NAME_MAX]; /* current section as written: "class 1", "fault" */
    char seen[PLC_CONFIG_MAX_KEYS][24]; /* keys seen in the current section */
    int nseen;
    int system_seen;
    int program_section_seen[PLC_MAX_PROGRAMS];
    char cost_table[512];   /* [system] cost_table as given, "" if none */
    int cost_table_line;
    ParseError *err;
} Parser;

static int fail(Parser *p, ParseErrorCode code, int line, const char *section, const char *key,
                const char *fmt, ...) PARSE_PRINTF(6, 7);
static int fail(Parser *p, ParseErrorCode code, int line, const char *section, const char *key,
                const char *fmt, ...)
{
    char reason[PARSE_ERROR_REASON_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(reason, sizeof reason, fmt, ap);
    va_end(ap);
    parse_error_set(p->err, code, p->source, line, section, key, "%s", reason);
    p->failed = 1;
    return -1;
}

/* In the current section, on the current line. */
#define FAIL(p, code, key, ...) fail((p), (code), (p)->line, (p)->section, (key), __VA_ARGS__)

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

/* --- sections (taken by the line reader, in file order) -------------------------------- */

/* [class N]: its fields start as "missing" (-1), checked after the last line. */
static int section_class(Parser *p, char *number)
{
    char *end;
    long n = strtol(number, &end, 10);
    if (*trim(end) != '\0' || n < 1 || n > PLC_CLASS_COUNT)
        return FAIL(p, PARSE_ERR_VALUE, NULL, "task class must be 1..%d in [class N]",
                    PLC_CLASS_COUNT);
    PlcClassCfg *k = &p->cfg->cls[n - 1];
    if (k->defined)
        return FAIL(p, PARSE_ERR_DUPLICATE, NULL, "duplicate section [class %ld] (first on line %d)",
                    n, k->line);
    k->defined = 1;
    k->line = p->line;
    k->cycle_ns = -1;
    k->tolerance_ns = -1;
    p->sec = SEC_CLASS;
    p->index = (int)n - 1;
    return 0;
}

/* [program NAME]: the program may already be known from a class's list (or later be). */
static int section_program(Parser *p, const char *pname)
{
    if (!plc_valid_program_name(pname))
        return FAIL(p, PARSE_ERR_VALUE, NULL, "bad program name '%s' (1..%d chars of A-Z a-z 0-9 _)",
                    pname, PLC_PROGRAM_NAME_MAX - 1);
    int i = plc_config_add_program(p->cfg, pname);
    if (i < 0)
        return FAIL(p, PARSE_ERR_LIMIT, NULL, "too many programs (at most %d)", PLC_MAX_PROGRAMS);
    if (p->program_section_seen[i])
        return FAIL(p, PARSE_ERR_DUPLICATE, NULL, "duplicate section [program %s] (first on line %d)",
                    pname, p->program_section_seen[i]);
    p->program_section_seen[i] = p->line;
    p->cfg->program[i].line = p->line;
    p->sec = SEC_PROGRAM;
    p->index = i;
    return 0;
}

/* [fault]: repeatable; its fields start as "missing", checked after the last line. */
static int section_fault(Parser *p)
{
    if (p->cfg->nfaults >= PLC_MAX_FAULTS)
        return FAIL(p, PARSE_ERR_LIMIT, NULL, "too many [fault] sections (at most %d)",
                    PLC_MAX_FAULTS);
    PlcFault *f = &p->cfg->fault[p->cfg->nfaults];
    memset(f, 0, sizeof *f);
    f->program = -1;
    f->extra_ns = -1;
    f->line = p->line;
    p->index = p->cfg->nfaults++;
    p->sec = SEC_FAULT;
    return 0;
}

/* [io]: the I/O driver; once. */
static int section_io(Parser *p)
{
    PlcIoCfg *io = &p->cfg->io;
    if (io->defined)
        return FAIL(p, PARSE_ERR_DUPLICATE, NULL, "duplicate section [io] (first on line %d)",
                    io->line);
    io->defined = 1;
    io->line = p->line;
    p->sec = SEC_IO;
    return 0;
}

/* [service NAME]: a runtime service; each at most once. */
static int section_service(Parser *p, const char *name)
{
    PlcConfig *cfg = p->cfg;
    if (!plc_valid_program_name(name))
        return FAIL(p, PARSE_ERR_VALUE, NULL, "bad service name '%s' (1..%d chars of A-Z a-z "
                    "0-9 _)", name, PLC_PROGRAM_NAME_MAX - 1);
    for (int i = 0; i < cfg->nservices; i++)
        if (strcmp(cfg->service[i].name, name) == 0)
            return FAIL(p, PARSE_ERR_DUPLICATE, NULL, "duplicate section [service %s] (first on "
                        "line %d)", name, cfg->service[i].line);
    if (cfg->nservices >= PLC_MAX_SERVICES)
        return FAIL(p, PARSE_ERR_LIMIT, NULL, "too many [service] sections (at most %d)",
                    PLC_MAX_SERVICES);
    PlcServiceCfg *sv = &cfg->service[cfg->nservices];
    memset(sv, 0, sizeof *sv);
    sv->line = p->line;
    snprintf(sv->name, sizeof sv->name, "%s", name);
    p->index = cfg->nservices++;
    p->sec = SEC_SERVICE;
    return 0;
}

/* [force]: which variables a client may force; once (plc_config.h, PlcForceCfg). */
static int section_force(Parser *p)
{
    PlcForceCfg *fc = &p->cfg->force;
    if (fc->defined)
        return FAIL(p, PARSE_ERR_DUPLICATE, NULL, "duplicate section [force] (first on line %d)",
                    fc->line);
    fc->defined = 1;
    fc->line = p->line;
    p->sec = SEC_FORCE;
    return 0;
}

/* A pattern's characters: those of variable names and paths, and the wildcards. */
static int valid_force_pattern(const char *s)
{
    if (!*s || strlen(s) >= PLC_FORCE_PATTERN_MAX)
        return 0;
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && !strchr("_.[]*?", *s))
            return 0;
    return 1;
}

/* [force]: allow = PATTERN[, PATTERN...]; nothing else. */
static int force_key(Parser *p, const char *key, const char *value)
{
    PlcForceCfg *fc = &p->cfg->force;
    if (strcmp(key, "allow") != 0)
        return FAIL(p, PARSE_ERR_UNKNOWN, key, "unknown key '%s' in [force] (allow)", key);
    char val[PLC_CONFIG_LINE_MAX + 1];
    snprintf(val, sizeof val, "%s", value);
    for (char *tok = strtok(val, ", \t"); tok; tok = strtok(NULL, ", \t")) {
        if (!valid_force_pattern(tok))
            return FAIL(p, PARSE_ERR_VALUE, key, "bad pattern '%s' in [force] allow (1..%d "
                        "characters of A-Z a-z 0-9 _ . [ ] and the wildcards * ?)", tok,
                        PLC_FORCE_PATTERN_MAX - 1);
        if (fc->npatterns >= PLC_FORCE_PATTERNS_MAX)
            return FAIL(p, PARSE_ERR_LIMIT, key, "too many patterns in [force] allow (at most %d)",
                        PLC_FORCE_PATTERNS_MAX);
        snprintf(fc->pattern[fc->npatterns++], PLC_FORCE_PATTERN_MAX, "%s", tok);
    }
    if (fc->npatterns == 0)
        return FAIL(p, PARSE_ERR_VALUE, key, "no pattern in [force] allow");
    return 0;
}

/* [force] without allow would allow nothing: a mistake, said. */
static int check_force(Parser *p)
{
    const PlcForceCfg *fc = &p->cfg->force;
    if (fc->defined && fc->npatterns == 0)
        return fail(p, PARSE_ERR_MISSING, fc->line, "force", "allow",
                    "missing field 'allow' in [force]");
    return 0;
}

/* A line that starts with '[' (comment already cut, trimmed). */
static int parse_section(Parser *p, char *head)
{
    char *close = strchr(head, ']');
    p->sec = SEC_NONE; /* keys after a refused header belong to no section */
    p->section[0] = '\0';
    if (!close || trim(close + 1)[0] != '\0')
        return FAIL(p, PARSE_ERR_SYNTAX, NULL, "malformed section header (expected [name])");
    *close = '\0';
    char *name = trim(head + 1);
    snprintf(p->section, sizeof p->section, "%s", name);
    p->nseen = 0;
    if (strcmp(name, "system") == 0) {
        if (p->system_seen)
            return FAIL(p, PARSE_ERR_DUPLICATE, NULL, "duplicate section [system] (first on line %d)",
                        p->system_seen);
        p->system_seen = p->line;
        p->sec = SEC_SYSTEM;
        return 0;
    }
    if (strncmp(name, "class", 5) == 0 && isspace((unsigned char)name[5]))
        return section_class(p, name + 5);
    if (strncmp(name, "program", 7) == 0 && isspace((unsigned char)name[7]))
        return section_program(p, trim(name + 7));
    if (strcmp(name, "fault") == 0)
        return section_fault(p);
    if (strcmp(name, "io") == 0)
        return section_io(p);
    if (strcmp(name, "force") == 0)
        return section_force(p);
    if (strncmp(name, "service", 7) == 0 && isspace((unsigned char)name[7]))
        return section_service(p, trim(name + 7));
    return FAIL(p, PARSE_ERR_UNKNOWN, NULL, "unknown section [%s] (expected system, class N, "
                "program NAME, fault, io, force, service NAME)", name);
}

/* --- the line reader inih calls ------------------------------------------------------------ */

/* One whole line into str (num bytes, at least PLC_CONFIG_LINE_MAX + 2 as set in
 * run_parser), read by common/ini_lines.h as the parameter file and the drive table are (a
 * NUL byte, a CR without LF and text after a section header refused naming the line, CR LF
 * an ordinary line end): the comment cut, a section header taken here and handed on blank,
 * a key line checked to have '=' before any ':' (inih would split at either). NULL at the
 * end of the text or after an error. */
static char *read_line(char *str, int num, void *stream)
{
    Parser *p = stream;
    char name[PARSE_ERROR_NAME_MAX];
    if (p->failed)
        return NULL;
    int n = ini_get_line(p->file, str, PLC_CONFIG_LINE_MAX + 2 < num ? PLC_CONFIG_LINE_MAX + 2 : num,
                         p->source, p->line + 1, p->err);
    if (n == -2) {
        p->failed = 1;
        return NULL;
    }
    if (n == -1)
        return NULL;
    p->line++;
    p->bytes += n;
    int ended = str[n - 1] == '\n';
    if (n - ended > PLC_CONFIG_LINE_MAX || (!ended && n >= num - 1)) {
        return FAIL(p, PARSE_ERR_SYNTAX, NULL, "line too long (at most %d characters)",
                    PLC_CONFIG_LINE_MAX), NULL;
    }
    if (!p->text && p->bytes > PLC_CONFIG_FILE_MAX)
        return fail(p, PARSE_ERR_IO, 0, NULL, NULL, "file larger than %d bytes",
                    PLC_CONFIG_FILE_MAX), NULL;
    str[n - ended] = '\0';
    char *hash = strpbrk(str, "#;");
    if (ini_header(str, name, sizeof name, p->source, p->line, p->err) < 0) {
        p->failed = 1;   /* "[class 1] cycle = 1 ms": inih would drop the key */
        return NULL;
    }
    if (hash)
        *hash = '\0';
    char *s = trim(str);
    if (*s == '[') {
        if (parse_section(p, s) != 0)
            return NULL;
        str[0] = '\0';
    } else if (*s != '\0') {
        char *eq = strchr(s, '='), *colon = strchr(s, ':');
        if (!eq || (colon && colon < eq))
            return FAIL(p, PARSE_ERR_SYNTAX, NULL, "expected 'key = value' or '[section]'"), NULL;
    }
    strcat(str, "\n");
    return str;
}

/* --- values ---------------------------------------------------------------------------- */

static int get_duration(Parser *p, const char *key, const char *val, int64_t *out)
{
    if (plc_parse_duration(val, out) != 0)
        return FAIL(p, PARSE_ERR_VALUE, key, "bad duration '%s' for '%s' (a number with unit ns, "
                    "us, ms or s, at most 10000000 s)", val, key);
    return 0;
}

static int get_int(Parser *p, const char *key, const char *val, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(val, &end, 10);
    if (end == val || *end != '\0' || errno != 0 || v < lo || v > hi)
        return FAIL(p, PARSE_ERR_VALUE, key, "bad value '%s' for '%s' (an integer %ld..%ld)", val,
                    key, lo, hi);
    *out = v;
    return 0;
}

static int get_double(Parser *p, const char *key, const char *val, double *out)
{
    double v = 0;
    if (parse_finite_number(val, &v) != 0 || !(v > 0) || v > PLC_FACTOR_MAX)
        return FAIL(p, PARSE_ERR_VALUE, key, "bad value '%s' for '%s' (a positive number up to %g)",
                    val, key, PLC_FACTOR_MAX);
    *out = v;
    return 0;
}

static int get_reaction(Parser *p, const char *key, const char *val, PlcReaction *out)
{
    if (plc_parse_reaction(val, out) != 0)
        return FAIL(p, PARSE_ERR_VALUE, key, "bad %s '%s' (log or service)", key, val);
    return 0;
}

/* --- keys of each section --------------------------------------------------------------- */

/* A program's instruction count: a decimal integer 0..PLC_INSTRUCTIONS_MAX. 0 or -1. */
static int get_instructions(const char *val, int64_t *out)
{
    char *end;
    errno = 0;
    long long v = strtoll(val, &end, 10);
    if (end == val || *end || errno || v < 0 || v > PLC_INSTRUCTIONS_MAX)
        return -1;
    *out = v;
    return 0;
}

static int system_key(Parser *p, const char *key, const char *val)
{
    PlcConfig *cfg = p->cfg;
    long v;
    if (strcmp(key, "tick") == 0) {
        if (get_duration(p, key, val, &cfg->tick_ns))
            return -1;
        if (cfg->tick_ns <= 0)
            return FAIL(p, PARSE_ERR_VALUE, key, "system tick must be > 0");
        return 0;
    }
    if (strcmp(key, "reaction") == 0)
        return get_reaction(p, key, val, &cfg->reaction);
    if (strcmp(key, "failure_reaction") == 0)
        return get_reaction(p, key, val, &cfg->failure_reaction);
    if (strcmp(key, "cost_model") == 0) {
        if (plc_parse_cost_model(val, &cfg->cost_model) != 0)
            return FAIL(p, PARSE_ERR_VALUE, key, "bad cost_model '%s' (fixed, measured or reported)",
                        val);
        return 0;
    }
    if (strcmp(key, "cost") == 0)
        return get_duration(p, key, val, &cfg->default_cost_ns);
    if (strcmp(key, "cpu_factor") == 0)
        return get_double(p, key, val, &cfg->cpu_factor);
    if (strcmp(key, "ns_per_instruction") == 0)
        return get_double(p, key, val, &cfg->ns_per_instruction);
    if (strcmp(key, "cost_table") == 0) {
        if (!val[0] || strlen(val) >= sizeof p->cost_table)
            return FAIL(p, PARSE_ERR_VALUE, key, "bad cost_table '%s' (a file name, < %d chars)",
                        val, (int)sizeof p->cost_table);
        snprintf(p->cost_table, sizeof p->cost_table, "%s", val);
        p->cost_table_line = p->line;
        return 0;
    }
    if (strcmp(key, "cpu") == 0 || strcmp(key, "nonrt_cpu") == 0) {
        if (get_int(p, key, val, -1, 1023, &v))
            return -1;
        *(key[0] == 'c' ? &cfg->cpu : &cfg->nonrt_cpu) = (int)v;
        return 0;
    }
    if (strcmp(key, "priority") == 0) {
        if (get_int(p, key, val, PLC_CLASS_COUNT, 99, &v))
            return -1;
        cfg->priority = (int)v;
        return 0;
    }
    return FAIL(p, PARSE_ERR_UNKNOWN, key, "unknown key '%s' in [system]", key);
}

static int class_programs(Parser *p, const char *value)
{
    PlcClassCfg *k = &p->cfg->cls[p->index];
    char val[PLC_CONFIG_LINE_MAX + 1];
    snprintf(val, sizeof val, "%s", value);
    for (char *tok = strtok(val, ", \t"); tok; tok = strtok(NULL, ", \t")) {
        if (!plc_valid_program_name(tok))
            return FAIL(p, PARSE_ERR_VALUE, "programs", "bad program name '%s' (1..%d chars of "
                        "A-Z a-z 0-9 _)", tok, PLC_PROGRAM_NAME_MAX - 1);
        int i = plc_config_add_program(p->cfg, tok);
        if (i < 0)
            return FAIL(p, PARSE_ERR_LIMIT, "programs", "too many programs (at most %d)",
                        PLC_MAX_PROGRAMS);
        PlcProgramCfg *pc = &p->cfg->program[i];
        if (pc->class_index >= 0)
            return FAIL(p, PARSE_ERR_DUPLICATE, "programs", "duplicate program '%s' (already in "
                        "class %d on line %d)", tok, pc->class_index + 1, pc->ref_line);
        if (k->nprograms >= PLC_MAX_CLASS_PROGRAMS)
            return FAIL(p, PARSE_ERR_LIMIT, "programs", "too many programs in class %d (at most %d)",
                        p->index + 1, PLC_MAX_CLASS_PROGRAMS);
        pc->class_index = p->index;
        pc->ref_line = p->line;
        k->program[k->nprograms++] = i;
    }
    return 0;
}

static int class_key(Parser *p, const char *key, const char *val)
{
    PlcClassCfg *k = &p->cfg->cls[p->index];
    long v;
    if (strcmp(key, "cycle") == 0)
        return get_duration(p, key, val, &k->cycle_ns);
    if (strcmp(key, "tolerance") == 0)
        return get_duration(p, key, val, &k->tolerance_ns);
    if (strcmp(key, "programs") == 0)
        return class_programs(p, val);
    if (strcmp(key, "cpu") == 0) {
        if (get_int(p, key, val, -1, 1023, &v))
            return -1;
        k->cpu = (int)v;
        return 0;
    }
    if (strcmp(key, "priority") == 0) {
        if (get_int(p, key, val, 1, 99, &v))
            return -1;
        k->priority = (int)v;
        return 0;
    }
    return FAIL(p, PARSE_ERR_UNKNOWN, key, "unknown key '%s' in [class %d]", key, p->index + 1);
}

static int program_key(Parser *p, const char *key, const char *val)
{
    PlcProgramCfg *pc = &p->cfg->program[p->index];
    long v;
    if (strcmp(key, "cost") == 0)
        return get_duration(p, key, val, &pc->cost_ns);
    if (strcmp(key, "instructions") == 0)
        return get_instructions(val, &pc->instructions) == 0 ? 0
             : FAIL(p, PARSE_ERR_VALUE, key, "bad instructions '%s' (a count 0..%lld)", val,
                    (long long)PLC_INSTRUCTIONS_MAX);
    pc->load.defined = 1;
    if (strcmp(key, "busy") == 0)
        return get_duration(p, key, val, &pc->load.busy_ns);
    if (strcmp(key, "jitter") == 0)
        return get_duration(p, key, val, &pc->load.jitter_ns);
    if (strcmp(key, "spike") == 0)
        return get_duration(p, key, val, &pc->load.spike_ns);
    if (strcmp(key, "spike_every") == 0) {
        if (get_int(p, key, val, 1, 2000000000L, &v))
            return -1;
        pc->load.spike_every = (uint64_t)v;
        return 0;
    }
    if (strcmp(key, "seed") == 0) {
        if (get_int(p, key, val, 0, 2000000000L, &v))
            return -1;
        pc->load.seed = (uint32_t)v;
        return 0;
    }
    return FAIL(p, PARSE_ERR_UNKNOWN, key, "unknown key '%s' in [program %s] (cost, instructions, "
                "busy, jitter, spike, spike_every, seed)", key, pc->name);
}

static int fault_key(Parser *p, const char *key, const char *val)
{
    PlcFault *f = &p->cfg->fault[p->index];
    if (strcmp(key, "program") == 0) {
        if (!plc_valid_program_name(val))
            return FAIL(p, PARSE_ERR_VALUE, key, "bad program name '%s' (1..%d chars of "
                        "A-Z a-z 0-9 _)", val, PLC_PROGRAM_NAME_MAX - 1);
        f->program = plc_config_add_program(p->cfg, val);
        if (f->program < 0)
            return FAIL(p, PARSE_ERR_LIMIT, key, "too many programs (at most %d)", PLC_MAX_PROGRAMS);
        return 0;
    }
    if (strcmp(key, "extra") == 0)
        return get_duration(p, key, val, &f->extra_ns);
    if (strcmp(key, "cycles") == 0) {
        if (plc_parse_cycles(val, &f->first, &f->last))
            return FAIL(p, PARSE_ERR_VALUE, key, "bad cycles '%s' (K or K..L, 1 <= K <= L)", val);
        return 0;
    }
    return FAIL(p, PARSE_ERR_UNKNOWN, key, "unknown key '%s' in [fault] (program, extra, cycles)",
                key);
}

/* [io]: driver = NAME; every other key is the driver's option, kept as "key=value" (its
 * value is the driver's to check when it starts). */
static int io_key(Parser *p, const char *key, const char *val)
{
    PlcIoCfg *io = &p->cfg->io;
    if (strcmp(key, "driver") == 0) {
        if (!plc_valid_program_name(val))
            return FAIL(p, PARSE_ERR_VALUE, key, "bad driver name '%s' (1..%d chars of A-Z a-z "
                        "0-9 _)", val, PLC_PROGRAM_NAME_MAX - 1);
        snprintf(io->driver, sizeof io->driver, "%s", val);
        return 0;
    }
    if (!plc_valid_program_name(key))
        return FAIL(p, PARSE_ERR_VALUE, key, "bad option name '%s' in [io] (A-Z a-z 0-9 _)", key);
    if (io->noptions >= PLC_IO_OPTIONS_MAX)
        return FAIL(p, PARSE_ERR_LIMIT, key, "too many options in [io] (at most %d)",
                    PLC_IO_OPTIONS_MAX);
    if (strlen(key) + 1 + strlen(val) >= PLC_IO_OPTION_MAX)
        return FAIL(p, PARSE_ERR_LIMIT, key, "option '%s' in [io] too long (at most %d "
                    "characters)", key, PLC_IO_OPTION_MAX - 2);
    snprintf(io->option[io->noptions++], PLC_IO_OPTION_MAX, "%s=%s", key, val);
    return 0;
}

/* [service NAME]: every key is the service's option, kept as "key=value" (its value is the
 * service's to check when it declares). */
static int service_key(Parser *p, const char *key, const char *val)
{
    PlcServiceCfg *sv = &p->cfg->service[p->index];
    if (!plc_valid_program_name(key))
        return FAIL(p, PARSE_ERR_VALUE, key, "bad option name '%s' in [service %s] (A-Z a-z "
                    "0-9 _)", key, sv->name);
    if (sv->noptions >= PLC_SERVICE_OPTIONS_MAX)
        return FAIL(p, PARSE_ERR_LIMIT, key, "too many options in [service %s] (at most %d)",
                    sv->name, PLC_SERVICE_OPTIONS_MAX);
    if (strlen(key) + 1 + strlen(val) >= PLC_IO_OPTION_MAX)
        return FAIL(p, PARSE_ERR_LIMIT, key, "option '%s' in [service %s] too long (at most %d "
                    "characters)", key, sv->name, PLC_IO_OPTION_MAX - 2);
    snprintf(sv->option[sv->noptions++], PLC_IO_OPTION_MAX, "%s=%s", key, val);
    return 0;
}

/* inih's handler: one 'key = value' (section from the reader, inih's own is not used).
 * 1 to go on, 0 after an error. */
static int on_key(void *user, const char *section, const char *key, const char *val)
{
    Parser *p = user;
    (void)section;
    if (p->failed)
        return 0;
    if (*key == '\0')
        return FAIL(p, PARSE_ERR_SYNTAX, NULL, "missing key before '='"), 0;
    if (*val == '\0')
        return FAIL(p, PARSE_ERR_VALUE, key, "missing value for '%s'", key), 0;
    if (p->sec == SEC_NONE)
        return FAIL(p, PARSE_ERR_SYNTAX, key, "'%s' outside a section", key), 0;
    for (int i = 0; i < p->nseen; i++)
        if (strcmp(p->seen[i], key) == 0)
            return FAIL(p, PARSE_ERR_DUPLICATE, key, "duplicate key '%s' in this section", key), 0;
    if (p->nseen < PLC_CONFIG_MAX_KEYS)
        snprintf(p->seen[p->nseen++], sizeof p->seen[0], "%s", key);
    int rc = -1;
    switch (p->sec) {
    case SEC_SYSTEM: rc = system_key(p, key, val); break;
    case SEC_CLASS: rc = class_key(p, key, val); break;
    case SEC_PROGRAM: rc = program_key(p, key, val); break;
    case SEC_FAULT: rc = fault_key(p, key, val); break;
    case SEC_IO: rc = io_key(p, key, val); break;
    case SEC_SERVICE: rc = service_key(p, key, val); break;
    case SEC_FORCE: rc = force_key(p, key, val); break;
    case SEC_NONE: break;
    }
    return rc == 0;
}

/* --- checks that need the whole file ------------------------------------------------------ */

/* The classes: fields, tick, priority order. */
static int check_classes(Parser *p)
{
    PlcConfig *cfg = p->cfg;
    char a[32], b[32], sec[24]; /* "class " and any int */
    int any = 0;
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        PlcClassCfg *k = &cfg->cls[c];
        if (!k->defined)
            continue;
        any = 1;
        snprintf(sec, sizeof sec, "class %d", c + 1);
        if (k->cycle_ns < 0)
            return fail(p, PARSE_ERR_MISSING, k->line, sec, "cycle",
                        "missing field 'cycle' in [class %d]", c + 1);
        if (k->tolerance_ns < 0)
            return fail(p, PARSE_ERR_MISSING, k->line, sec, "tolerance",
                        "missing field 'tolerance' in [class %d]", c + 1);
        if (k->cycle_ns == 0)
            return fail(p, PARSE_ERR_VALUE, k->line, sec, "cycle",
                        "cycle of class %d must be > 0 (a multiple of the system tick %s)", c + 1,
                        plc_format_duration(cfg->tick_ns, b, sizeof b));
        if (k->cycle_ns % cfg->tick_ns != 0)
            return fail(p, PARSE_ERR_INVALID, k->line, sec, "cycle",
                        "cycle %s of class %d is not a multiple of the system tick %s",
                        plc_format_duration(k->cycle_ns, a, sizeof a), c + 1,
                        plc_format_duration(cfg->tick_ns, b, sizeof b));
    }
    if (!any)
        return fail(p, PARSE_ERR_MISSING, p->line, NULL, NULL,
                    "no [class N] section: nothing to run");
    /* Priorities follow the class order, as the emulated scheduler assumes. (None is below
     * 1: [system] priority is at least 8 and a class's own at least 1.) */
    for (int c = 0, prev = -1; c < PLC_CLASS_COUNT; c++) {
        if (!cfg->cls[c].defined)
            continue;
        int prio = plc_config_class_priority(cfg, c);
        snprintf(sec, sizeof sec, "class %d", c + 1);
        if (prev >= 0 && prio >= plc_config_class_priority(cfg, prev))
            return fail(p, PARSE_ERR_INVALID, cfg->cls[c].line, sec, "priority",
                        "priority %d of class %d is not below the %d of class %d (task classes "
                        "are in priority order, #1 highest)", prio, c + 1,
                        plc_config_class_priority(cfg, prev), prev + 1);
        prev = c;
    }
    return 0;
}

/* The [program] sections and the [fault] sections. */
static int check_programs_and_faults(Parser *p)
{
    PlcConfig *cfg = p->cfg;
    char sec[PARSE_ERROR_NAME_MAX];
    for (int i = 0; i < cfg->nprograms; i++) {
        PlcProgramCfg *pc = &cfg->program[i];
        snprintf(sec, sizeof sec, "program %s", pc->name);
        if (pc->class_index < 0 && pc->line > 0)
            return fail(p, PARSE_ERR_INVALID, pc->line, sec, NULL,
                        "program '%s' is configured but in no task class", pc->name);
        if (pc->load.spike_ns > 0 && pc->load.spike_every == 0)
            return fail(p, PARSE_ERR_MISSING, pc->line, sec, "spike_every",
                        "'spike' without 'spike_every' in [program %s] (on which cycles?)",
                        pc->name);
    }
    for (int i = 0; i < cfg->nfaults; i++) {
        PlcFault *f = &cfg->fault[i];
        static const char *const need[] = {"program", "extra", "cycles"};
        int missing = f->program < 0 ? 0 : f->extra_ns < 0 ? 1 : f->first == 0 ? 2 : -1;
        if (missing >= 0)
            return fail(p, PARSE_ERR_MISSING, f->line, "fault", need[missing],
                        "missing field '%s' in [fault]", need[missing]);
        if (cfg->program[f->program].class_index < 0)
            return fail(p, PARSE_ERR_INVALID, f->line, "fault", "program",
                        "fault program '%s' is in no task class", cfg->program[f->program].name);
    }
    return 0;
}

/* [io]: a driver named, and the bus cycle it runs at (class #1's) defined. */
static int check_io(Parser *p)
{
    const PlcIoCfg *io = &p->cfg->io;
    if (!io->defined)
        return 0;
    if (!io->driver[0])
        return fail(p, PARSE_ERR_MISSING, io->line, "io", "driver", "missing field 'driver' in [io]");
    if (!p->cfg->cls[0].defined)
        return fail(p, PARSE_ERR_INVALID, io->line, "io", "driver", "[io] needs [class 1]: the "
                    "bus cycle is task class #1's cycle");
    return 0;
}

/* --- the cost table ([system] cost_table = FILE) ---------------------------------------- */

/* The file (plc_runtime/README.md, "Measured costs"): one [instructions] section of
 * `PROGRAM = N` lines, the measured worst-case instructions of one cycle of each program
 * (tasks/costs.cfg, written by `make bench-costs`). It may name programs the layout does
 * not run (one table serves several layouts); a program with its own cost or instructions
 * keeps them. */
#define COST_TABLE_ENTRIES_MAX 256  /* programs one cost table names (several layouts') */

typedef struct CostTable {
    Parser *p;
    const char *path;
    FILE *f;
    int lineno;             /* line last handed to inih (this inih gives the handler none) */
    int failed;
    int nseen;              /* the entries so far: a second one for a program is refused,
                             * as the task table and the parameter file refuse a key twice */
    char seen[COST_TABLE_ENTRIES_MAX][PLC_PROGRAM_NAME_MAX];
    int seen_line[COST_TABLE_ENTRIES_MAX];
} CostTable;

static char *cost_table_line(char *buf, int n, void *user)
{
    CostTable *t = user;
    char name[PARSE_ERROR_NAME_MAX];
    if (t->failed)
        return NULL;
    int r = ini_get_line(t->f, buf, n, t->path, t->lineno + 1, t->p->err);
    if (r == -2 || (r > 0 && ini_header(buf, name, sizeof name, t->path, t->lineno + 1,
                                        t->p->err) < 0)) {
        t->failed = 1;   /* the reason (common/ini_lines.h) names the cost table's line */
        return NULL;
    }
    if (r == -1)
        return NULL;
    char *c = strpbrk(buf, "#;"); /* comments anywhere on a line, as in the task table */
    if (c)
        strcpy(c, "\n");
    t->lineno++;
    return buf;
}

static int cost_table_key(void *user, const char *section, const char *key, const char *val)
{
    CostTable *t = user;
    int lineno = t->lineno;
    int64_t n;
    if (strcmp(section, "instructions") != 0) {
        parse_error_set(t->p->err, PARSE_ERR_UNKNOWN, t->path, lineno, section, key,
                        "unknown section [%s] in the cost table (expected [instructions])", section);
        t->failed = 1;
        return 0;
    }
    if (!plc_valid_program_name(key) || get_instructions(val, &n) != 0) {
        parse_error_set(t->p->err, PARSE_ERR_VALUE, t->path, lineno, section, key,
                        "bad cost table line '%s = %s' (PROGRAM = instructions 0..%lld)", key, val,
                        (long long)PLC_INSTRUCTIONS_MAX);
        t->failed = 1;
        return 0;
    }
    for (int k = 0; k < t->nseen; k++)
        if (strcmp(t->seen[k], key) == 0) {
            parse_error_set(t->p->err, PARSE_ERR_DUPLICATE, t->path, lineno, section, key,
                            "duplicate entry '%s' in the cost table (first on line %d)", key,
                            t->seen_line[k]);
            t->failed = 1;
            return 0;
        }
    if (t->nseen == COST_TABLE_ENTRIES_MAX) {
        parse_error_set(t->p->err, PARSE_ERR_LIMIT, t->path, lineno, section, key,
                        "more than %d entries in the cost table", COST_TABLE_ENTRIES_MAX);
        t->failed = 1;
        return 0;
    }
    snprintf(t->seen[t->nseen], sizeof t->seen[0], "%s", key);
    t->seen_line[t->nseen++] = lineno;
    int i = plc_config_find_program(t->p->cfg, key);
    PlcProgramCfg *pc = i >= 0 ? &t->p->cfg->program[i] : NULL;
    if (pc && pc->cost_ns < 0 && pc->instructions < 0 && !pc->load.defined)
        pc->instructions = n;
    return 1;
}

/* Relative to the folder of the table that names it, so an installed pair works anywhere. */
static int load_cost_table(Parser *p)
{
    char path[1024];
    const char *slash = strrchr(p->source, '/');
    if (!p->cost_table[0])
        return 0;
    if (p->cost_table[0] == '/' || !slash)
        snprintf(path, sizeof path, "%s", p->cost_table);
    else
        snprintf(path, sizeof path, "%.*s/%s", (int)(slash - p->source), p->source, p->cost_table);
    const char *kind; /* a FIFO named there must not block the start: common/regular_file.h */
    int fd = regular_file_open(path, &kind);
    FILE *f = fd >= 0 ? fdopen(fd, "r") : NULL;
    if (!f) {
        int e = errno;
        if (fd >= 0)
            close(fd);
        if (kind)
            return fail(p, PARSE_ERR_IO, p->cost_table_line, "system", "cost_table",
                        "cost_table %s: not a regular file (%s)", path, kind);
        return fail(p, PARSE_ERR_IO, p->cost_table_line, "system", "cost_table",
                    "cost_table %s: cannot open: %s", path, strerror(e));
    }
    snprintf(p->cfg->cost_table_file, sizeof p->cfg->cost_table_file, "%s", path);
    CostTable t;
    memset(&t, 0, sizeof t);
    t.p = p;
    t.path = path;
    t.f = f;
    int rc = ini_parse_stream(cost_table_line, &t, cost_table_key, &t);
    fclose(f);
    if (t.failed) {
        p->failed = 1;
        return -1;
    }
    if (rc != 0)
        return fail(p, PARSE_ERR_SYNTAX, p->cost_table_line, "system", "cost_table",
                    "cost_table %s: line %d: expected 'PROGRAM = instructions'", path, rc);
    return 0;
}

/* --- entry points ------------------------------------------------------------------------ */

static int run_parser(Parser *p)
{
    /* libinih's run-time options (Debian builds it with them): one logical line per line, a
     * buffer for the longest line the format allows, stop at the first error. */
    ini_allow_multiline = false;
    ini_use_stack = true;
    ini_max_line = PLC_CONFIG_LINE_MAX + 3;
    ini_stop_on_first_error = true;
    int rc = ini_parse_stream(read_line, p, on_key, p);
    if (p->failed)
        return -1;
    if (p->file && ferror(p->file))
        return fail(p, PARSE_ERR_IO, 0, NULL, NULL, "cannot read: %s", strerror(errno));
    if (rc != 0) /* the reader lets through only lines inih accepts; kept for safety */
        return fail(p, PARSE_ERR_SYNTAX, rc > 0 ? rc : p->line, NULL, NULL,
                    "expected 'key = value' or '[section]'");
    p->section[0] = '\0';
    if (check_classes(p) != 0 || check_programs_and_faults(p) != 0)
        return -1;
    if (check_io(p) != 0 || check_force(p) != 0)
        return -1;
    return load_cost_table(p);
}

static void parser_init(Parser *p, PlcConfig *cfg, const char *source, ParseError *err)
{
    plc_config_clear(cfg);
    snprintf(cfg->source, sizeof cfg->source, "%s", source);
    memset(p, 0, sizeof *p);
    p->cfg = cfg;
    p->source = source;
    p->err = err;
    parse_error_set(err, PARSE_OK, source, 0, NULL, NULL, "ok");
}

int plc_config_parse_string(PlcConfig *cfg, const char *text, const char *source, ParseError *err)
{
    Parser p;
    parser_init(&p, cfg, source, err);
    p.text = text;
    /* The same reader as a file's (common/ini_lines.h reads a FILE). */
    p.file = fmemopen((void *)text, strlen(text), "r");
    if (!p.file)
        return fail(&p, PARSE_ERR_IO, 0, NULL, NULL, "cannot read: %s", strerror(errno));
    int rc = run_parser(&p);
    fclose(p.file);
    return rc;
}

/* What a path that is not a regular file is, for the refusal. */
static const char *file_kind(mode_t m)
{
    return S_ISDIR(m) ? "a directory" : S_ISFIFO(m) ? "a FIFO" : S_ISSOCK(m) ? "a socket"
         : S_ISCHR(m) || S_ISBLK(m) ? "a device" : "not a plain file";
}

int plc_config_parse_file(PlcConfig *cfg, const char *path, ParseError *err)
{
    Parser p;
    struct stat st;
    parser_init(&p, cfg, path, err);
    /* O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below. */
    int fd = open(path, O_RDONLY | O_NONBLOCK);
    if (fd < 0)
        return fail(&p, PARSE_ERR_IO, 0, NULL, NULL, "cannot open: %s", strerror(errno));
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return fail(&p, PARSE_ERR_IO, 0, NULL, NULL, "cannot read: %s", strerror(e));
    }
    if (!S_ISREG(st.st_mode) || st.st_size > PLC_CONFIG_FILE_MAX) {
        close(fd);
        if (!S_ISREG(st.st_mode))
            return fail(&p, PARSE_ERR_IO, 0, NULL, NULL, "not a regular file (%s)",
                        file_kind(st.st_mode));
        return fail(&p, PARSE_ERR_IO, 0, NULL, NULL, "file larger than %d bytes",
                    PLC_CONFIG_FILE_MAX);
    }
    p.file = fdopen(fd, "r");
    if (!p.file) {
        int e = errno;
        close(fd);
        return fail(&p, PARSE_ERR_IO, 0, NULL, NULL, "cannot read: %s", strerror(e));
    }
    int rc = run_parser(&p);
    fclose(p.file);
    return rc;
}
