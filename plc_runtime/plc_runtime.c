/* plc_runtime.c -- the runtime object: resolves the configured programs, runs init and exit,
 * executes one cycle of a task class with its consistent input/output copy, computes the
 * emulated cost of each program, and records cycle-time violations and service mode. */
#include "plc_runtime/plc_runtime.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "plc_runtime/plc_clock.h"

int plc_runtime_missing_programs(const PlcConfig *cfg, char *out, size_t len)
{
    int n = 0;
    size_t used = 0;
    if (len)
        out[0] = '\0';
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        const PlcClassCfg *k = &cfg->cls[c];
        for (int s = 0; k->defined && s < k->nprograms; s++) {
            const PlcProgramCfg *p = &cfg->program[k->program[s]];
            if (p->load.defined || plc_registry_find(p->name))
                continue;
            if (used < len)
                used += (size_t)snprintf(out + used, len - used, "%s%s", n ? ", " : "", p->name);
            n++;
        }
    }
    return n;
}

static int resolve_program(PlcRuntime *rt, int i, int stub_missing, char *err, size_t errlen)
{
    const PlcProgramCfg *pc = &rt->cfg.program[i];
    PlcProgInst *in = &rt->prog[i];
    in->class_index = pc->class_index;
    const PlcProgram *reg = plc_registry_find(pc->name);
    if (pc->load.defined && reg) {
        /* Else the stand-in would silently keep running once the application is linked. */
        snprintf(err, errlen, "%s:%d: program '%s' is registered by the application and also "
                 "configured as a synthetic load (busy/jitter/spike): remove one",
                 rt->cfg.source, pc->line, pc->name);
        return -1;
    }
    if (pc->load.defined) {
        plc_load_program(&in->prog, &in->load, pc->name, &pc->load);
        return 0;
    }
    if (reg) {
        in->prog = *reg;
        return 0;
    }
    if (stub_missing) {
        memset(&in->prog, 0, sizeof in->prog);
        in->prog.name = pc->name;
        return 0;
    }
    snprintf(err, errlen, "%s:%d: unknown program '%s' in class %d (not registered, and no "
             "[program %s] section with busy = ... to make it a synthetic load)",
             rt->cfg.source, pc->ref_line, pc->name, pc->class_index + 1, pc->name);
    return -1;
}

volatile sig_atomic_t plc_signal_stop;

PlcRuntime *plc_runtime_create_ex(const PlcConfig *cfg, int emulated, int stub_missing,
                                  char *err, size_t errlen)
{
    PlcRuntime *rt = calloc(1, sizeof *rt);
    if (!rt) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    rt->cfg = *cfg;
    rt->emulated = emulated;
    rt->log_file = stderr;
    pthread_mutex_init(&rt->ext_lock, NULL);
    pthread_mutex_init(&rt->retain.lock, NULL);
    rt->retain.lock_fd = -1;
    for (int i = 0; i < rt->cfg.nprograms; i++) {
        if (rt->cfg.program[i].class_index < 0)
            continue; /* named only by a removed fault: never runs */
        if (resolve_program(rt, i, stub_missing, err, errlen) != 0) {
            plc_runtime_destroy(rt);
            return NULL;
        }
    }
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        PlcContext *ctx = &rt->ctx[c];
        ctx->rt = rt;
        ctx->class_index = c;
        ctx->current = -1;
        for (int s = 0; s < rt->cfg.cls[c].nprograms; s++)
            rt->prog[rt->cfg.cls[c].program[s]].slot = s;
    }
    rt->ext.rt = rt;
    rt->ext.class_index = PLC_EXTERNAL;
    rt->ext.current = -1;
    for (int f = 0; f < rt->cfg.nfaults; f++)
        rt->prog[rt->cfg.fault[f].program].has_fault = 1;
    if (plc_io_resolve(rt, err, errlen) != 0 || plc_services_resolve(rt, err, errlen) != 0) {
        plc_runtime_destroy(rt);
        return NULL;
    }
    return rt;
}

PlcRuntime *plc_runtime_create(const PlcConfig *cfg, int emulated, char *err, size_t errlen)
{
    return plc_runtime_create_ex(cfg, emulated, 0, err, errlen);
}

