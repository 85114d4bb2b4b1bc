/* plc_config.c -- reads and writes the task configuration file and holds the shipped
 * default (Figure 8.1). The parser is line based so every error names its line; checks that
 * need the whole file (tick multiples, programs in no class) run after the last line. */
#include "plc_runtime/plc_config.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define MS 1000000LL
#define US 1000LL

/* Figure 8.1: cycle times of the eight task classes and the programs of #1, #3, #5. */
static const int64_t FIG81_CYCLE_NS[PLC_CLASS_COUNT] = {
    400 * US, 3200 * US, 3200 * US, 100 * MS, 62400 * US, 500 * MS, 1000 * MS, 500 * MS};
static const char *const FIG81_CLASS1[] = {"AxisConfig", "Main1",   "Axis_00",   "Axis_01",
                                           "Axis_02",    "Jacobian1", "Initial", "ErrorHandling"};

static int add_program(PlcConfig *cfg, const char *name)
{
    int i = plc_config_find_program(cfg, name);
    if (i >= 0)
        return i;
    if (cfg->nprograms >= PLC_MAX_PROGRAMS)
        return -1;
    PlcProgramCfg *p = &cfg->program[cfg->nprograms];
    memset(p, 0, sizeof *p);
    snprintf(p->name, sizeof p->name, "%s", name);
    p->cost_ns = -1;
    p->class_index = -1;
    return cfg->nprograms++;
}

static void class_append(PlcConfig *cfg, int c, const char *name)
{
    PlcClassCfg *k = &cfg->cls[c];
    int i = add_program(cfg, name);
    cfg->program[i].class_index = c;
    k->program[k->nprograms++] = i;
}

static void config_clear(PlcConfig *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->tick_ns = 400 * US;
    cfg->reaction = PLC_REACT_SERVICE;     /* Automation Runtime's answer to a violation */
    cfg->cost_model = PLC_COST_REPORTED;   /* deterministic: reported, else fixed */
    cfg->default_cost_ns = 10 * US;
    cfg->cpu_factor = 15.0;                /* README: X20CP1486 vs a current x86 core */
    cfg->ns_per_instruction = 1.5;         /* README: ~0.7 instructions per cycle at 1 GHz */
    cfg->cpu = 1;
    cfg->nonrt_cpu = 0;
    cfg->priority = 90;
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        cfg->cls[c].cpu = -1;
        cfg->cls[c].priority = 0;
    }
}

void plc_config_default(PlcConfig *cfg)
{
    config_clear(cfg);
    snprintf(cfg->source, sizeof cfg->source, "default (Figure 8.1)");
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        cfg->cls[c].defined = 1;
        cfg->cls[c].cycle_ns = FIG81_CYCLE_NS[c];
        cfg->cls[c].tolerance_ns = FIG81_CYCLE_NS[c]; /* assumption: the thesis gives none */
    }
    for (size_t i = 0; i < sizeof FIG81_CLASS1 / sizeof FIG81_CLASS1[0]; i++)
        class_append(cfg, 0, FIG81_CLASS1[i]);
    class_append(cfg, 2, "NeWmoving");
    class_append(cfg, 4, "NewDynamic");
}

int plc_config_find_program(const PlcConfig *cfg, const char *name)
{
    for (int i = 0; i < cfg->nprograms; i++)
        if (strcmp(cfg->program[i].name, name) == 0)
            return i;
    return -1;
}

int plc_config_class_priority(const PlcConfig *cfg, int c)
{
    return cfg->cls[c].priority > 0 ? cfg->cls[c].priority : cfg->priority - c;
}

int plc_config_class_cpu(const PlcConfig *cfg, int c)
{
    return cfg->cls[c].cpu >= 0 ? cfg->cls[c].cpu : cfg->cpu;
}

/* --- names of the enumerations (file, command line, profile) ----------------------------- */

static const char *const REACTION_NAME[] = {"log", "service"};          /* PlcReaction order */
static const char *const COST_MODEL_NAME[] = {"fixed", "measured", "reported"}; /* PlcCostModel */

const char *plc_reaction_name(PlcReaction r) { return REACTION_NAME[r]; }
const char *plc_cost_model_name(PlcCostModel m) { return COST_MODEL_NAME[m]; }

int plc_parse_reaction(const char *s, PlcReaction *out)
{
    for (int i = 0; i < 2; i++)
        if (strcmp(s, REACTION_NAME[i]) == 0) {
            *out = (PlcReaction)i;
            return 0;
        }
    return -1;
}

