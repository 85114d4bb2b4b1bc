/* plc_emulate.c -- discrete-event, single-core, fixed-priority preemptive scheduler on a
 * virtual clock (ns). A class's programs execute (host code) when its cycle first gets the
 * virtual CPU, on the input copy latched then; their costs are consumed over virtual time,
 * preempted by higher classes, and the outputs are handed over at the virtual cycle end.
 * Semantics of B&R's tolerance: cycle k is released at (k-1)*cycle, starts no earlier than
 * the end of cycle k-1 (an overrun delays the next start), and is a cycle-time violation if
 * it is still running, or not even started, at release + cycle + tolerance.
 * The I/O driver (plc_iodriver.h) is the outside world: its bus cycle runs at every k x the
 * class-#1 cycle, before anything else at that instant (so class #1 latches its inputs), and
 * consumes no virtual CPU. Services (plc_service.h) are polled at the same instants, before
 * the bus cycle, at zero PLC cost; with a pace (plc_runtime_set_pace) each instant waits for
 * its wall-clock time first. */
#include "plc_runtime/plc_emulate.h"

#include <errno.h>
#include <string.h>

#include "plc_runtime/plc_clock.h"

typedef struct EmuJob {
    int active, started, violated;
    uint64_t cycle;
    int64_t release, deadline, start;
    int64_t total, consumed;
    int64_t cost[PLC_MAX_CLASS_PROGRAMS];
} EmuJob;

typedef struct EmuClass {
    int enabled;
    int64_t period;
    int64_t budget;             /* cycle + tolerance */
    int64_t next_release;
    uint64_t released;
    uint64_t flagged_ahead;     /* last cycle flagged before its release (not started) */
    EmuJob job;
} EmuClass;

typedef struct Emu {
    PlcRuntime *rt;
    PlcTrace *trace;
    EmuClass cls[PLC_CLASS_COUNT];
    int64_t t;
    int counted;            /* class whose cycles --cycles counts */
    int stop;
    int64_t next_bus;       /* next bus instant; INT64_MAX without a driver, services, pace */
    int64_t bus_period;     /* class #1's cycle (the first defined class's without [io]) */
    int64_t between_t;      /* the last bus instant PlcRunLimits.between saw */
    const PlcRunLimits *lim;
    int64_t wall0;          /* paced: CLOCK_MONOTONIC of virtual time 0, moved on by slips */
} Emu;

/* Paced: wait until the wall-clock time of virtual instant t. Behind it by more than
 * PLC_PACE_SLACK_NS (a host stall, a host too slow for the factor): the timeline is
 * re-anchored there, so it runs on later, never faster to catch up and never skipping. */
static void pace(Emu *e, int64_t t)
{
    PlcRuntime *rt = e->rt;
    int64_t due = e->wall0 + (int64_t)((double)t / rt->pace), now = plc_mono_ns();
    if (now - due > PLC_PACE_SLACK_NS) {
        if (rt->pace_slips++ == 0 && rt->log_file) {
            plc_log_time(rt->log_file, t);
            fprintf(rt->log_file, " paced emulation: the host fell %.0f ms behind the wall "
                    "clock at %g x real time (a stall, or too slow for this pace): the timeline "
                    "runs on later from here (said once; counted at the end)\n",
                    (double)(now - due) / 1e6, rt->pace);
        }
        rt->pace_slip_ns += now - due;
        e->wall0 += now - due;
        return;
    }
    struct timespec ts = {(time_t)(due / 1000000000LL), (long)(due % 1000000000LL)};
    while (due > now && clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR &&
           !(e->lim->stop && *e->lim->stop))
        ;
}

/* The non-cyclic world once per bus instant: the pace, the between hook (an observer of
 * the instant before: a test's, plc demo's), then the services. */
static void between(Emu *e, int64_t t)
{
    PlcRuntime *rt = e->rt;
    if (t <= e->between_t)
        return;
    e->between_t = t;
    rt->elapsed_ns = t;
    if (rt->pace > 0)
        pace(e, t);
    if (rt->between)
        rt->between(rt, t, rt->between_user);
    plc_services_poll(rt, t);
}

