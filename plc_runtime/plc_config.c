/* plc_config.c -- the task configuration in memory: its [system] defaults, the program
 * table, the names of the enumerations, durations and cycle ranges, --fault, and the writer
 * of the file format (the reader is plc_config_parse.c). It knows no program of the
 * application: the task table comes from a file (tasks/tasks.cfg for the robot). */
#include "plc_runtime/plc_config.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MS 1000000LL
#define US 1000LL

int plc_config_add_program(PlcConfig *cfg, const char *name)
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
    p->instructions = -1;
    p->class_index = -1;
    return cfg->nprograms++;
}

void plc_config_clear(PlcConfig *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->tick_ns = 400 * US;
    cfg->reaction = PLC_REACT_SERVICE;     /* Automation Runtime's answer to a violation */
    cfg->failure_reaction = PLC_REACT_LOG; /* a program's raised failure: logged */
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

/* '*' backtracks to its last position only: linear in practice, at most |p| x |s| steps. */
int plc_glob_match(const char *p, const char *s, int prefix)
{
    const char *star = NULL, *resume = NULL;
    for (;;) {
        if (*s == '\0') {
            if (prefix)
                return 1; /* what is left of the pattern matches some continuation */
            while (*p == '*')
                p++;
            if (*p == '\0')
                return 1;
        } else if (*p == '*') {
            star = ++p;
            resume = s;
            continue;
        } else if (*p != '\0' && (*p == '?' || *p == *s)) {
            p++;
            s++;
            continue;
        }
        if (!star || *resume == '\0')
            return 0;
        p = star;
        s = ++resume;
    }
}

int plc_parse_cycles(const char *val, uint64_t *first, uint64_t *last)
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

/* --- --fault on the command line ------------------------------------------------------- */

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
    if (end == c1 + 1 || *end != '\0' || !(us >= 0) || plc_parse_cycles(c2 + 1, &a, &b)) {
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
    fprintf(f, "[system]\ntick = %s\nreaction = %s\nfailure_reaction = %s\ncost_model = %s\n"
            "cost = %s\n", plc_format_duration(cfg->tick_ns, a, sizeof a),
            plc_reaction_name(cfg->reaction), plc_reaction_name(cfg->failure_reaction),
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
    if (p->cost_ns < 0 && p->instructions < 0 && !p->load.defined)
        return;
    fprintf(f, "\n[program %s]\n", p->name);
    if (p->cost_ns >= 0)
        fprintf(f, "cost = %s\n", plc_format_duration(p->cost_ns, a, sizeof a));
    if (p->instructions >= 0) /* a cost_table's entry is written out here, the table not */
        fprintf(f, "instructions = %lld\n", (long long)p->instructions);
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

int64_t plc_config_program_cost_ns(const PlcConfig *cfg, int i)
{
    const PlcProgramCfg *pc = &cfg->program[i];
    if (pc->cost_ns >= 0)
        return pc->cost_ns;
    if (pc->instructions >= 0)
        return (int64_t)llround((double)pc->instructions * cfg->ns_per_instruction);
    if (pc->load.defined)
        return pc->load.busy_ns;
    return cfg->default_cost_ns;
}

int64_t plc_config_program_worst_ns(const PlcConfig *cfg, int i)
{
    const PlcProgramCfg *pc = &cfg->program[i];
    int64_t w = plc_config_program_cost_ns(cfg, i);
    if (pc->cost_ns < 0 && pc->instructions < 0 && pc->load.defined)
        w += pc->load.jitter_ns + (pc->load.spike_every ? pc->load.spike_ns : 0);
    return w;
}

static int64_t class_own_ns(const PlcConfig *cfg, int c)
{
    int64_t sum = 0;
    for (int s = 0; s < cfg->cls[c].nprograms; s++)
        sum += plc_config_program_worst_ns(cfg, cfg->cls[c].program[s]);
    return sum;
}

int64_t plc_config_class_demand_ns(const PlcConfig *cfg, int c, int64_t *own)
{
    int64_t t = cfg->cls[c].cycle_ns, demand = class_own_ns(cfg, c);
    if (own)
        *own = demand;
    for (int j = 0; j < c; j++) /* a higher class released ceil(T_c / T_j) times in one cycle */
        if (cfg->cls[j].defined && cfg->cls[j].cycle_ns > 0)
            demand += (t + cfg->cls[j].cycle_ns - 1) / cfg->cls[j].cycle_ns * class_own_ns(cfg, j);
    return demand;
}

int plc_config_has_instructions(const PlcConfig *cfg)
{
    for (int i = 0; i < cfg->nprograms; i++)
        if (cfg->program[i].instructions >= 0 && cfg->program[i].class_index >= 0)
            return 1;
    return 0;
}

void plc_config_write(FILE *f, const PlcConfig *cfg)
{
    char a[32];
    fprintf(f, "# PLC task configuration (source: %s)\n", cfg->source);
    write_system(f, cfg);
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        if (cfg->cls[c].defined)
            write_class(f, cfg, c);
    if (cfg->io.defined) {
        fprintf(f, "\n[io]\ndriver = %s\n", cfg->io.driver);
        for (int i = 0; i < cfg->io.noptions; i++) {
            const char *o = cfg->io.option[i], *eq = strchr(o, '=');
            fprintf(f, "%.*s = %s\n", (int)(eq - o), o, eq + 1);
        }
    }
    for (int i = 0; i < cfg->nservices; i++) {
        const PlcServiceCfg *sv = &cfg->service[i];
        fprintf(f, "\n[service %s]\n", sv->name);
        for (int k = 0; k < sv->noptions; k++) {
            const char *o = sv->option[k], *eq = strchr(o, '=');
            fprintf(f, "%.*s = %s\n", (int)(eq - o), o, eq + 1);
        }
    }
    if (cfg->force.defined) {
        fprintf(f, "\n[force]\nallow =");
        for (int i = 0; i < cfg->force.npatterns; i++)
            fprintf(f, "%s %s", i ? "," : "", cfg->force.pattern[i]);
        fprintf(f, "\n");
    }
    for (int i = 0; i < cfg->nprograms; i++)
        write_program(f, &cfg->program[i]);
    for (int i = 0; i < cfg->nfaults; i++) {
        const PlcFault *x = &cfg->fault[i];
        fprintf(f, "\n[fault]\nprogram = %s\nextra = %s\ncycles = %llu..%llu\n",
                cfg->program[x->program].name, plc_format_duration(x->extra_ns, a, sizeof a),
                (unsigned long long)x->first, (unsigned long long)x->last);
    }
}
