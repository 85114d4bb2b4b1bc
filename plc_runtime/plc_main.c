/* plc_main.c -- build/bin/plc, the soft-PLC executable: `plc run` executes the task
 * configuration in real time or on the emulated X20CP1486 timeline (paced to the wall clock
 * or not); `plc check` validates a configuration; `plc config` prints the table in force;
 * `plc programs` / `drivers` / `services` list what is registered; `plc vars` lists the
 * process variables; the binary's parts add subcommands of their own (plc_command.h). */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "common/same_file.h"
#include "plc_runtime/plc_app.h"
#include "plc_runtime/plc_command.h"
#include "plc_runtime/plc_doctor.h"
#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_iodriver.h"
#include "plc_runtime/plc_rt.h"
#include "plc_runtime/plc_runtime.h"
#include "plc_runtime/plc_trace.h"

/* The task table without --config: $PLC_CONFIG, else the application's table at the path
 * the build gave (tasks/tasks.mk: the source tree's tasks/tasks.cfg; `make install`: the
 * installed $(SYSCONFDIR)/plc/plc.cfg). */
#ifndef PLC_DEFAULT_CONFIG
#error "PLC_DEFAULT_CONFIG must name the default task table (set by plc_runtime/plc_runtime.mk)"
#endif

static const char *default_config(void)
{
    const char *env = getenv("PLC_CONFIG");
    return env && *env ? env : PLC_DEFAULT_CONFIG;
}

/* Longest --fault PROGRAM:EXTRA_US:K..L that plc_config_add_fault reads whole. */
#define PLC_FAULT_SPEC_MAX 127

static volatile sig_atomic_t pipe_closed;
static void on_signal(int sig)
{
    if (sig == SIGPIPE)
        pipe_closed = 1;
    plc_signal_stop = 1;
}
/* SIGPIPE of a command that only prints: its writes fail with EPIPE (checked_stdout), the
 * command ends as it would, never status 141. */
static void on_pipe(int sig)
{
    (void)sig;
    pipe_closed = 1;
}

/* The signal contract from the first instruction, before any init: a SIGTERM or SIGPIPE
 * during the start of `plc run` or `plc demo` used to end plc with 143 or 141, no exit
 * function run. SIGINT, SIGTERM, SIGHUP set plc_signal_stop: run and demo stop as a limit
 * would, an experiment ends at its next bus cycle saying so (status 1: no result); SIGPIPE
 * too for run (documented: `plc run | head -1` is 0 or 2); the demo, the experiments and the
 * listing commands take SIGPIPE as EPIPE on their output. The console (a terminal's client)
 * and the doctor keep the defaults. */
static void install_signals(const char *cmd)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    int run = strcmp(cmd, "run") == 0;
    if (strcmp(cmd, "console") == 0 || strcmp(cmd, "doctor") == 0)
        return;
    /* run and demo stop as at a limit, an experiment at its next bus cycle
     * (plc_command_stopping); the listing commands finish, they take no time */
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL); /* the terminal or the session went away */
    sa.sa_handler = run ? on_signal : on_pipe;
    sigaction(SIGPIPE, &sa, NULL); /* the output pipe closed: writes fail with EPIPE instead */
}
/* SIGUSR1, real time: the operator's reset of service mode, done by the supervisor (plc_rt.c;
 * a lock-free store: async-signal-safe). */
static PlcRuntime *reset_rt;
static void on_reset(int sig)
{
    (void)sig;
    if (reset_rt)
        __atomic_store_n(&reset_rt->reset_request, 1, __ATOMIC_RELEASE);
}

typedef struct Options {
    const char *config, *profile, *trace, *retain;
    int emulate, stub_missing, quiet, has_cycles, cold;
    double pace;          /* --pace FACTOR: 0 none */
    uint64_t cycles;
    int64_t duration_ns;
    const char *faults[PLC_MAX_FAULTS];
    int nfaults;
    int has_cost_model, has_reaction;  /* 0: from the configuration */
    PlcCostModel cost_model;
    PlcReaction reaction;
    double cpu_factor;    /* 0: from the configuration */
    int64_t trace_max;    /* --trace-max bytes; 0: PLC_TRACE_BYTES_DEFAULT */
    const char *services[PLC_MAX_SERVICES]; /* --service NAME:key=value,... (--record FILE) */
    int nservices;
} Options;