void plc_runtime_destroy(PlcRuntime *rt)
{
    if (!rt)
        return;
    pthread_mutex_destroy(&rt->ext_lock);
    pthread_mutex_destroy(&rt->retain.lock);
    plc_retain_unlock(&rt->retain);
    plc_record_free_all(rt);
    free(rt->io);
    free(rt);
}

/* --- init and exit ---------------------------------------------------------------------- */

int plc_runtime_set_retain(PlcRuntime *rt, const char *path, int cold, int64_t period_ns)
{
    if (!rt || !path || !path[0] || strlen(path) >= sizeof rt->retain.path || period_ns < 0)
        return PLC_ERR_ARG;
    if (rt->started)
        return PLC_ERR_STATE; /* the restore is part of the start */
    snprintf(rt->retain.path, sizeof rt->retain.path, "%s", path);
    rt->retain.cold = cold;
    rt->retain.period_ns = period_ns ? period_ns : PLC_RETAIN_PERIOD_NS;
    rt->retain.next_ns = rt->retain.period_ns;
    return PLC_OK;
}

/* Warm start: the saved RETAIN values replace the initial ones (all of them or none). A file
 * the reader refuses is never replaced by the first save (it may be the operator's parameter
 * file given by mistake, or a machine's only copy for another table): a warm start is refused
 * naming it and why; a cold start keeps it aside as FILE.refused. 0, or -1 with err. */
static int restore_retain(PlcRuntime *rt, char *err, size_t errlen)
{
    char why[PLC_ERR_MAX + PLC_RETAIN_PATH_MAX], aside[PLC_RETAIN_PATH_MAX + 64];
    char said[sizeof why + sizeof aside + 160];
    const char *what = said;
    const char *path = rt->retain.path;
    if (!path[0])
        return 0;
    if (rt->retain.cold) {
        int rc = plc_retain_check(rt, path, why, sizeof why);
        if (rc == PLC_RETAIN_REFUSED || rc == PLC_RETAIN_UNREADABLE) {
            if (plc_retain_set_aside(path, aside, sizeof aside, err, errlen) != 0)
                return -1; /* err: why it could not be kept; nothing is replaced then */
            snprintf(said, sizeof said, "cold reset: RETAIN variables start from their initial "
                     "values; the file was refused (%s) and is kept as %s", why, aside);
        } else if (rc == PLC_RETAIN_NOT_REGULAR) {
            snprintf(err, errlen, "--retain %s: refused: no RETAIN file can be written there", why);
            return -1;
        } else {
            what = "cold reset: RETAIN variables start from their initial values";
        }
    } else {
        int rc = plc_retain_restore(rt, path, why, sizeof why);
        if (rc == PLC_RETAIN_VALUE_REFUSED) {
            /* A file of ours for this layout whose value fails its check (a set a laxer
             * release accepted, a bit the checksum missed): refused as a loaded file would
             * be, the initial values used, the file kept aside for whoever needs its bytes. */
            if (plc_retain_set_aside(path, aside, sizeof aside, err, errlen) != 0)
                return -1;
            snprintf(said, sizeof said, "%s: RETAIN variables start from their initial values; "
                     "the file is kept as %s", why, aside);
            if (rt->log_file)
                fprintf(rt->log_file, "plc: %s\n", said);
            return 0;
        }
        if (rc < 0) {
            snprintf(err, errlen, "--retain %s: the start is refused and the file left as it is "
                     "(--cold starts from the initial values and keeps it aside as %s.refused)",
                     why, path);
            return -1;
        }
        what = rc > 0 ? "warm restart: RETAIN variables restored"
                      : "no retain file yet: RETAIN variables start from their initial values";
    }
    if (rt->log_file)
        fprintf(rt->log_file, "plc: %s: %s\n", path, what);
    return 0;
}