int plc_parse_cost_model(const char *s, PlcCostModel *out)
{
    for (int i = 0; i < 3; i++)
        if (strcmp(s, COST_MODEL_NAME[i]) == 0) {
            *out = (PlcCostModel)i;
            return 0;
        }
    return -1;
}

/* --- durations ------------------------------------------------------------------------ */

int plc_parse_duration(const char *text, int64_t *ns)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || errno != 0 || !isfinite(v) || v < 0)
        return -1;
    while (isspace((unsigned char)*end))
        end++;
    double scale;
    if (strcmp(end, "ns") == 0)
        scale = 1.0;
    else if (strcmp(end, "us") == 0 || strcmp(end, "\xc2\xb5s") == 0)
        scale = 1e3;
    else if (strcmp(end, "ms") == 0)
        scale = 1e6;
    else if (strcmp(end, "s") == 0)
        scale = 1e9;
    else
        return -1;
    double r = v * scale;
    if (r > (double)PLC_DURATION_MAX_NS)
        return -1;
    *ns = (int64_t)llround(r);
    return 0;
}

const char *plc_format_duration(int64_t ns, char *buf, size_t len)
{
    if (ns != 0 && ns % 1000000000LL == 0)
        snprintf(buf, len, "%lld s", (long long)(ns / 1000000000LL));
    else if (ns != 0 && ns % MS == 0)
        snprintf(buf, len, "%lld ms", (long long)(ns / MS));
    else if (ns != 0 && ns % (100 * US) == 0)
        snprintf(buf, len, "%lld.%lld ms", (long long)(ns / MS), (long long)(ns % MS / (100 * US)));
    else if (ns % US == 0)
        snprintf(buf, len, "%lld us", (long long)(ns / US));
    else
        snprintf(buf, len, "%lld ns", (long long)ns);
    return buf;
}

/* --- the parser ------------------------------------------------------------------------ */

typedef enum { SEC_NONE, SEC_SYSTEM, SEC_CLASS, SEC_PROGRAM, SEC_FAULT } SectionKind;

typedef struct Parser {
    PlcConfig *cfg;
    const char *source;
    int line;
    SectionKind sec;
    int index;              /* class index, program index or fault index */
    char seen[32][24];      /* keys seen in the current section (duplicate check) */
    int nseen;
    int system_seen;
    int program_section_seen[PLC_MAX_PROGRAMS];
    char *err;
    size_t errlen;
} Parser;