/* 1 when a paced run was asked to stop (checked at every instant: a paced timeline is slow). */
static int pace_stopped(const Emu *e)
{
    return e->rt->pace > 0 && e->lim->stop && *e->lim->stop;
}

/* The bus instant t: the non-cyclic world, then the bus cycle (when there is a driver). */
static void bus_instant(Emu *e, int64_t t)
{
    between(e, t);
    if (e->rt->io)
        plc_io_bus_cycle(e->rt, t);
    e->next_bus += e->bus_period;
}

static void start_job(Emu *e, int c)
{
    PlcRuntime *rt = e->rt;
    EmuJob *j = &e->cls[c].job;
    const PlcClassCfg *k = &rt->cfg.cls[c];
    j->started = 1;
    j->start = e->t;
    j->total = 0;
    plc_class_begin(rt, c, j->cycle, j->release);
    for (int s = 0; s < k->nprograms; s++) {
        rt->ctx[c].now_ns = e->t + j->total;
        j->cost[s] = plc_class_run_program(rt, c, s);
        j->total += j->cost[s];
    }
    PlcClassProfile *p = &rt->prof[c];
    plc_stat_add(&p->latency, j->start - j->release);
    plc_hist_add(p, j->start - j->release);
}

/* Trace the pieces of each program that ran in [t0, t0 + (c1 - c0)). */
static void trace_segment(Emu *e, int c, int64_t t0, int64_t c0, int64_t c1)
{
    const PlcRuntime *rt = e->rt;
    const EmuJob *j = &e->cls[c].job;
    int64_t cs = 0;
    for (int s = 0; s < rt->cfg.cls[c].nprograms && cs < c1; s++) {
        int64_t ce = cs + j->cost[s];
        int64_t a = cs > c0 ? cs : c0, b = ce < c1 ? ce : c1;
        if (b > a)
            plc_trace_slice(e->trace, c, rt->cfg.program[rt->cfg.cls[c].program[s]].name,
                            "program", j->cycle, t0 + (a - c0), b - a);
        cs = ce;
    }
}

/* cfg index of the program at consumed position, for a violation record. */
static int program_at(const Emu *e, int c)
{
    const EmuJob *j = &e->cls[c].job;
    const PlcClassCfg *k = &e->rt->cfg.cls[c];
    if (!j->started)
        return PLC_PROG_NOT_STARTED;
    int64_t cs = 0;
    for (int s = 0; s < k->nprograms; s++) {
        cs += j->cost[s];
        if (j->consumed < cs)
            return k->program[s];
    }
    return PLC_PROG_NONE;
}

static void finish_job(Emu *e, int c, const PlcRunLimits *lim)
{
    PlcRuntime *rt = e->rt;
    EmuJob *j = &e->cls[c].job;
    plc_class_end(rt, c);
    PlcClassProfile *p = &rt->prof[c];
    p->cycles++;
    plc_stat_add(&p->run, e->t - j->start);
    plc_stat_add(&p->response, e->t - j->release);
    p->busy_ns += j->total;
    if (e->trace) {
        char name[48];
        snprintf(name, sizeof name, "Cyclic #%d cycle", c + 1);
        plc_trace_slice(e->trace, c, name, "cycle", j->cycle, j->start, e->t - j->start);
    }
    j->active = 0;
    if (c == e->counted && lim->cycles && p->cycles >= lim->cycles)
        e->stop = 1;
}

/* The first cycle of class k that is neither released nor flagged: a cycle is released only
 * when the one before it ended, so while a long overrun runs on, the next cycles wait here. */
static uint64_t next_unreleased(const EmuClass *k)
{
    return (k->flagged_ahead > k->released ? k->flagged_ahead : k->released) + 1;
}

static int64_t unreleased_deadline(const EmuClass *k)
{
    return (int64_t)(next_unreleased(k) - 1) * k->period + k->budget;
}