int plc_runtime_init(PlcRuntime *rt, char *err, size_t errlen)
{
    if (rt->retain.path[0] && plc_retain_lock(&rt->retain, err, errlen) != 0)
        return -1; /* before anything starts: a second PLC on the file drives nothing */
    if (plc_services_declare(rt, err, errlen) != 0 || plc_io_start(rt, err, errlen) != 0)
        return -1;
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        PlcContext *ctx = &rt->ctx[c];
        const PlcClassCfg *k = &rt->cfg.cls[c];
        ctx->in_init = 1;
        for (int s = 0; k->defined && s < k->nprograms; s++) {
            PlcProgInst *in = &rt->prog[k->program[s]];
            ctx->current = s;
            int rc = in->prog.init ? in->prog.init(ctx, in->prog.user) : 0;
            ctx->current = -1;
            if (rc != 0) {
                snprintf(err, errlen, "init of program '%s' (class #%d) failed with status %d",
                         in->prog.name, c + 1, rc);
                ctx->in_init = 0;
                plc_runtime_drain_logs(rt);
                plc_runtime_exit(rt);
                return -1;
            }
            in->initialised = 1;
        }
        ctx->in_init = 0;
    }
    if (restore_retain(rt, err, errlen) != 0) {
        plc_runtime_drain_logs(rt);
        plc_runtime_exit(rt);
        return -1;
    }
    /* Hand the initial values over, then give every class its first consistent copy. */
    plc_pv_table_seal(&rt->pv);
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        plc_pv_publish(&rt->pv, c, &rt->ctx[c].image);
    plc_pv_publish(&rt->pv, PLC_EXTERNAL, &rt->ext.image);
    if (rt->io) {
        plc_pv_publish(&rt->pv, PLC_IODRIVER, &rt->io->image);
        plc_pv_latch(&rt->pv, PLC_IODRIVER, &rt->io->image, &rt->io->scratch);
    }
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        plc_pv_latch(&rt->pv, c, &rt->ctx[c].image, &rt->ctx[c].scratch);
    plc_pv_latch(&rt->pv, PLC_EXTERNAL, &rt->ext.image, &rt->ext.scratch);
    rt->started = 1;
    plc_runtime_drain_logs(rt);
    return 0;
}

void plc_runtime_exit(PlcRuntime *rt)
{
    for (int c = PLC_CLASS_COUNT - 1; c >= 0; c--) {
        const PlcClassCfg *k = &rt->cfg.cls[c];
        for (int s = k->defined ? k->nprograms - 1 : -1; s >= 0; s--) {
            PlcProgInst *in = &rt->prog[k->program[s]];
            if (!in->initialised)
                continue;
            rt->ctx[c].current = s;
            if (in->prog.exit)
                in->prog.exit(&rt->ctx[c], in->prog.user);
            rt->ctx[c].current = -1;
            in->initialised = 0;
        }
    }
    plc_io_stop(rt);
    plc_runtime_drain_logs(rt);
    plc_runtime_flush_repeats(rt); /* the count of the last repeated message's copies */
}

/* --- one cycle ---------------------------------------------------------------------------- */

void plc_class_begin(PlcRuntime *rt, int c, uint64_t cycle, int64_t release_ns)
{
    PlcContext *ctx = &rt->ctx[c];
    ctx->cycle = cycle;
    ctx->release_ns = release_ns;
    plc_pv_latch(&rt->pv, c, &ctx->image, &ctx->scratch);
    plc_pv_force_apply(&rt->pv, &ctx->force, c, &ctx->image, &ctx->scratch);
}

void plc_class_end(PlcRuntime *rt, int c)
{
    plc_pv_publish(&rt->pv, c, &rt->ctx[c].image);
    if (c == 0)
        plc_handover_class1(rt); /* after the classes' hand-over: theirs is not delayed */
}

static int64_t fault_extra_ns(const PlcRuntime *rt, int prog, uint64_t cycle)
{
    int64_t extra = 0;
    for (int f = 0; f < rt->cfg.nfaults; f++) {
        const PlcFault *x = &rt->cfg.fault[f];
        if (x->program == prog && cycle >= x->first && cycle <= x->last)
            extra += x->extra_ns;
    }
    return extra;
}

static int64_t fixed_cost_ns(const PlcRuntime *rt, int prog)
{
    return plc_config_program_cost_ns(&rt->cfg, prog);
}