static int fail(Parser *p, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(Parser *p, int line, const char *fmt, ...)
{
    char msg[PLC_ERR_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(p->err, p->errlen, "%s:%d: %s", p->source, line, msg);
    return -1;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

int plc_valid_program_name(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n >= PLC_PROGRAM_NAME_MAX)
        return 0;
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && *s != '_')
            return 0;
    return 1;
}

/* [class N]: its fields start as "missing" (-1), checked after the last line. */
static int section_class(Parser *p, char *number)
{
    char *end;
    long n = strtol(number, &end, 10);
    if (*trim(end) != '\0' || n < 1 || n > PLC_CLASS_COUNT)
        return fail(p, p->line, "task class must be 1..%d in [class N]", PLC_CLASS_COUNT);
    PlcClassCfg *k = &p->cfg->cls[n - 1];
    if (k->defined)
        return fail(p, p->line, "duplicate section [class %ld] (first on line %d)", n, k->line);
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
        return fail(p, p->line, "bad program name '%s' (1..%d chars of A-Z a-z 0-9 _)", pname,
                    PLC_PROGRAM_NAME_MAX - 1);
    int i = add_program(p->cfg, pname);
    if (i < 0)
        return fail(p, p->line, "too many programs (at most %d)", PLC_MAX_PROGRAMS);
    if (p->program_section_seen[i])
        return fail(p, p->line, "duplicate section [program %s] (first on line %d)", pname,
                    p->program_section_seen[i]);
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
        return fail(p, p->line, "too many [fault] sections (at most %d)", PLC_MAX_FAULTS);
    PlcFault *f = &p->cfg->fault[p->cfg->nfaults];
    memset(f, 0, sizeof *f);
    f->program = -1;
    f->extra_ns = -1;
    f->line = p->line;
    p->index = p->cfg->nfaults++;
    p->sec = SEC_FAULT;
    return 0;
}

static int parse_section(Parser *p, char *head)
{
    char *close = strchr(head, ']');
    if (!close || trim(close + 1)[0] != '\0')
        return fail(p, p->line, "malformed section header (expected [name])");
    *close = '\0';
    char *name = trim(head + 1);
    p->nseen = 0;
    if (strcmp(name, "system") == 0) {
        if (p->system_seen)
            return fail(p, p->line, "duplicate section [system] (first on line %d)", p->system_seen);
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
    return fail(p, p->line, "unknown section [%s] (expected system, class N, program NAME, fault)",
                name);
}

static int get_duration(Parser *p, const char *key, const char *val, int64_t *out)
{
    if (plc_parse_duration(val, out) != 0)
        return fail(p, p->line, "bad duration '%s' for '%s' (a number with unit ns, us, ms or s, "
                    "at most 10000000 s)", val, key);
    return 0;
}

static int get_int(Parser *p, const char *key, const char *val, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(val, &end, 10);
    if (end == val || *end != '\0' || errno != 0 || v < lo || v > hi)
        return fail(p, p->line, "bad value '%s' for '%s' (an integer %ld..%ld)", val, key, lo, hi);
    *out = v;
    return 0;
}

static int get_double(Parser *p, const char *key, const char *val, double *out)
{
    char *end;
    double v = strtod(val, &end);
    if (end == val || *end != '\0' || !(v > 0) || v > PLC_FACTOR_MAX)
        return fail(p, p->line, "bad value '%s' for '%s' (a positive number up to %g)", val, key,
                    PLC_FACTOR_MAX);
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
            return fail(p, p->line, "system tick must be > 0");
        return 0;
    }
    if (strcmp(key, "reaction") == 0) {
        if (plc_parse_reaction(val, &cfg->reaction) != 0)
            return fail(p, p->line, "bad reaction '%s' (log or service)", val);
        return 0;
    }
    if (strcmp(key, "cost_model") == 0) {
        if (plc_parse_cost_model(val, &cfg->cost_model) != 0)
            return fail(p, p->line, "bad cost_model '%s' (fixed, measured or reported)", val);
        return 0;
    }
    if (strcmp(key, "cost") == 0)
        return get_duration(p, key, val, &cfg->default_cost_ns);
    if (strcmp(key, "cpu_factor") == 0)
        return get_double(p, key, val, &cfg->cpu_factor);
    if (strcmp(key, "ns_per_instruction") == 0)
        return get_double(p, key, val, &cfg->ns_per_instruction);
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
    return fail(p, p->line, "unknown key '%s' in [system]", key);
}

static int class_programs(Parser *p, char *val)
{
    PlcClassCfg *k = &p->cfg->cls[p->index];
    for (char *tok = strtok(val, ", \t"); tok; tok = strtok(NULL, ", \t")) {
        if (!plc_valid_program_name(tok))
            return fail(p, p->line, "bad program name '%s'", tok);
        int i = add_program(p->cfg, tok);
        if (i < 0)
            return fail(p, p->line, "too many programs (at most %d)", PLC_MAX_PROGRAMS);
        PlcProgramCfg *pc = &p->cfg->program[i];
        if (pc->class_index >= 0)
            return fail(p, p->line, "duplicate program '%s' (already in class %d on line %d)", tok,
                        pc->class_index + 1, pc->ref_line);
        if (k->nprograms >= PLC_MAX_CLASS_PROGRAMS)
            return fail(p, p->line, "too many programs in class %d (at most %d)", p->index + 1,
                        PLC_MAX_CLASS_PROGRAMS);
        pc->class_index = p->index;
        pc->ref_line = p->line;
        k->program[k->nprograms++] = i;
    }
    return 0;
}

static int class_key(Parser *p, const char *key, char *val)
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
    return fail(p, p->line, "unknown key '%s' in [class %d]", key, p->index + 1);
}

static int program_key(Parser *p, const char *key, const char *val)
{
    PlcProgramCfg *pc = &p->cfg->program[p->index];
    long v;
    if (strcmp(key, "cost") == 0)
        return get_duration(p, key, val, &pc->cost_ns);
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
    return fail(p, p->line, "unknown key '%s' in [program %s] (cost, busy, jitter, spike, "
                "spike_every, seed)", key, pc->name);
}