static void usage(FILE *f)
{
    fputs("usage: plc run [--config FILE] [--emulate x20cp1486 [--pace [FACTOR]]] [--cycles N]\n"
          "               [--duration S]\n"
          "               [--profile FILE.json] [--trace FILE.json|FILE.vcd [--trace-max BYTES]]\n"
          "               [--fault P:US:K..L]\n"
          "               [--reaction log|service] [--cost-model fixed|reported|measured]\n"
          "               [--cpu-factor F] [--stub-missing] [--quiet] [--retain FILE [--cold]]\n"
          "               [--service NAME[:key=value,...]] [--record FILE.lcmlog]\n"
          "       plc check [--config FILE] [--stub-missing]\n"
          "       plc vars [--config FILE] [--stub-missing]   the process variables after init\n"
          "       plc config          print the task table in force without --config\n"
          "       plc programs        list the registered programs\n"
          "       plc doctor [--json] [--seconds S] [--cpu N] [--root DIR]\n"
          "                           real-time readiness of this machine (exit 0 ready, 3 not)\n"
          "       plc drivers         list the registered I/O drivers ([io] driver = NAME)\n"
          "       plc services        list the registered services ([service NAME])\n",
          f);
    for (int i = 0; i < plc_command_count(); i++)
        fprintf(f, "       %s\n", plc_command_usage(i));
    fputs("--service adds a [service NAME] section to the table (or sets those keys of it);\n"
          "--record FILE is --service lcm:file=FILE, every class-#1 cycle into an LCM log\n"
          "--pace FACTOR locks the emulated timeline to the wall clock (1 real time, the default;\n"
          "2 twice as fast): a host stall delays it, never a violation\n"
          "without --config: $PLC_CONFIG, else the application's table " PLC_DEFAULT_CONFIG "\n"
          "exit status: 0 ok, 1 bad option/configuration, 2 the run had cycle-time violations\n"
          "SIGINT, SIGTERM, SIGHUP and SIGPIPE end a run as its limit would: exit functions,\n"
          "profile, status 0 or 2; SIGUSR1 leaves service mode (real time: the classes restart)\n",
          f);
}

static int bad(const char *fmt, const char *arg)
{
    fprintf(stderr, "plc: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n");
    usage(stderr);
    return 1;
}

/* --cycles N and --duration S (seconds, or with a unit). 0, or 1 after the message. */
static int parse_limit(Options *o, const char *a, const char *v)
{
    char *end;
    if (strcmp(a, "--cycles") == 0) {
        errno = 0;
        unsigned long long n = strtoull(v, &end, 10);
        if (*v == '-' || end == v || *end || errno || n == 0)
            return bad("--cycles: '%s' is not a positive integer", v);
        o->cycles = n;
        o->has_cycles = 1;
        return 0;
    }
    double s = strtod(v, &end);
    int64_t ns;
    if (end != v && *end == '\0' && s > 0 && s * 1e9 <= (double)PLC_DURATION_MAX_NS)
        o->duration_ns = (int64_t)(s * 1e9 + 0.5);
    else if (plc_parse_duration(v, &ns) == 0 && strtod(v, NULL) > 0)
        o->duration_ns = ns;
    else
        return bad("--duration: '%s' is not a positive number of seconds (at most 10000000)", v);
    if (o->duration_ns <= 0) /* 0 would mean no limit: a run that never ends */
        return bad("--duration: '%s' rounds to 0 ns (the shortest run is 1 ns)", v);
    return 0;
}

/* --pace [FACTOR]: the factor, when the next argument is a number, else 1. The index of the
 * last argument taken. 0 with *bad set after the message. */
static int parse_pace(Options *o, int argc, char **argv, int i, int *failed)
{
    char *end;
    o->pace = 1.0;
    if (i + 1 >= argc || argv[i + 1][0] == '-')
        return i;
    double f = strtod(argv[i + 1], &end);
    if (end == argv[i + 1] || *end || !(f > 0) || f > PLC_FACTOR_MAX) {
        *failed = bad("--pace: '%s' is not a positive factor up to 1000 (1: real time)",
                      argv[i + 1]);
        return i;
    }
    o->pace = f;
    return i + 1;
}