int64_t plc_class_run_program(PlcRuntime *rt, int c, int slot)
{
    PlcContext *ctx = &rt->ctx[c];
    int pi = rt->cfg.cls[c].program[slot];
    PlcProgInst *in = &rt->prog[pi];
    int64_t extra = in->has_fault ? fault_extra_ns(rt, pi, ctx->cycle) : 0;
    int measure = !rt->emulated || rt->cfg.cost_model == PLC_COST_MEASURED;
    int64_t t0 = measure ? plc_mono_ns() : 0;
    int64_t cost;
    __atomic_store_n(&ctx->current, slot, __ATOMIC_RELAXED); /* the watchdog names it */
    in->reported = 0;
    if (in->prog.cyclic)
        in->prog.cyclic(ctx, in->prog.user);
    if (!rt->emulated) {
        plc_burn_cpu_ns(extra);
        cost = plc_mono_ns() - t0;
    } else if (rt->cfg.cost_model == PLC_COST_MEASURED) {
        cost = (int64_t)llround((double)(plc_mono_ns() - t0) * rt->cfg.cpu_factor) + extra;
    } else if (rt->cfg.cost_model == PLC_COST_REPORTED && in->reported) {
        cost = in->reported_ns + extra;
    } else {
        cost = fixed_cost_ns(rt, pi) + extra;
    }
    __atomic_store_n(&ctx->current, -1, __ATOMIC_RELAXED);
    plc_stat_add(&in->run, cost);
    if (rt->emulated)
        plc_stat_add(&in->net, cost); /* real time: the caller adds the CPU time */
    return cost;
}

/* --- violations and service mode -------------------------------------------------------- */

void plc_runtime_violation(PlcRuntime *rt, int c, uint64_t cycle, int program,
                           int64_t release_ns, int64_t start_ns, int64_t detected_ns)
{
    const PlcClassCfg *k = &rt->cfg.cls[c];
    uint32_t slot = __atomic_fetch_add(&rt->nviol_reserved, 1, __ATOMIC_ACQ_REL);
    __atomic_add_fetch(&rt->violations, 1, __ATOMIC_RELAXED);
    __atomic_add_fetch(&rt->prof[c].violations, 1, __ATOMIC_RELAXED);
    if (slot < PLC_MAX_VIOLATION_RECORDS) {
        PlcViolation *v = &rt->viol[slot];
        v->class_index = c;
        v->cycle = cycle;
        v->program = program;
        v->release_ns = release_ns;
        v->deadline_ns = release_ns + k->cycle_ns + k->tolerance_ns;
        v->start_ns = start_ns;
        v->detected_ns = detected_ns;
        __atomic_store_n(&v->ready, 1, __ATOMIC_RELEASE);
    }
    if (rt->cfg.reaction == PLC_REACT_SERVICE)
        __atomic_store_n(&rt->service_mode, 1, __ATOMIC_RELEASE);
}

void plc_runtime_enter_service_mode(PlcRuntime *rt, int64_t now_ns)
{
    __atomic_store_n(&rt->service_mode, 1, __ATOMIC_RELEASE);
    if (rt->safe_stop_called)
        return;
    rt->safe_stop_called = 1;
    rt->service_ns = now_ns;
    plc_runtime_drain_logs(rt);
    if (rt->log_file) {
        plc_log_time(rt->log_file, now_ns);
        fprintf(rt->log_file, " SERVICE MODE: cyclic task classes stopped; calling %d "
                "safe-stop hook(s); the process and its interfaces stay alive\n", rt->nsafe_stop);
    }
    for (int i = 0; i < rt->nsafe_stop; i++)
        rt->safe_stop[i].fn(rt->safe_stop[i].user);
}

void plc_runtime_set_between(PlcRuntime *rt, PlcBetweenFn fn, void *user)
{
    rt->between = fn;
    rt->between_user = user;
}

int plc_runtime_set_pace(PlcRuntime *rt, double factor)
{
    if (!rt || !(factor >= 0.0) || factor > PLC_FACTOR_MAX)
        return PLC_ERR_ARG;
    rt->pace = factor;
    return PLC_OK;
}

int plc_runtime_service_reset(PlcRuntime *rt, int64_t now_ns)
{
    if (!rt || !__atomic_load_n(&rt->service_mode, __ATOMIC_ACQUIRE))
        return PLC_ERR_STATE;
    plc_runtime_drain_logs(rt);
    if (rt->log_file) {
        plc_log_time(rt->log_file, now_ns);
        fprintf(rt->log_file, " SERVICE RESET: leaving service mode; the cyclic task classes "
                "restart on their grid\n");
    }
    rt->safe_stop_called = 0;
    __atomic_add_fetch(&rt->service_resets, 1, __ATOMIC_RELEASE);
    __atomic_store_n(&rt->service_mode, 0, __ATOMIC_RELEASE);
    return PLC_OK;
}