static int parse_cycles(const char *val, uint64_t *first, uint64_t *last)
{
    char *end;
    errno = 0;
    unsigned long long a = strtoull(val, &end, 10), b = a;
    if (end == val || errno)
        return -1;
    if (strncmp(end, "..", 2) == 0) {
        const char *s = end + 2;
        if (*s == '-')
            return -1; /* strtoull would wrap "-2" to a huge cycle number */
        b = strtoull(s, &end, 10);
        if (end == s || errno)
            return -1;
    }
    if (*end != '\0' || a < 1 || b < a || val[0] == '-')
        return -1;
    *first = a;
    *last = b;
    return 0;
}

static int fault_key(Parser *p, const char *key, const char *val)
{
    PlcFault *f = &p->cfg->fault[p->index];
    if (strcmp(key, "program") == 0) {
        if (!plc_valid_program_name(val))
            return fail(p, p->line, "bad program name '%s'", val);
        f->program = add_program(p->cfg, val);
        if (f->program < 0)
            return fail(p, p->line, "too many programs (at most %d)", PLC_MAX_PROGRAMS);
        return 0;
    }
    if (strcmp(key, "extra") == 0)
        return get_duration(p, key, val, &f->extra_ns);
    if (strcmp(key, "cycles") == 0) {
        if (parse_cycles(val, &f->first, &f->last))
            return fail(p, p->line, "bad cycles '%s' (K or K..L, 1 <= K <= L)", val);
        return 0;
    }
    return fail(p, p->line, "unknown key '%s' in [fault] (program, extra, cycles)", key);
}

static int parse_line(Parser *p, char *raw)
{
    char *hash = strpbrk(raw, "#;");
    if (hash)
        *hash = '\0';
    char *s = trim(raw);
    if (*s == '\0')
        return 0;
    if (*s == '[')
        return parse_section(p, s);
    char *eq = strchr(s, '=');
    if (!eq)
        return fail(p, p->line, "expected 'key = value' or '[section]'");
    *eq = '\0';
    char *key = trim(s), *val = trim(eq + 1);
    if (*key == '\0')
        return fail(p, p->line, "missing key before '='");
    if (*val == '\0')
        return fail(p, p->line, "missing value for '%s'", key);
    if (p->sec == SEC_NONE)
        return fail(p, p->line, "'%s' outside a section", key);
    for (int i = 0; i < p->nseen; i++)
        if (strcmp(p->seen[i], key) == 0)
            return fail(p, p->line, "duplicate key '%s' in this section", key);
    if (p->nseen < 32)
        snprintf(p->seen[p->nseen++], sizeof p->seen[0], "%s", key);
    switch (p->sec) {
    case SEC_SYSTEM: return system_key(p, key, val);
    case SEC_CLASS: return class_key(p, key, val);
    case SEC_PROGRAM: return program_key(p, key, val);
    case SEC_FAULT: return fault_key(p, key, val);
    default: return -1;
    }
}

/* Checks that need the whole file: the classes (fields, tick, priority order). */
static int check_classes(Parser *p)
{
    PlcConfig *cfg = p->cfg;
    char a[32], b[32];
    int any = 0;
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        PlcClassCfg *k = &cfg->cls[c];
        if (!k->defined)
            continue;
        any = 1;
        if (k->cycle_ns < 0)
            return fail(p, k->line, "missing field 'cycle' in [class %d]", c + 1);
        if (k->tolerance_ns < 0)
            return fail(p, k->line, "missing field 'tolerance' in [class %d]", c + 1);
        if (k->cycle_ns == 0 || k->cycle_ns % cfg->tick_ns != 0)
            return fail(p, k->line, "cycle %s of class %d is not a multiple of the system tick %s",
                        plc_format_duration(k->cycle_ns, a, sizeof a), c + 1,
                        plc_format_duration(cfg->tick_ns, b, sizeof b));
    }
    if (!any)
        return fail(p, p->line, "no [class N] section: nothing to run");
    /* Priorities follow the class order, as the emulated scheduler assumes. (None is below
     * 1: [system] priority is at least 8 and a class's own at least 1.) */
    for (int c = 0, prev = -1; c < PLC_CLASS_COUNT; c++) {
        if (!cfg->cls[c].defined)
            continue;
        int prio = plc_config_class_priority(cfg, c);
        if (prev >= 0 && prio >= plc_config_class_priority(cfg, prev))
            return fail(p, cfg->cls[c].line, "priority %d of class %d is not below the %d of class "
                        "%d (task classes are in priority order, #1 highest)", prio, c + 1,
                        plc_config_class_priority(cfg, prev), prev + 1);
        prev = c;
    }
    return 0;
}