/* One option that takes the value v. 0, or 1 after the message. */
static int parse_valued(Options *o, const char *a, const char *v)
{
    if (strcmp(a, "--config") == 0) {
        o->config = v;
    } else if (strcmp(a, "--emulate") == 0) {
        if (strcmp(v, "x20cp1486") != 0)
            return bad("--emulate: unknown target '%s' (only x20cp1486)", v);
        o->emulate = 1;
    } else if (strcmp(a, "--cycles") == 0 || strcmp(a, "--duration") == 0) {
        return parse_limit(o, a, v);
    } else if (strcmp(a, "--profile") == 0) {
        o->profile = v;
    } else if (strcmp(a, "--trace") == 0) {
        o->trace = v;
    } else if (strcmp(a, "--retain") == 0) {
        o->retain = v;
    } else if (strcmp(a, "--trace-max") == 0) {
        char *end;
        errno = 0;
        unsigned long long n = strtoull(v, &end, 10);
        unsigned long long unit = *end == 'k' ? 1ULL << 10 : *end == 'M' ? 1ULL << 20
                                : *end == 'G' ? 1ULL << 30 : 1;
        if (unit > 1)
            end++;
        if (*v == '-' || end == v + (unit > 1) || *end || errno || n > (1ULL << 50) / unit ||
            (long long)(n * unit) < PLC_TRACE_BYTES_MIN)
            return bad("--trace-max: '%s' is not a size of at least 4096 bytes (a number, k, M "
                       "or G after it: 1024, 1024^2, 1024^3 bytes)", v);
        o->trace_max = (int64_t)(n * unit);
    } else if (strcmp(a, "--service") == 0 || strcmp(a, "--record") == 0) {
        static char record[PLC_MAX_SERVICES][PLC_IO_OPTION_MAX + 16];
        if (o->nservices >= PLC_MAX_SERVICES)
            return bad("too many --service and --record options (at most %s)", "8");
        if (strcmp(a, "--record") == 0) {
            if (!*v || strlen(v) + 5 >= PLC_IO_OPTION_MAX)
                return bad("--record: '%.60s' is no file name, or a longer one than the table takes", v);
            snprintf(record[o->nservices], sizeof record[0], "lcm:file=%s", v);
            v = record[o->nservices];
        }
        o->services[o->nservices++] = v;
    } else if (strcmp(a, "--fault") == 0) {
        if (o->nfaults >= PLC_MAX_FAULTS)
            return bad("too many --fault options%s", "");
        if (strlen(v) > PLC_FAULT_SPEC_MAX) /* cut, it would name another fault */
            return bad("--fault '%.40s...' is longer than 127 characters", v);
        o->faults[o->nfaults++] = v;
    } else if (strcmp(a, "--reaction") == 0) {
        if (plc_parse_reaction(v, &o->reaction) != 0)
            return bad("--reaction: '%s' is not log or service", v);
        o->has_reaction = 1;
    } else if (strcmp(a, "--cost-model") == 0) {
        if (plc_parse_cost_model(v, &o->cost_model) != 0)
            return bad("--cost-model: '%s' is not fixed, reported or measured", v);
        o->has_cost_model = 1;
    } else { /* --cpu-factor */
        char *end;
        o->cpu_factor = strtod(v, &end);
        if (end == v || *end || !(o->cpu_factor > 0) || o->cpu_factor > PLC_FACTOR_MAX)
            return bad("--cpu-factor: '%s' is not a positive number up to 1000", v);
    }
    return 0;
}

static int parse_options(int argc, char **argv, Options *o)
{
    static const char *const valued[] = {"--config", "--emulate", "--cycles", "--duration",
                                         "--profile", "--trace", "--fault", "--reaction",
                                         "--cost-model", "--cpu-factor", "--retain",
                                         "--trace-max", "--service", "--record"};
    memset(o, 0, sizeof *o);
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--stub-missing") == 0) {
            o->stub_missing = 1;
            continue;
        }
        if (strcmp(a, "--quiet") == 0) {
            o->quiet = 1;
            continue;
        }
        if (strcmp(a, "--cold") == 0) {
            o->cold = 1;
            continue;
        }
        if (strcmp(a, "--pace") == 0) {
            int failed = 0;
            i = parse_pace(o, argc, argv, i, &failed);
            if (failed)
                return 1;
            continue;
        }
        int takes = 0;
        for (size_t n = 0; n < sizeof valued / sizeof valued[0]; n++)
            takes |= strcmp(a, valued[n]) == 0;
        if (!takes)
            return bad("unknown option '%s'", a);
        if (i + 1 >= argc)
            return bad("option %s needs a value", a);
        if (parse_valued(o, a, argv[++i]) != 0)
            return 1;
    }
    return 0;
}

/* Read the task table at path; 0, or 1 after the message "plc: FILE:LINE: reason". */
static int read_config(const char *path, PlcConfig *cfg)
{
    ParseError perr;
    char text[PARSE_ERROR_TEXT_MAX];
    if (plc_config_parse_file(cfg, path, &perr) == 0)
        return 0;
    fprintf(stderr, "plc: %s\n", parse_error_text(&perr, text, sizeof text));
    return 1;
}