const char *plc_runtime_program_name(const PlcRuntime *rt, int program)
{
    if (program == PLC_PROG_NOT_STARTED)
        return "(cycle not started)";
    if (program < 0 || program >= rt->cfg.nprograms)
        return "(between programs)";
    return rt->cfg.program[program].name;
}

static void print_ms(FILE *f, int64_t ns)
{
    fprintf(f, "%lld.%06lld ms", (long long)(ns / 1000000), (long long)(ns % 1000000));
}

static void print_violation(const PlcRuntime *rt, const PlcViolation *v)
{
    FILE *f = rt->log_file;
    const PlcClassCfg *k = &rt->cfg.cls[v->class_index];
    char a[32], b[32];
    plc_log_time(f, v->detected_ns);
    fprintf(f, " CYCLE-TIME VIOLATION: task class #%d (cycle %s, tolerance %s) cycle %llu, ",
            v->class_index + 1, plc_format_duration(k->cycle_ns, a, sizeof a),
            plc_format_duration(k->tolerance_ns, b, sizeof b), (unsigned long long)v->cycle);
    if (v->program >= 0)
        fprintf(f, "program %s running", plc_runtime_program_name(rt, v->program));
    else
        fputs(v->program == PLC_PROG_NOT_STARTED ? "not started by its deadline" : "between programs",
              f);
    fprintf(f, "; release ");
    print_ms(f, v->release_ns);
    fprintf(f, ", start ");
    if (v->start_ns >= 0)
        print_ms(f, v->start_ns);
    else
        fprintf(f, "-");
    fprintf(f, ", deadline ");
    print_ms(f, v->deadline_ns);
    fprintf(f, ", detected ");
    print_ms(f, v->detected_ns);
    fprintf(f, "; reaction: %s\n", rt->cfg.reaction == PLC_REACT_SERVICE ? "service mode" : "log");
}

static const char *const LEVEL_NAME[] = {"ERROR", "WARN", "INFO", "DEBUG"};

/* What plc_fail's reaction to a failure of this severity is. */
static const char *failure_reaction(const PlcRuntime *rt, PlcSeverity s)
{
    if (s == PLC_FAIL_FATAL || (s == PLC_FAIL_ERROR && rt->cfg.failure_reaction == PLC_REACT_SERVICE))
        return "service mode";
    return "log";
}

static uint64_t repeat_key(int program, int level, int status, const char *msg)
{
    uint64_t h = 14695981039346656037ULL;
    int v[3] = {program, level, status};
    const unsigned char *b = (const unsigned char *)v;
    for (size_t i = 0; i < sizeof v; i++)
        h = (h ^ b[i]) * 1099511628211ULL;
    for (const unsigned char *p = (const unsigned char *)msg; *p; p++)
        h = (h ^ *p) * 1099511628211ULL;
    return h;
}

/* The line about the copies of one of class c's messages not printed, if any. */
static void repeat_flush(PlcRuntime *rt, int c, PlcRepeatKey *k, const char *what)
{
    if (!k->hidden)
        return;
    if (rt->log_file) {
        plc_log_time(rt->log_file, k->last_ns);
        fprintf(rt->log_file, " #%d the %s \"%s\" %llu more time(s) since ", c + 1, what, k->text,
                (unsigned long long)k->hidden);
        print_ms(rt->log_file, k->said_ns);
        fprintf(rt->log_file, ", not printed (%llu so far)\n", (unsigned long long)k->seen);
    }
    k->hidden = 0;
}

/* The slot of key: its own, else a free one or the one seen longest ago (said first). Slots
 * not seen for a period are said and freed: the message comes anew, printed again. */
static PlcRepeatKey *repeat_slot(PlcRuntime *rt, int c, PlcRepeat *r, uint64_t key,
                                 const char *text, int64_t t_ns, const char *what)
{
    PlcRepeatKey *own = NULL, *oldest = &r->k[0];
    for (int i = 0; i < PLC_REPEAT_KEYS; i++) {
        PlcRepeatKey *k = &r->k[i];
        if (k->seen && k->key != key && t_ns - k->last_ns > PLC_REPEAT_PERIOD_NS) {
            repeat_flush(rt, c, k, what);
            k->seen = 0;
        }
        if (k->seen && k->key == key)
            own = k;
        if (!k->seen ? oldest->seen != 0 : oldest->seen && k->last_ns < oldest->last_ns)
            oldest = k;
    }
    if (own)
        return own;
    repeat_flush(rt, c, oldest, what);
    memset(oldest, 0, sizeof *oldest);
    oldest->key = key;
    snprintf(oldest->text, sizeof oldest->text, "%s", text);
    return oldest;
}