/* ... the [program] sections and the [fault] sections. */
static int check_programs_and_faults(Parser *p)
{
    PlcConfig *cfg = p->cfg;
    for (int i = 0; i < cfg->nprograms; i++) {
        PlcProgramCfg *pc = &cfg->program[i];
        if (pc->class_index < 0 && pc->line > 0)
            return fail(p, pc->line, "program '%s' is configured but in no task class", pc->name);
        if (pc->load.spike_ns > 0 && pc->load.spike_every == 0)
            return fail(p, pc->line, "'spike' without 'spike_every' in [program %s] (on which "
                        "cycles?)", pc->name);
    }
    for (int i = 0; i < cfg->nfaults; i++) {
        PlcFault *f = &cfg->fault[i];
        if (f->program < 0)
            return fail(p, f->line, "missing field 'program' in [fault]");
        if (f->extra_ns < 0)
            return fail(p, f->line, "missing field 'extra' in [fault]");
        if (f->first == 0)
            return fail(p, f->line, "missing field 'cycles' in [fault]");
        if (cfg->program[f->program].class_index < 0)
            return fail(p, f->line, "fault program '%s' is in no task class",
                        cfg->program[f->program].name);
    }
    return 0;
}

int plc_config_parse_string(PlcConfig *cfg, const char *text, const char *source, char *err,
                            size_t errlen)
{
    config_clear(cfg);
    snprintf(cfg->source, sizeof cfg->source, "%s", source);
    Parser p;
    memset(&p, 0, sizeof p);
    p.cfg = cfg;
    p.source = source;
    p.err = err;
    p.errlen = errlen;
    const char *s = text;
    char line[1024];
    while (*s) {
        const char *nl = strchr(s, '\n');
        size_t n = nl ? (size_t)(nl - s) : strlen(s);
        p.line++;
        if (n >= sizeof line)
            return fail(&p, p.line, "line too long (at most %zu characters)", sizeof line - 1);
        memcpy(line, s, n);
        line[n] = '\0';
        if (parse_line(&p, line) != 0)
            return -1;
        s += n + (nl ? 1 : 0);
    }
    return check_classes(&p) != 0 ? -1 : check_programs_and_faults(&p);
}

int plc_config_parse_file(PlcConfig *cfg, const char *path, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    static char text[1 << 20];
    size_t n = fread(text, 1, sizeof text - 1, f);
    int too_big = !feof(f);
    fclose(f);
    if (too_big) {
        snprintf(err, errlen, "%s: file larger than %zu bytes", path, sizeof text - 1);
        return -1;
    }
    text[n] = '\0';
    if (strlen(text) != n) {
        snprintf(err, errlen, "%s: contains a NUL byte (not a text file)", path);
        return -1;
    }
    return plc_config_parse_string(cfg, text, path, err, errlen);
}

int plc_config_add_fault(PlcConfig *cfg, const char *spec, char *err, size_t errlen)
{
    char buf[128], name[PLC_PROGRAM_NAME_MAX];
    snprintf(buf, sizeof buf, "%s", spec);
    char *c1 = strchr(buf, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2) {
        snprintf(err, errlen, "--fault '%s': expected PROGRAM:EXTRA_US:K..L", spec);
        return -1;
    }
    *c1 = *c2 = '\0';
    if (strlen(buf) >= sizeof name) {
        snprintf(err, errlen, "--fault %s: program name too long", spec);
        return -1;
    }
    memcpy(name, buf, strlen(buf) + 1);
    int prog = plc_config_find_program(cfg, name);
    if (prog < 0 || cfg->program[prog].class_index < 0) {
        snprintf(err, errlen, "--fault '%s': program '%s' is in no task class", spec, name);
        return -1;
    }
    char *end;
    double us = strtod(c1 + 1, &end);
    uint64_t a, b;
    if (end == c1 + 1 || *end != '\0' || !(us >= 0) || parse_cycles(c2 + 1, &a, &b)) {
        snprintf(err, errlen, "--fault '%s': expected PROGRAM:EXTRA_US:K..L with 1 <= K <= L", spec);
        return -1;
    }
    if (us * 1e3 > (double)PLC_DURATION_MAX_NS) {
        snprintf(err, errlen, "--fault '%s': extra time above the limit of 10000000 s", spec);
        return -1;
    }
    if (cfg->nfaults >= PLC_MAX_FAULTS) {
        snprintf(err, errlen, "--fault: at most %d faults", PLC_MAX_FAULTS);
        return -1;
    }
    PlcFault *f = &cfg->fault[cfg->nfaults++];
    f->program = prog;
    f->extra_ns = (int64_t)llround(us * 1e3);
    f->first = a;
    f->last = b;
    f->line = 0;
    return 0;
}