/* --service NAME:key=value,...: the section NAME of cfg (added when the table has none),
 * each key set (replaced, or appended). 0, or 1 after the message. */
static int add_service(PlcConfig *cfg, const char *spec)
{
    char buf[1024], *opts;
    PlcServiceCfg *s = NULL;
    if (strlen(spec) >= sizeof buf)
        return bad("--service '%.40s...' is too long", spec);
    snprintf(buf, sizeof buf, "%s", spec);
    opts = strchr(buf, ':');
    if (opts)
        *opts++ = '\0';
    if (!buf[0] || strlen(buf) >= sizeof cfg->service[0].name)
        return bad("--service '%s': NAME[:key=value,...] with a service's name", spec);
    for (int i = 0; i < cfg->nservices; i++)
        if (strcmp(cfg->service[i].name, buf) == 0)
            s = &cfg->service[i];
    if (!s) {
        if (cfg->nservices >= PLC_MAX_SERVICES)
            return bad("--service '%s': the table already runs the most services it may", spec);
        s = &cfg->service[cfg->nservices++];
        memset(s, 0, sizeof *s);
        memcpy(s->name, buf, strlen(buf) + 1);   /* shorter than name: checked above */
    }
    for (char *kv = opts ? strtok(opts, ",") : NULL; kv; kv = strtok(NULL, ",")) {
        char *eq = strchr(kv, '=');
        int k;
        if (!eq || eq == kv || strlen(kv) >= sizeof s->option[0])
            return bad("--service: '%s' is not key=value (of at most 255 characters)", kv);
        for (k = 0; k < s->noptions; k++)
            if (strncmp(s->option[k], kv, (size_t)(eq - kv + 1)) == 0)
                break;
        if (k == s->noptions && s->noptions >= PLC_SERVICE_OPTIONS_MAX)
            return bad("--service: no room for '%s' (16 keys at most)", kv);
        if (k == s->noptions)
            s->noptions++;
        memcpy(s->option[k], kv, strlen(kv) + 1);   /* shorter than an option: checked above */
    }
    return 0;
}

/* Load the configuration and apply the command-line overrides. */
static int load_config(const Options *o, PlcConfig *cfg)
{
    char err[PLC_ERR_MAX + 64];
    if (read_config(o->config ? o->config : default_config(), cfg))
        return 1;
    for (int i = 0; i < o->nfaults; i++)
        if (plc_config_add_fault(cfg, o->faults[i], err, sizeof err) != 0) {
            fprintf(stderr, "plc: %s\n", err);
            return 1;
        }
    if (o->has_cost_model)
        cfg->cost_model = o->cost_model;
    if (o->cpu_factor > 0)
        cfg->cpu_factor = o->cpu_factor;
    if (o->has_reaction)
        cfg->reaction = o->reaction;
    for (int i = 0; i < o->nservices; i++)
        if (add_service(cfg, o->services[i]) != 0)
            return 1;
    return 0;
}

/* The configuration with its overrides, and the runtime made from it; NULL (said why). */
static PlcRuntime *make_runtime(const Options *o, PlcConfig *cfg)
{
    char err[PLC_ERR_MAX + 128], missing[1024];
    if (load_config(o, cfg))
        return NULL;
    if (!o->config && !o->stub_missing && plc_runtime_missing_programs(cfg, missing, sizeof missing)) {
        fprintf(stderr, "plc: the default task table %s names programs that are not "
                "registered: %s.\nplc: the robot application (tasks/) does not register them yet; use --config FILE (e.g. plc_runtime/examples/load.cfg) or --stub-missing "
                "to run them as empty programs\n", cfg->source, missing);
        return NULL;
    }
    PlcRuntime *rt = plc_runtime_create_ex(cfg, o->emulate, o->stub_missing, err, sizeof err);
    if (!rt)
        fprintf(stderr, "plc: %s\n", err);
    else if (o->retain && plc_runtime_set_retain(rt, o->retain, o->cold, 0) != PLC_OK) {
        fprintf(stderr, "plc: --retain: '%s' is not a usable file name\n", o->retain);
        plc_runtime_destroy(rt);
        return NULL;
    }
    return rt;
}