/* Whether to print a message of class c with this key at t_ns (see PlcRepeat). */
static int repeat_print(PlcRuntime *rt, int c, PlcRepeat *r, uint64_t key, const char *text,
                        int64_t t_ns, const char *what)
{
    PlcRepeatKey *k = repeat_slot(rt, c, r, key, text, t_ns, what);
    k->seen++;
    k->last_ns = t_ns;
    if (k->seen <= PLC_REPEAT_SHOWN) {
        k->said_ns = t_ns;
        return 1;
    }
    k->hidden++;
    if (t_ns - k->said_ns >= PLC_REPEAT_PERIOD_NS) {
        repeat_flush(rt, c, k, what);
        k->said_ns = t_ns;
    }
    return 0;
}

void plc_runtime_flush_repeats(PlcRuntime *rt)
{
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        for (int i = 0; i < PLC_REPEAT_KEYS; i++) {
            repeat_flush(rt, c, &rt->ctx[c].log_repeat.k[i], "message");
            repeat_flush(rt, c, &rt->ctx[c].fail_repeat.k[i], "failure");
        }
    if (rt->log_file)
        fflush(rt->log_file);
}

/* Failures raised since the last drain, oldest first, per class; those overwritten before
 * this look are counted and said. */
static void drain_failures(PlcRuntime *rt)
{
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        PlcFailureRing *r = &rt->ctx[c].failures;
        uint64_t head = __atomic_load_n(&r->head, __ATOMIC_ACQUIRE);
        if (head - r->printed > PLC_FAILURE_SLOTS) {
            uint64_t lost = head - PLC_FAILURE_SLOTS - r->printed;
            r->lost += lost;
            r->printed = head - PLC_FAILURE_SLOTS;
            if (rt->log_file)
                fprintf(rt->log_file, "plc: task class #%d raised %llu failure(s) faster than they "
                        "could be printed: not printed\n", c + 1, (unsigned long long)lost);
        }
        for (PlcFailure f; r->printed < head; r->printed++) {
            if (plc_failure_get(r, r->printed, &f) != 0 || !rt->log_file)
                continue;
            if (!repeat_print(rt, c, &rt->ctx[c].fail_repeat,
                              repeat_key(0, (int)f.severity, f.status, f.msg) ^
                              repeat_key(1, 0, 0, f.program), f.msg, f.t_ns, "failure"))
                continue;
            plc_log_time(rt->log_file, f.t_ns);
            fprintf(rt->log_file, " #%d %s FAILURE %s, status %d: %s; reaction: %s\n", f.task_class,
                    f.program, plc_severity_name(f.severity), f.status, f.msg,
                    failure_reaction(rt, f.severity));
        }
    }
}

void plc_runtime_drain_logs(PlcRuntime *rt)
{
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        PlcLogRing *r = &rt->ctx[c].log;
        const PlcLogEntry *e;
        while ((e = plc_log_ring_peek(r)) != NULL) {
            if (rt->log_file && (!rt->quiet || e->level <= PLC_LOG_WARN) &&
                repeat_print(rt, c, &rt->ctx[c].log_repeat,
                             repeat_key(e->program, e->level, 0, e->msg), e->msg, e->t_ns,
                             "message")) {
                plc_log_time(rt->log_file, e->t_ns);
                fprintf(rt->log_file, " #%d %s %s: %s\n", c + 1, plc_runtime_program_name(rt, e->program),
                        LEVEL_NAME[e->level & 3], e->msg);
            }
            plc_log_ring_release(r);
        }
    }
    drain_failures(rt);
    uint32_t reserved = __atomic_load_n(&rt->nviol_reserved, __ATOMIC_ACQUIRE);
    uint32_t limit = reserved < PLC_MAX_VIOLATION_RECORDS ? reserved : PLC_MAX_VIOLATION_RECORDS;
    while (rt->nviol_printed < limit &&
           __atomic_load_n(&rt->viol[rt->nviol_printed].ready, __ATOMIC_ACQUIRE)) {
        if (rt->log_file)
            print_violation(rt, &rt->viol[rt->nviol_printed]);
        rt->nviol_printed++;
    }
    if (reserved > PLC_MAX_VIOLATION_RECORDS && !rt->overflow_noted && rt->log_file &&
        rt->nviol_printed == PLC_MAX_VIOLATION_RECORDS) {
        rt->overflow_noted = 1;
        fprintf(rt->log_file, "plc: more than %d cycle-time violations: further ones are counted "
                "in the profile, not logged\n", PLC_MAX_VIOLATION_RECORDS);
    }
    if (rt->log_file)
        fflush(rt->log_file);
}