/* The shortest %g form that reads back as the same double (so the file round-trips). */
static const char *format_double(double v, char *buf, size_t len)
{
    for (int digits = 1; digits <= 17; digits++) {
        snprintf(buf, len, "%.*g", digits, v);
        if (strtod(buf, NULL) == v)
            break;
    }
    return buf;
}

static void write_system(FILE *f, const PlcConfig *cfg)
{
    char a[32], b[32];
    fprintf(f, "[system]\ntick = %s\nreaction = %s\ncost_model = %s\ncost = %s\n",
            plc_format_duration(cfg->tick_ns, a, sizeof a), plc_reaction_name(cfg->reaction),
            plc_cost_model_name(cfg->cost_model), plc_format_duration(cfg->default_cost_ns, b, sizeof b));
    fprintf(f, "cpu_factor = %s\nns_per_instruction = %s\ncpu = %d\nnonrt_cpu = %d\npriority = %d\n",
            format_double(cfg->cpu_factor, a, sizeof a),
            format_double(cfg->ns_per_instruction, b, sizeof b), cfg->cpu, cfg->nonrt_cpu,
            cfg->priority);
}

static void write_class(FILE *f, const PlcConfig *cfg, int c)
{
    const PlcClassCfg *k = &cfg->cls[c];
    char a[32], b[32];
    fprintf(f, "\n[class %d]\ncycle = %s\ntolerance = %s\n", c + 1,
            plc_format_duration(k->cycle_ns, a, sizeof a),
            plc_format_duration(k->tolerance_ns, b, sizeof b));
    if (k->nprograms > 0) {
        fprintf(f, "programs =");
        for (int i = 0; i < k->nprograms; i++)
            fprintf(f, "%s %s", i ? "," : "", cfg->program[k->program[i]].name);
        fprintf(f, "\n");
    }
    if (k->cpu >= 0)
        fprintf(f, "cpu = %d\n", k->cpu);
    if (k->priority > 0)
        fprintf(f, "priority = %d\n", k->priority);
}

/* A [program] section, when the program has its own cost or is a synthetic load. */
static void write_program(FILE *f, const PlcProgramCfg *p)
{
    char a[32];
    if (p->cost_ns < 0 && !p->load.defined)
        return;
    fprintf(f, "\n[program %s]\n", p->name);
    if (p->cost_ns >= 0)
        fprintf(f, "cost = %s\n", plc_format_duration(p->cost_ns, a, sizeof a));
    if (!p->load.defined)
        return;
    fprintf(f, "busy = %s\n", plc_format_duration(p->load.busy_ns, a, sizeof a));
    if (p->load.jitter_ns)
        fprintf(f, "jitter = %s\n", plc_format_duration(p->load.jitter_ns, a, sizeof a));
    if (p->load.spike_every)
        fprintf(f, "spike = %s\nspike_every = %llu\n",
                plc_format_duration(p->load.spike_ns, a, sizeof a),
                (unsigned long long)p->load.spike_every);
    if (p->load.seed)
        fprintf(f, "seed = %u\n", p->load.seed);
}

void plc_config_write(FILE *f, const PlcConfig *cfg)
{
    char a[32];
    fprintf(f, "# PLC task configuration (source: %s)\n", cfg->source);
    if (strncmp(cfg->source, "default", 7) == 0)
        fprintf(f, "# Thesis Figure 8.1 (cycle times and programs). The thesis gives no tolerances:\n"
                "# tolerance = cycle time is our assumption; the\n"
                "# programs come from the robot application (tasks/).\n");
    write_system(f, cfg);
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        if (cfg->cls[c].defined)
            write_class(f, cfg, c);
    for (int i = 0; i < cfg->nprograms; i++)
        write_program(f, &cfg->program[i]);
    for (int i = 0; i < cfg->nfaults; i++) {
        const PlcFault *x = &cfg->fault[i];
        fprintf(f, "\n[fault]\nprogram = %s\nextra = %s\ncycles = %llu..%llu\n",
                cfg->program[x->program].name, plc_format_duration(x->extra_ns, a, sizeof a),
                (unsigned long long)x->first, (unsigned long long)x->last);
    }
}