static void print_table(const PlcConfig *cfg)
{
    char a[32], b[32];
    printf("task configuration: %s (system tick %s)\n", cfg->source,
           plc_format_duration(cfg->tick_ns, a, sizeof a));
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        const PlcClassCfg *k = &cfg->cls[c];
        if (!k->defined)
            continue;
        printf("  Cyclic #%d - [%s], tolerance %s, priority %d, cpu %d:", c + 1,
               plc_format_duration(k->cycle_ns, a, sizeof a),
               plc_format_duration(k->tolerance_ns, b, sizeof b), plc_config_class_priority(cfg, c),
               plc_config_class_cpu(cfg, c));
        for (int s = 0; s < k->nprograms; s++)
            printf(" %s", cfg->program[k->program[s]].name);
        printf("\n");
    }
}

/* The worst-case load of each class on the emulated target (plc_config_class_demand_ns),
 * when the table has measured costs (a cost_table or `instructions`): printed, and a
 * warning on stderr (exit status unchanged) for each class with programs whose demand
 * exceeds its cycle. A table of fixed costs and loads only gets neither (a load's spike,
 * counted at every release, would make the bound meaningless). Returns the warnings. */
static int check_load(const PlcConfig *cfg)
{
    char a[32], b[32], d[32];
    int measured = plc_config_has_instructions(cfg), over = 0;
    if (!measured)
        return 0;
    printf("worst case on the X20CP1486 (%g ns per instruction; own + higher classes' "
           "demand within one cycle):\n", cfg->ns_per_instruction);
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        const PlcClassCfg *k = &cfg->cls[c];
        int64_t own, demand;
        if (!k->defined)
            continue;
        demand = plc_config_class_demand_ns(cfg, c, &own);
        printf("  Cyclic #%d - [%s]: own %s, demand %s = %.1f %% of its cycle\n", c + 1,
               plc_format_duration(k->cycle_ns, a, sizeof a),
               plc_format_duration(own, b, sizeof b), plc_format_duration(demand, d, sizeof d),
               100.0 * (double)demand / (double)k->cycle_ns);
        if (k->nprograms > 0 && demand > k->cycle_ns) {
            fprintf(stderr, "plc: warning: task class #%d does not fit the target: worst-case "
                    "demand %s (its programs %s + higher classes) exceeds its cycle %s\n", c + 1,
                    plc_format_duration(demand, d, sizeof d), plc_format_duration(own, b, sizeof b),
                    plc_format_duration(k->cycle_ns, a, sizeof a));
            over++;
        }
    }
    return over;
}

static int cmd_check(const Options *o)
{
    PlcConfig cfg;
    char err[PLC_ERR_MAX + 64];
    PlcRuntime *rt = make_runtime(o, &cfg);
    if (!rt)
        return 1;
    /* The I/O driver's options by the code `plc run` uses: its init (the files it names
     * read and checked, its variables declared), then its exit; no bus cycle. */
    if (plc_io_start(rt, err, sizeof err) != 0) {
        fprintf(stderr, "plc: %s\n", err);
        plc_runtime_destroy(rt);
        return 1;
    }
    plc_io_stop(rt);
    print_table(&cfg);
    check_load(&cfg);
    printf("ok\n");
    plc_runtime_destroy(rt);
    return 0;
}

/* plc vars: every process variable the programs declare in their init, then their exit. */
static int cmd_vars(const Options *o)
{
    PlcConfig cfg;
    char err[PLC_ERR_MAX + 64];
    PlcRuntime *rt = make_runtime(o, &cfg);
    if (!rt)
        return 1;
    rt->quiet = 1;
    if (plc_runtime_init(rt, err, sizeof err) != 0) {
        fprintf(stderr, "plc: %s\n", err);
        plc_runtime_destroy(rt);
        return 1;
    }
    plc_runtime_print_vars(rt, stdout);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    return 0;
}

/* Every output option against every input in use (the task table, its cost table, the files
 * the [io] and [service] options name) and against the other outputs, by device and inode
 * after links (common/same_file.h), before anything is written: `--trace tasks.cfg` used to
 * turn the table into trace JSON. 0, or 1 after the message naming both. */