/* --- the public API (plc_api.h; process variables: plc_pv.c, failures: plc_failure.c) --- */

/* The getters answer 0 (PLC_ERR_ARG for the class) on a NULL context rather than crash. */
int64_t plc_cycle_start_ns(const PlcContext *ctx) { return ctx ? ctx->release_ns : 0; }
int64_t plc_cycle_time_ns(const PlcContext *ctx)
{
    if (!ctx || ctx->class_index >= PLC_CLASS_COUNT)
        return 0;
    return ctx->rt->cfg.cls[ctx->class_index].cycle_ns;
}
uint64_t plc_cycle_count(const PlcContext *ctx) { return ctx ? ctx->cycle : 0; }
int plc_task_class(const PlcContext *ctx) { return ctx ? ctx->class_index + 1 : PLC_ERR_ARG; }
int plc_is_emulated(const PlcContext *ctx) { return ctx ? ctx->rt->emulated : 0; }

static PlcProgInst *current_inst(PlcContext *ctx)
{
    if (!ctx || ctx->class_index >= PLC_CLASS_COUNT || ctx->current < 0)
        return NULL;
    return &ctx->rt->prog[ctx->rt->cfg.cls[ctx->class_index].program[ctx->current]];
}

void plc_report_cost_ns(PlcContext *ctx, int64_t target_ns)
{
    PlcProgInst *in = current_inst(ctx);
    if (!in || target_ns < 0)
        return;
    /* Clamped: an absurd report must not overflow the virtual clock (it is a violation). */
    in->reported_ns = target_ns < PLC_DURATION_MAX_NS ? target_ns : PLC_DURATION_MAX_NS;
    in->reported = 1;
}

void plc_report_instructions(PlcContext *ctx, uint64_t count)
{
    if (!ctx)
        return;
    double ns = (double)count * ctx->rt->cfg.ns_per_instruction;
    plc_report_cost_ns(ctx, ns < (double)PLC_DURATION_MAX_NS ? (int64_t)llround(ns)
                                                             : PLC_DURATION_MAX_NS);
}

void plc_log(PlcContext *ctx, PlcLogLevel level, const char *fmt, ...)
{
    if (!ctx || ctx->class_index >= PLC_CLASS_COUNT)
        return;
    PlcLogEntry *e = plc_log_ring_reserve(&ctx->log);
    if (!e)
        return;
    PlcRuntime *rt = ctx->rt;
    e->t_ns = rt->emulated ? (ctx->now_ns > ctx->release_ns ? ctx->now_ns : ctx->release_ns)
                           : (rt->epoch_ns ? plc_mono_ns() - rt->epoch_ns : 0);
    e->level = (int)level;
    e->program = -1;
    if (ctx->current >= 0)
        e->program = rt->cfg.cls[ctx->class_index].program[ctx->current];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    plc_log_ring_commit(&ctx->log);
}

int plc_register_safe_stop(PlcContext *ctx, PlcSafeStopFn fn, void *user)
{
    if (!ctx || !fn)
        return PLC_ERR_ARG;
    PlcRuntime *rt = ctx->rt;
    if (rt->started)
        return PLC_ERR_STATE;
    if (rt->nsafe_stop >= PLC_MAX_SAFE_STOP)
        return PLC_ERR_FULL;
    rt->safe_stop[rt->nsafe_stop].fn = fn;
    rt->safe_stop[rt->nsafe_stop].user = user;
    rt->nsafe_stop++;
    return PLC_OK;
}