/* Record a violation at e->t; 1 when the reaction (service mode) ends the timeline. */
static int violation(Emu *e, int c, uint64_t cycle, int program, int64_t release, int64_t start)
{
    PlcRuntime *rt = e->rt;
    plc_runtime_violation(rt, c, cycle, program, release, start, e->t);
    plc_trace_instant(e->trace, c, "cycle-time violation", cycle, e->t);
    if (rt->cfg.reaction != PLC_REACT_SERVICE)
        return 0;
    plc_trace_instant(e->trace, c, "service mode", cycle, e->t);
    plc_runtime_enter_service_mode(rt, e->t);
    e->stop = 1;
    return 1;
}

/* A program's failure asked for service mode while its cycle ran: the timeline stops at the
 * virtual time it was raised. */
static void failure_service_mode(Emu *e, int c)
{
    PlcFailure f;
    int64_t t = plc_failures_latest(&e->rt->ctx[c], &f, 1) == 1 ? f.t_ns : e->t;
    plc_trace_instant(e->trace, c, "service mode", e->cls[c].job.cycle, t);
    plc_runtime_enter_service_mode(e->rt, t);
    e->stop = 1;
}

static void check_deadlines(Emu *e)
{
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        EmuClass *k = &e->cls[c];
        EmuJob *j = &k->job;
        if (!k->enabled)
            continue;
        if (j->active && !j->violated && j->deadline <= e->t) {
            j->violated = 1;
            if (violation(e, c, j->cycle, program_at(e, c), j->release, j->started ? j->start : -1))
                return;
        }
        /* Bounded: each pass moves one cycle on, and the deadlines move on by the period. */
        while (unreleased_deadline(k) <= e->t) {
            uint64_t m = next_unreleased(k);
            k->flagged_ahead = m;
            if (violation(e, c, m, PLC_PROG_NOT_STARTED, (int64_t)(m - 1) * k->period, -1))
                return;
        }
    }
}

static void release_due(Emu *e)
{
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        EmuClass *k = &e->cls[c];
        if (!k->enabled || k->job.active || k->next_release > e->t)
            continue;
        const PlcClassCfg *kc = &e->rt->cfg.cls[c];
        EmuJob *j = &k->job;
        j->active = 1;
        j->started = 0;
        j->consumed = 0;
        j->cycle = ++k->released;
        j->violated = j->cycle <= k->flagged_ahead; /* already counted before its release */
        j->release = k->next_release;
        j->deadline = j->release + kc->cycle_ns + kc->tolerance_ns;
        k->next_release += k->period;
    }
}

static int64_t next_event(const Emu *e, int running, int64_t tend)
{
    int64_t tn = tend < e->next_bus ? tend : e->next_bus;
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        const EmuClass *k = &e->cls[c];
        if (!k->enabled)
            continue;
        if (!k->job.active && k->next_release < tn)
            tn = k->next_release;
        if (k->job.active && !k->job.violated && k->job.deadline < tn)
            tn = k->job.deadline;
        if (unreleased_deadline(k) < tn)
            tn = unreleased_deadline(k);
    }
    if (running >= 0) {
        const EmuJob *j = &e->cls[running].job;
        if (e->t + (j->total - j->consumed) < tn)
            tn = e->t + (j->total - j->consumed);
    }
    return tn;
}

/* Service mode was left (plc_client_service_reset from `between`): every class starts again
 * at its next grid release at or after now; the cycles in between are not run (numbered on,
 * so a cycle's number stays its place on the grid) and not violations; the cycle that was
 * running when service mode came is dropped (its outputs were never handed over). */
static void rearm(Emu *e)
{
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        EmuClass *k = &e->cls[c];
        if (!k->enabled)
            continue;
        uint64_t n = (uint64_t)((e->t + k->period - 1) / k->period); /* releases before now */
        k->job.active = 0;
        k->released = n;
        k->flagged_ahead = n;
        k->next_release = (int64_t)n * k->period;
    }
}

static int pick_running(const Emu *e)
{
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        if (e->cls[c].job.active)
            return c;
    return -1;
}