static int check_outputs(const Options *o, const PlcConfig *cfg)
{
    struct { const char *what, *path; } in[2 + PLC_IO_OPTIONS_MAX +
                                           PLC_MAX_SERVICES * PLC_SERVICE_OPTIONS_MAX];
    const struct { const char *what, *path; } out[3] = {
        {"--trace", o->trace}, {"--profile", o->profile}, {"--retain", o->retain}};
    int nin = 0;
    in[nin].what = "the task table";
    in[nin++].path = cfg->source;
    if (cfg->cost_table_file[0]) {
        in[nin].what = "the cost table";
        in[nin++].path = cfg->cost_table_file;
    }
    for (int i = 0; i < cfg->io.noptions; i++) {
        const char *eq = strchr(cfg->io.option[i], '=');
        if (eq && eq[1]) {
            in[nin].what = "a file an [io] option names";
            in[nin++].path = eq + 1;
        }
    }
    for (int s = 0; s < cfg->nservices; s++)
        for (int i = 0; i < cfg->service[s].noptions; i++) {
            const char *eq = strchr(cfg->service[s].option[i], '=');
            if (eq && eq[1]) {
                in[nin].what = "a file a [service] option names";
                in[nin++].path = eq + 1;
            }
        }
    for (int a = 0; a < 3; a++) {
        if (!out[a].path)
            continue;
        SameFileId ida = same_file_id(out[a].path);
        for (int i = 0; i < nin; i++) {
            SameFileId idi = same_file_id(in[i].path);
            if (idi.exists && same_file(&ida, &idi)) {
                fprintf(stderr, "plc: %s %s is %s (%s): an output never replaces an input; "
                        "refused, nothing written\n", out[a].what, out[a].path, in[i].what,
                        in[i].path);
                return 1;
            }
        }
        for (int b = a + 1; b < 3; b++) {
            SameFileId idb = same_file_id(out[b].path);
            if (out[b].path && same_file(&ida, &idb)) {
                fprintf(stderr, "plc: %s %s and %s %s are the same file: refused, nothing "
                        "written\n", out[a].what, out[a].path, out[b].what, out[b].path);
                return 1;
            }
        }
    }
    return 0;
}

/* The output files, opened (or tried) before the run so that a bad path stops it at once,
 * not after hours. *tp: the trace or NULL. 0, or 1 after the message. */
static int open_outputs(const Options *o, const PlcConfig *cfg, PlcTrace *trace, PlcTrace **tp)
{
    char err[PLC_ERR_MAX + 64];
    *tp = NULL;
    if (o->profile) {
        FILE *f = fopen(o->profile, "w");
        if (!f) {
            fprintf(stderr, "plc: --profile %s: cannot write: %s\n", o->profile, strerror(errno));
            return 1;
        }
        fclose(f);
    }
    if (o->trace) {
        if (plc_trace_open(trace, o->trace, cfg, o->emulate ? "emulated x20cp1486" : "real time",
                           o->trace_max, err, sizeof err) != 0) {
            fprintf(stderr, "plc: %s\n", err);
            return 1;
        }
        *tp = trace;
    }
    return 0;
}

/* The run itself, on the emulated timeline or in real time; 0, or -1 (said why).
 * *wall_s: how long an emulated run took on the host. */
static int run_timeline(const Options *o, PlcRuntime *rt, PlcTrace *tp, double *wall_s)
{
    struct sigaction sa; /* SIGINT, SIGTERM, SIGHUP, SIGPIPE: since main (install_signals) */
    memset(&sa, 0, sizeof sa);
    PlcRunLimits lim = {o->cycles, o->duration_ns, &plc_signal_stop};
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    *wall_s = 0;
    if (!o->emulate) {
        PlcRtReport rep;
        PlcDoctorReport doc;
        char why[256];
        plc_doctor_check("/", rt->cfg.cpu >= 0 ? rt->cfg.cpu : 0, &doc);
        plc_doctor_summary(&doc, why, sizeof why);
        if (why[0]) /* a warning: said under --quiet too, e.g. into the journal */
            fprintf(stderr, "plc: warning: not real-time ready (%s): see `plc doctor`\n", why);
        reset_rt = rt;
        sa.sa_handler = on_reset; /* the operator's reset of service mode */
        sigaction(SIGUSR1, &sa, NULL);
        int rc = plc_rt_run(rt, &lim, tp, &rep);
        signal(SIGUSR1, SIG_IGN);
        reset_rt = NULL;
        if (!o->quiet)
            fprintf(stderr, "plc: real-time mode: %s, memory %s\n",
                    rep.realtime ? "SCHED_FIFO threads" : "ordinary threads",
                    rep.locked ? "locked" : "not locked");
        return rc;
    }
    plc_runtime_set_pace(rt, o->pace);
    int rc = plc_emulate_run(rt, &lim, tp);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    *wall_s = (double)(w1.tv_sec - w0.tv_sec) + (double)(w1.tv_nsec - w0.tv_nsec) / 1e9;
    return rc;
}

static int cmd_run(const Options *o)
{
    PlcConfig cfg;
    PlcRuntime *rt = make_runtime(o, &cfg);
    if (!rt)
        return 1;
    rt->quiet = o->quiet;
    PlcTrace trace, *tp;
    char err[PLC_ERR_MAX + 64];
    if (check_outputs(o, &cfg) != 0) {
        plc_runtime_destroy(rt);
        return 1;
    }
    if (o->emulate && cfg.cost_model == PLC_COST_MEASURED)
        fprintf(stderr, "plc: cost model 'measured' (host time x %g) is for calibration: this "
                "timeline is NOT deterministic\n", cfg.cpu_factor);
    if (plc_runtime_init(rt, err, sizeof err) != 0) {
        fprintf(stderr, "plc: %s\n", err);
        plc_runtime_destroy(rt);
        return 1;
    }
    /* After the init: a start refused there (a RETAIN file, a driver) leaves the outputs as
     * they were; a bad output path still stops the run before its first cycle. */
    if (open_outputs(o, &cfg, &trace, &tp) != 0) {
        plc_runtime_exit(rt);
        plc_runtime_destroy(rt);
        return 1;
    }
    double wall_s;
    int rc = run_timeline(o, rt, tp, &wall_s);
    if (plc_retain_final(rt) != 0)
        rc = -1;
    plc_runtime_exit(rt);
    if (tp) {
        int cut = plc_trace_close(tp, err, sizeof err);
        if (cut != 0)
            fprintf(stderr, "plc: %s%s\n", cut > 0 ? "warning: " : "", err);
        if (cut < 0)
            rc = -1;
    }
    plc_profile_print(stdout, rt);
    if (o->emulate) {
        /* The ratio with enough digits to be non-zero (a run slower than real time used to
         * print "= 0 x"), and none from a wall time too short to measure. */
        double x = wall_s > 0 ? (double)rt->elapsed_ns / 1e9 / wall_s : 0;
        if (wall_s > 0 && x > 0 && x < 1 && !(o->pace > 0))
            printf("emulation speed: %.3f s virtual in %.3f s wall = %.3g x real time\n",
                   (double)rt->elapsed_ns / 1e9, wall_s, x);
        else if (wall_s > 0 && x > 0)
            printf("emulation speed: %.3f s virtual in %.3f s wall = %.*f x real time\n",
                   (double)rt->elapsed_ns / 1e9, wall_s, o->pace > 0 ? 3 : x < 10 ? 1 : 0, x);
        else
            printf("emulation speed: %.3f s virtual in %.3f s wall (too short to measure)\n",
                   (double)rt->elapsed_ns / 1e9, wall_s);
    }
    if (o->pace > 0)
        printf("paced at %g x real time: %llu slips behind the wall clock, %.3f s in all\n",
               o->pace, (unsigned long long)rt->pace_slips, (double)rt->pace_slip_ns / 1e9);
    if (o->profile && plc_profile_write_json(o->profile, rt) != 0) {
        fprintf(stderr, "plc: --profile %s: cannot write: %s\n", o->profile, strerror(errno));
        rc = -1;
    }
    int status = rc != 0 ? 1 : rt->violations ? 2 : 0;
    plc_runtime_destroy(rt);
    return status;
}

/* plc doctor [--json] [--seconds S] [--cpu N] [--root DIR]: the readiness checks and a
 * latency run of S seconds (default 2, 0: none) at 0.4 ms on the PLC CPU. */
static int cmd_doctor(int argc, char **argv)
{
    const char *root = "/";
    int json = 0, cpu = sysconf(_SC_NPROCESSORS_ONLN) > 1 ? 1 : 0;
    double seconds = 2.0;
    for (int i = 2; i < argc; i++) {
        char *end;
        if (strcmp(argv[i], "--json") == 0) {
            json = 1;
            continue;
        }
        if (i + 1 >= argc)
            return bad("doctor: unknown option or missing value '%s'", argv[i]);
        const char *v = argv[++i];
        if (strcmp(argv[i - 1], "--root") == 0) {
            root = v;
        } else if (strcmp(argv[i - 1], "--seconds") == 0) {
            seconds = strtod(v, &end);
            if (end == v || *end || !(seconds >= 0 && seconds <= 3600))
                return bad("doctor: --seconds '%s' is not a number of seconds in [0, 3600]", v);
        } else if (strcmp(argv[i - 1], "--cpu") == 0) {
            long c = strtol(v, &end, 10);
            if (end == v || *end || c < 0 || c >= sysconf(_SC_NPROCESSORS_ONLN))
                return bad("doctor: --cpu '%s' is not an online CPU", v);
            cpu = (int)c;
        } else {
            return bad("doctor: unknown option '%s'", argv[i - 1]);
        }
    }
    PlcDoctorReport r;
    plc_doctor_check(root, cpu, &r);
    if (seconds > 0 && plc_doctor_latency(cpu, seconds, 400000, &r) != 0)
        fprintf(stderr, "plc: doctor: the latency run could not start a thread\n");
    plc_doctor_print(stdout, &r, json);
    return plc_doctor_ready(&r) ? PLC_DOCTOR_EXIT_READY : PLC_DOCTOR_EXIT_NOT_READY;
}