int plc_emulate_run(PlcRuntime *rt, const PlcRunLimits *lim, PlcTrace *trace)
{
    Emu emu;
    Emu *e = &emu;
    memset(e, 0, sizeof *e);
    e->rt = rt;
    e->trace = trace;
    e->counted = -1;
    e->between_t = -1;
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        e->cls[c].enabled = rt->cfg.cls[c].defined;
        e->cls[c].period = rt->cfg.cls[c].cycle_ns;
        e->cls[c].budget = rt->cfg.cls[c].cycle_ns + rt->cfg.cls[c].tolerance_ns;
        if (e->cls[c].enabled && e->counted < 0)
            e->counted = c;
    }
    /* Bus instants at class #1's cycle ([io] needs class #1, plc_config_parse.c); without a
     * driver only when services, a between hook or a pace need them, so a plain table's
     * events stay its classes' own. */
    e->lim = lim;
    e->bus_period = rt->cfg.cls[0].defined ? rt->cfg.cls[0].cycle_ns
                    : e->counted >= 0 ? e->cls[e->counted].period : 0;
    e->next_bus = (rt->io || rt->nsvc > 0 || rt->pace > 0 || rt->between) && e->bus_period > 0
                  ? 0 : INT64_MAX;
    char err[PLC_ERR_MAX + 64];
    if (plc_services_start(rt, err, sizeof err) != 0) {
        if (rt->log_file)
            fprintf(rt->log_file, "plc: %s\n", err);
        return -1;
    }
    e->wall0 = plc_mono_ns();
    int64_t tend = lim->duration_ns > 0 ? lim->duration_ns : INT64_MAX;
    uint64_t steps = 0;
    for (;;) {
        if (e->stop || rt->service_mode) {
            /* Service mode with a driver: the bus runs on (the outputs frozen, the drives'
             * quick stop), until the run's end or a reset; without one the timeline ends. */
            if (!rt->io || !rt->service_mode || (lim->stop && *lim->stop) ||
                (e->stop && !rt->service_mode))
                break;
            /* Paced, the PLC is operated: like real time it waits in service mode for a
             * reset or the end of the run. */
            int64_t until = tend != INT64_MAX ? tend
                            : rt->pace > 0 ? INT64_MAX : rt->service_ns + PLC_SERVICE_BUS_NS;
            int resumed = 0;
            while (e->next_bus < until && !resumed && !pace_stopped(e)) {
                e->t = e->next_bus;
                between(e, e->t);
                resumed = !rt->service_mode;
                if (resumed)
                    break; /* the bus cycle of this instant runs below, before class #1 */
                plc_io_bus_cycle(rt, e->next_bus);
                e->next_bus += e->bus_period;
            }
            if (!resumed) {
                e->t = until < tend ? until : tend;
                break;
            }
            e->stop = 0;
            rearm(e);
        }
        if (e->t >= tend)
            break;
        if (lim->stop && (++steps & 0xffff) == 0 && *lim->stop)
            break;
        /* Bounded: next_event stops at every bus instant, so at most one is due here. */
        while (e->next_bus <= e->t) {
            bus_instant(e, e->next_bus);
            if (pace_stopped(e))
                e->stop = 1;
        }
        release_due(e);
        int run = pick_running(e);
        if (run >= 0 && !e->cls[run].job.started) {
            start_job(e, run);
            plc_runtime_drain_logs(rt);
            if (rt->service_mode) {
                failure_service_mode(e, run);
                continue; /* the loop's head: the bus runs on, or the timeline ends */
            }
        }
        if (run >= 0 && e->cls[run].job.consumed == e->cls[run].job.total) {
            finish_job(e, run, lim); /* a cycle that costs nothing */
            continue;
        }
        int64_t tn = next_event(e, run, tend);
        if (run >= 0) {
            EmuJob *j = &e->cls[run].job;
            if (trace)
                trace_segment(e, run, e->t, j->consumed, j->consumed + (tn - e->t));
            j->consumed += tn - e->t;
        }
        e->t = tn;
        if (run >= 0 && e->cls[run].job.consumed == e->cls[run].job.total)
            finish_job(e, run, lim);
        check_deadlines(e);
    }
    rt->elapsed_ns = e->t;
    plc_services_stop(rt);
    plc_runtime_drain_logs(rt);
    return 0;
}