/* The binary's parts: programs, I/O drivers, services, subcommands. 0, or 1 after saying
 * which failed. */
static int register_parts(void)
{
    const char *what = plc_app_register() != 0         ? "the application failed to register its programs"
                       : plc_io_app_register() != 0      ? "an I/O driver failed to register"
                       : plc_service_app_register() != 0 ? "a service failed to register"
                       : plc_command_app_register() != 0 ? "a subcommand failed to register"
                                                         : NULL;
    if (what)
        fprintf(stderr, "plc: %s\n", what);
    return what != NULL;
}

/* The standard output of every command, checked at its end: a full disk or an I/O error is
 * a message and a non-zero status, never a cut listing with status 0. A reader that went
 * away (EPIPE, `plc run | head -1`) ends the output as documented for SIGPIPE, not an error. */
static int checked_stdout(int status)
{
    int e = fflush(stdout) != 0 ? errno : 0;
    if (!ferror(stdout) || e == EPIPE || pipe_closed)
        return status;
    /* e is 0 when the write that failed was an earlier flush: its errno is gone */
    fprintf(stderr, "plc: standard output: cannot write: %s\n",
            e ? strerror(e) : "an earlier write failed, the output is incomplete");
    return status ? status : 1;
}

static int dispatch(int argc, char **argv);

int main(int argc, char **argv)
{
    install_signals(argc > 1 ? argv[1] : "");
    return checked_stdout(dispatch(argc, argv));
}

static int dispatch(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 1;
    }
    if (register_parts())
        return 1;
    const char *cmd = argv[1];
    if (strcmp(cmd, "help") == 0 || strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(cmd, "config") == 0 && argc == 2) {
        PlcConfig cfg;
        if (read_config(default_config(), &cfg))
            return 1;
        plc_config_write(stdout, &cfg);
        return 0;
    }
    if (strcmp(cmd, "programs") == 0 && argc == 2) {
        for (int i = 0; i < plc_registry_count(); i++)
            printf("%s\n", plc_registry_at(i)->name);
        return 0;
    }
    if (strcmp(cmd, "doctor") == 0)
        return cmd_doctor(argc, argv);
    if (plc_command_find(cmd))
        return plc_command_find(cmd)(argc - 1, argv + 1);
    if (strcmp(cmd, "drivers") == 0 && argc == 2) {
        for (int i = 0; i < plc_io_driver_count(); i++)
            printf("%s\n", plc_io_driver_at(i)->name);
        return 0;
    }
    if (strcmp(cmd, "services") == 0 && argc == 2) {
        for (int i = 0; i < plc_service_count(); i++)
            printf("%s\n", plc_service_at(i)->name);
        return 0;
    }
    Options o;
    if (strcmp(cmd, "config") == 0 || strcmp(cmd, "programs") == 0 || strcmp(cmd, "drivers") == 0 ||
        strcmp(cmd, "services") == 0)
        return bad("'%s' takes no options", cmd);
    if (strcmp(cmd, "run") != 0 && strcmp(cmd, "check") != 0 && strcmp(cmd, "vars") != 0)
        return bad("unknown command '%s'", cmd);
    if (parse_options(argc, argv, &o) != 0)
        return 1;
    if (o.cold && !o.retain)
        return bad("--cold needs --retain FILE%s", "");
    if (o.trace_max && !o.trace)
        return bad("--trace-max needs --trace FILE%s", "");
    if (o.pace > 0 && !o.emulate)
        return bad("--pace needs --emulate x20cp1486 (real time is paced by the clock itself)%s", "");
    if (strcmp(cmd, "vars") == 0)
        return cmd_vars(&o);
    return strcmp(cmd, "run") == 0 ? cmd_run(&o) : cmd_check(&o);
}
