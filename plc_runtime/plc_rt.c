/* plc_rt.c -- the real-time scheduler: class threads, the watchdog, the I/O driver's bus
 * thread, one thread per service and the supervising main loop (non-real-time CPU: drains
 * logs, enters service mode and leaves it on a client's reset, watches the limits). */
#define _GNU_SOURCE
#include "plc_runtime/plc_rt.h"
#include "plc_runtime/plc_clock.h"
#include "plc_runtime/plc_log.h"

#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <semaphore.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#define STACK_BYTES (512 * 1024)
#define PREFAULT_BYTES (128 * 1024)
#define TRACE_EVENTS_PER_CLASS 200000
#define START_DELAY_NS 20000000LL   /* time for every thread to be in place before cycle 1 */
#define SUPERVISOR_PERIOD_NS 5000000LL
#define SERVICE_POLL_NS 1000000LL   /* a class thread in service mode looks for a reset */
#define RESUME_DELAY_NS 20000000LL  /* after a reset: time for every thread to be in place */

typedef struct RtEvent { uint64_t cycle; int slot; int64_t start, end; } RtEvent;

typedef struct RtClass {
    PlcRuntime *rt;
    int c;
    pthread_t thread;
    int created;
    volatile int running;
    volatile int done;          /* the thread left its loop (stop, service mode, --cycles) */
    volatile uint64_t cycle;    /* the last cycle started, 0 before the first */
    volatile int64_t release, start;
    volatile uint64_t flagged;  /* last cycle recorded as a violation */
    volatile uint32_t gen;      /* the service resets this class has resumed after: the
                                 * watchdog leaves it alone while rt->service_resets differs */
    int64_t prog_end[PLC_MAX_CLASS_PROGRAMS];
    RtEvent *events;
    size_t nevents, cap;
} RtClass;

/* A service's thread: SCHED_OTHER on nonrt_cpu, so the threads its library starts inherit
 * that CPU; its start, then its poll every period until the run stops, then its stop. */
typedef struct RtService {
    struct Rt *r;
    int i;
    pthread_t thread;
    int created;
    sem_t started;              /* posted once its start returned */
    int rc;
    char why[PLC_ERR_MAX + 128];
} RtService;

typedef struct Rt {
    PlcRuntime *rt;
    RtService svc[PLC_MAX_SERVICES];
    volatile int svc_go;        /* the epoch is set: services poll from now */
    RtClass cls[PLC_CLASS_COUNT];
    pthread_t watchdog;
    int watchdog_created;
    pthread_t io;               /* the I/O driver's bus cycle, on nonrt_cpu */
    int io_created;
    volatile int stop;
    sem_t wake;                 /* posted on service mode: the supervisor acts at once */
    volatile int64_t resume_ns; /* the last service reset: no class restarts before it */
    int counted;                /* class whose cycles --cycles counts */
    uint64_t max_cycles;        /* 0: no limit */
    int dma_fd;                 /* /dev/cpu_dma_latency held at 0, or -1 */
    cpu_set_t caller_cpus;      /* the caller's affinity, restored at the end */
    int restore_affinity;
} Rt;

static struct timespec to_ts(int64_t ns)
{
    struct timespec ts = {(time_t)(ns / 1000000000LL), (long)(ns % 1000000000LL)};
    return ts;
}

/* Sleep until absolute CLOCK_MONOTONIC time; 0 on time, -1 when asked to stop. */
static int sleep_until(Rt *r, int64_t abs_ns)
{
    struct timespec ts = to_ts(abs_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR)
        if (__atomic_load_n(&r->stop, __ATOMIC_ACQUIRE))
            return -1;
    return __atomic_load_n(&r->stop, __ATOMIC_ACQUIRE) ? -1 : 0;
}

/* Ctrl-C / SIGTERM / SIGUSR1 are the supervisor's business: the PLC threads never take them. */
static void block_stop_signals(void)
{
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);  /* plc_main.c stops on these too */
    sigaddset(&set, SIGPIPE);
    sigaddset(&set, SIGUSR1); /* plc_main.c: the operator's service reset */
    pthread_sigmask(SIG_BLOCK, &set, NULL);
}

static void prefault_stack(void)
{
    volatile char buf[PREFAULT_BYTES];
    memset((char *)buf, 0, sizeof buf);
}

/* Record a violation once per cycle, whoever (class thread or watchdog) sees it first. */
static void flag(Rt *r, RtClass *k, uint64_t cycle, int program, int64_t release, int64_t start,
                 int64_t detected)
{
    uint64_t f = __atomic_load_n(&k->flagged, __ATOMIC_ACQUIRE);
    while (f < cycle) {
        if (__atomic_compare_exchange_n(&k->flagged, &f, cycle, 0, __ATOMIC_ACQ_REL,
                                        __ATOMIC_ACQUIRE)) {
            plc_runtime_violation(k->rt, k->c, cycle, program, release, start, detected);
            if (__atomic_load_n(&k->rt->service_mode, __ATOMIC_ACQUIRE))
                sem_post(&r->wake); /* lock-free wake of the supervisor */
            return;
        }
    }
}

/* The class's own check at the end of a cycle: past release + cycle + tolerance, which
 * program was running at the deadline (or none had started). */
static void check_end(Rt *r, RtClass *k, uint64_t cycle, int64_t release, int64_t start,
                      int64_t end)
{
    const PlcClassCfg *kc = &k->rt->cfg.cls[k->c];
    int64_t deadline = release + kc->cycle_ns + kc->tolerance_ns;
    if (end <= deadline)
        return;
    int prog = PLC_PROG_NOT_STARTED;
    if (start <= deadline) {
        prog = PLC_PROG_NONE;
        for (int s = 0; s < kc->nprograms; s++)
            if (k->prog_end[s] > deadline) {
                prog = kc->program[s];
                break;
            }
    }
    flag(r, k, cycle, prog, release, start, end);
}

static void run_cycle(Rt *r, RtClass *k, uint64_t cycle, int64_t release, int64_t epoch)
{
    PlcRuntime *rt = k->rt;
    const PlcClassCfg *kc = &rt->cfg.cls[k->c];
    int64_t start = plc_mono_ns() - epoch;
    int64_t cpu0 = plc_thread_cpu_ns();
    /* Atomic, as every field the watchdog reads while this class runs (ThreadSanitizer). */
    __atomic_store_n(&k->release, release, __ATOMIC_RELAXED);
    __atomic_store_n(&k->start, start, __ATOMIC_RELAXED);
    __atomic_store_n(&k->cycle, cycle, __ATOMIC_RELEASE);
    __atomic_store_n(&k->running, 1, __ATOMIC_RELEASE);
    plc_class_begin(rt, k->c, cycle, release);
    int64_t cpu_prev = cpu0;
    for (int s = 0; s < kc->nprograms; s++) {
        int64_t t0 = k->events && k->nevents < k->cap ? plc_mono_ns() - epoch : 0;
        plc_class_run_program(rt, k->c, s);
        k->prog_end[s] = plc_mono_ns() - epoch;
        int64_t cpu_now = plc_thread_cpu_ns(); /* chained: one clock read per program */
        plc_stat_add(&rt->prog[kc->program[s]].net, cpu_now - cpu_prev);
        cpu_prev = cpu_now;
        if (k->events && k->nevents < k->cap)
            k->events[k->nevents++] = (RtEvent){cycle, s, t0, k->prog_end[s]};
    }
    plc_class_end(rt, k->c);
    int64_t end = plc_mono_ns() - epoch;
    /* Before 'running' drops: the watchdog, seeing this class idle, may flag the next cycle,
     * and a cycle flagged after a later one would be lost. */
    check_end(r, k, cycle, release, start, end);
    __atomic_store_n(&k->running, 0, __ATOMIC_RELEASE);
    if (k->events && k->nevents < k->cap)
        k->events[k->nevents++] = (RtEvent){cycle, -1, start, end};

    PlcClassProfile *p = &rt->prof[k->c];
    /* Atomic: the supervisor reads the count for --cycles while this class runs on. */
    __atomic_store_n(&p->cycles, p->cycles + 1, __ATOMIC_RELEASE);
    plc_stat_add(&p->run, end - start);
    plc_stat_add(&p->response, end - release);
    plc_stat_add(&p->latency, start - release);
    plc_hist_add(p, start - release);
    p->busy_ns += cpu_prev - cpu0; /* own CPU time: the load excludes preemption */
}

typedef struct ThreadArg { Rt *r; RtClass *k; } ThreadArg;

/* Service mode: the class waits (polling, off its grid) until the supervisor has left it,
 * then resumes on its grid at its first release at or after the reset's resume time; the
 * cycles in between are not run (numbered on, so a cycle's number stays its place on the
 * grid) and not violations. The cycle to run next, or 0 when asked to stop. */
static uint64_t wait_reset(Rt *r, RtClass *k)
{
    PlcRuntime *rt = k->rt;
    int64_t period = rt->cfg.cls[k->c].cycle_ns;
    for (;;) {
        uint32_t gen = __atomic_load_n(&rt->service_resets, __ATOMIC_ACQUIRE);
        if (gen != __atomic_load_n(&k->gen, __ATOMIC_RELAXED) &&
            !__atomic_load_n(&rt->service_mode, __ATOMIC_ACQUIRE)) {
            int64_t now = plc_mono_ns() - rt->epoch_ns;
            int64_t at = __atomic_load_n(&r->resume_ns, __ATOMIC_RELAXED);
            if (at < now + SERVICE_POLL_NS)
                at = now + SERVICE_POLL_NS; /* noticed late: still a release ahead */
            uint64_t next = (uint64_t)((at + period - 1) / period) + 1; /* release >= at */
            /* The cycles skipped count as flagged: the watchdog must not call them late. */
            uint64_t f = __atomic_load_n(&k->flagged, __ATOMIC_ACQUIRE);
            while (f < next - 1 && !__atomic_compare_exchange_n(&k->flagged, &f, next - 1, 0,
                                                                __ATOMIC_ACQ_REL, __ATOMIC_ACQUIRE))
                ;
            __atomic_store_n(&k->gen, gen, __ATOMIC_RELEASE); /* the watchdog looks again */
            return next;
        }
        if (sleep_until(r, plc_mono_ns() + SERVICE_POLL_NS) != 0)
            return 0;
    }
}

static void *class_main(void *arg)
{
    ThreadArg *ta = arg;
    Rt *r = ta->r;
    RtClass *k = ta->k;
    PlcRuntime *rt = k->rt;
    int64_t period = rt->cfg.cls[k->c].cycle_ns;
    int64_t epoch = rt->epoch_ns;
    uint64_t ran = 0;
    block_stop_signals();
    prefault_stack();
    for (uint64_t cycle = 1; !__atomic_load_n(&r->stop, __ATOMIC_ACQUIRE); cycle++) {
        int64_t release = (int64_t)(cycle - 1) * period;
        if (sleep_until(r, epoch + release) != 0)
            break;
        if (__atomic_load_n(&rt->service_mode, __ATOMIC_ACQUIRE) ||
            __atomic_load_n(&rt->service_resets, __ATOMIC_ACQUIRE) !=
                __atomic_load_n(&k->gen, __ATOMIC_RELAXED)) {
            /* Service mode: the cyclic classes stop until a reset (a reset that came while
             * this class was still in its overrun cycle is seen here too). */
            uint64_t next = wait_reset(r, k);
            if (next == 0)
                break;
            cycle = next - 1; /* the loop's increment: next, slept for at the top */
            continue;
        }
        run_cycle(r, k, cycle, release, epoch);
        if (k->c == r->counted && r->max_cycles && ++ran >= r->max_cycles)
            break; /* exactly --cycles cycles of the counted class */
    }
    __atomic_store_n(&k->done, 1, __ATOMIC_RELEASE); /* no next cycle to watch */
    return NULL;
}

/* The class's first cycle not yet started nor flagged, if its deadline has passed: a higher
 * class holds the CPU, or this class's previous cycle runs on. Seen now, not only when it
 * finally gets to run. last: the last cycle the class started. */
static void watch_next(Rt *r, RtClass *k, uint64_t last, int64_t now)
{
    const PlcClassCfg *kc = &r->rt->cfg.cls[k->c];
    uint64_t f = __atomic_load_n(&k->flagged, __ATOMIC_ACQUIRE);
    uint64_t m = (f > last ? f : last) + 1;
    int64_t release = (int64_t)(m - 1) * kc->cycle_ns;
    if (now > release + kc->cycle_ns + kc->tolerance_ns)
        flag(r, k, m, PLC_PROG_NOT_STARTED, release, -1, now);
}

/* A cycle still running past release + cycle + tolerance (a program that hangs or overran),
 * and then the cycles it keeps from starting. */
static void watch_running(Rt *r, RtClass *k, int64_t now)
{
    const PlcClassCfg *kc = &r->rt->cfg.cls[k->c];
    uint64_t cycle = __atomic_load_n(&k->cycle, __ATOMIC_ACQUIRE);
    int64_t release = __atomic_load_n(&k->release, __ATOMIC_RELAXED);
    int64_t start = __atomic_load_n(&k->start, __ATOMIC_RELAXED);
    int cur = __atomic_load_n(&r->rt->ctx[k->c].current, __ATOMIC_RELAXED);
    if (__atomic_load_n(&k->cycle, __ATOMIC_ACQUIRE) != cycle ||
        !__atomic_load_n(&k->running, __ATOMIC_ACQUIRE))
        return; /* the class moved on while we looked */
    int64_t deadline = release + kc->cycle_ns + kc->tolerance_ns;
    if (now <= deadline)
        return;
    /* Started only after its deadline (between two looks): as check_end says it. */
    int prog = start > deadline ? PLC_PROG_NOT_STARTED
               : cur >= 0       ? kc->program[cur]
                                : PLC_PROG_NONE;
    flag(r, k, cycle, prog, release, start, now);
    watch_next(r, k, cycle, now); /* its own deadline is the earlier one: flagged first */
}

/* Between cycles: the next one not started at its deadline. */
static void watch_not_started(Rt *r, RtClass *k, int64_t now)
{
    uint64_t last = __atomic_load_n(&k->cycle, __ATOMIC_ACQUIRE); /* 0 before cycle 1 */
    if (__atomic_load_n(&k->running, __ATOMIC_ACQUIRE) ||
        __atomic_load_n(&k->cycle, __ATOMIC_ACQUIRE) != last)
        return; /* it started meanwhile: watch_running's business */
    watch_next(r, k, last, now);
}

static void *watchdog_main(void *arg)
{
    Rt *r = arg;
    PlcRuntime *rt = r->rt;
    int64_t period = rt->cfg.tick_ns, epoch = rt->epoch_ns;
    block_stop_signals();
    prefault_stack();
    for (int64_t t = epoch + period / 2; !__atomic_load_n(&r->stop, __ATOMIC_ACQUIRE); t += period) {
        if (sleep_until(r, t) != 0)
            break;
        int64_t now = plc_mono_ns() - epoch;
        for (int c = 0; c < PLC_CLASS_COUNT; c++) {
            RtClass *k = &r->cls[c];
            if (!k->created || __atomic_load_n(&k->done, __ATOMIC_ACQUIRE) ||
                __atomic_load_n(&rt->service_mode, __ATOMIC_ACQUIRE) ||
                __atomic_load_n(&k->gen, __ATOMIC_ACQUIRE) !=
                    __atomic_load_n(&rt->service_resets, __ATOMIC_ACQUIRE))
                continue; /* stopped, or not yet back on its grid after a reset */
            if (__atomic_load_n(&k->running, __ATOMIC_ACQUIRE))
                watch_running(r, k, now);
            else
                watch_not_started(r, k, now);
        }
    }
    return NULL;
}

/* The I/O driver's bus: slot k feeds class-#1 cycle k (released at (k-1)T) and runs at
 * (k-1)T - T/2, so that its inputs are complete before class #1 latches them while class #1
 * takes less than T/2 and the driver less than T/2 (then it also reads the outputs of cycle
 * k-1, as on the emulated timeline). Class #1 never waits: it latches the newest complete
 * generation. A slot that ends after its release is late; slots whose start has passed when
 * the driver is done are skipped (both counted, in the profile). Runs on in service mode:
 * the bus lives on, the outputs are frozen. */
static void *io_main(void *arg)
{
    Rt *r = arg;
    PlcRuntime *rt = r->rt;
    PlcIoBus *bus = rt->io;
    int64_t period = rt->cfg.cls[0].cycle_ns, lead = period / 2, epoch = rt->epoch_ns;
    block_stop_signals();
    prefault_stack();
    for (uint64_t k = 1; !__atomic_load_n(&r->stop, __ATOMIC_ACQUIRE); k++) {
        int64_t release = (int64_t)(k - 1) * period;
        if (sleep_until(r, epoch + release - lead) != 0)
            break;
        int64_t t0 = plc_mono_ns();
        plc_io_bus_cycle(rt, release);
        int64_t t1 = plc_mono_ns();
        plc_stat_add(&bus->run, t1 - t0);
        if (t1 - epoch > release)
            __atomic_add_fetch(&bus->late, 1, __ATOMIC_RELAXED);
        int64_t next_start = (int64_t)k * period - lead; /* of slot k + 1 */
        if (t1 - epoch > next_start) {
            uint64_t skip = (uint64_t)((t1 - epoch - next_start) / period) + 1;
            __atomic_add_fetch(&bus->skipped, skip, __ATOMIC_RELAXED);
            k += skip;
        }
    }
    return NULL;
}

static void *service_main(void *arg)
{
    RtService *s = arg;
    Rt *r = s->r;
    PlcRuntime *rt = r->rt;
    const PlcServiceInst *in = &rt->svc[s->i];
    int64_t period = in->svc.period_ns > 0 ? in->svc.period_ns : PLC_SERVICE_PERIOD_NS;
    block_stop_signals();
    s->rc = plc_service_start_one(rt, s->i, s->why, sizeof s->why);
    sem_post(&s->started);
    if (s->rc != 0)
        return NULL;
    int64_t next = plc_mono_ns();
    int going = 0;
    while (!__atomic_load_n(&r->stop, __ATOMIC_ACQUIRE)) {
        if (!going && __atomic_load_n(&r->svc_go, __ATOMIC_ACQUIRE)) {
            going = 1;   /* the first poll at runtime time 0, with the first cycle */
            if (sleep_until(r, rt->epoch_ns) != 0)
                break;
            next = rt->epoch_ns;
        }
        if (going && in->svc.poll)
            in->svc.poll(rt, plc_mono_ns() - rt->epoch_ns, in->svc.user);
        next += period;
        int64_t now = plc_mono_ns();
        if (next < now)
            next = now; /* a slow poll: the next one at once, no burst to catch up */
        if (sleep_until(r, next) != 0)
            break;
    }
    plc_service_stop_one(rt, s->i);
    return NULL;
}

static void on_wake(int sig) { (void)sig; }

/* rt->wake: a failure's service mode wakes the supervisor at once (sem_post is lock free). */
static void wake_supervisor(void *arg) { sem_post(arg); }

static int start_thread(pthread_t *th, void *(*fn)(void *), void *arg, int prio, int cpu,
                        int *realtime, PlcRtReport *rep)
{
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, STACK_BYTES);
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    if (cpu >= ncpu && !rep->cpu_warned) {
        rep->cpu_warned = 1;
        fprintf(stderr, "plc: CPU %d does not exist (%ld online): that thread runs without "
                "affinity\n", cpu, ncpu);
    }
    /* Explicit either way: the supervisor that creates the threads is pinned itself. */
    cpu_set_t set;
    CPU_ZERO(&set);
    for (long i = 0; i < ncpu && i < CPU_SETSIZE; i++)
        if (cpu < 0 || cpu >= ncpu || i == cpu)
            CPU_SET(i, &set);
    pthread_attr_setaffinity_np(&attr, sizeof set, &set);
    if (*realtime) {
        struct sched_param sp = {.sched_priority = prio};
        pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
        pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
        pthread_attr_setschedparam(&attr, &sp);
    }
    int rc = pthread_create(th, &attr, fn, arg);
    if (rc == EPERM && *realtime) {
        *realtime = 0;
        snprintf(rep->note, sizeof rep->note, "SCHED_FIFO not permitted (%s): run as root, or "
                 "with CAP_SYS_NICE or an rtprio limit; running as ordinary threads, timing is "
                 "NOT guaranteed", strerror(rc));
        pthread_attr_destroy(&attr);
        return start_thread(th, fn, arg, prio, cpu, realtime, rep);
    }
    pthread_attr_destroy(&attr);
    return rc;
}

static void write_trace(Rt *r, PlcTrace *trace)
{
    const PlcRuntime *rt = r->rt;
    char name[48];
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        RtClass *k = &r->cls[c];
        for (size_t i = 0; i < k->nevents; i++) {
            const RtEvent *ev = &k->events[i];
            if (ev->slot < 0) {
                snprintf(name, sizeof name, "Cyclic #%d cycle", c + 1);
                plc_trace_slice(trace, c, name, "cycle", ev->cycle, ev->start, ev->end - ev->start);
            } else {
                plc_trace_slice(trace, c, rt->cfg.program[rt->cfg.cls[c].program[ev->slot]].name,
                                "program", ev->cycle, ev->start, ev->end - ev->start);
            }
        }
    }
    uint32_t n = r->rt->nviol_reserved;
    for (uint32_t i = 0; i < n && i < PLC_MAX_VIOLATION_RECORDS; i++)
        plc_trace_instant(trace, rt->viol[i].class_index, "cycle-time violation",
                          rt->viol[i].cycle, rt->viol[i].detected_ns);
}

static int limits_reached(Rt *r, const PlcRunLimits *lim, int counted, int64_t now)
{
    PlcRuntime *rt = r->rt;
    if (lim->stop && __atomic_load_n(lim->stop, __ATOMIC_ACQUIRE))
        return 1;
    if (lim->duration_ns > 0 && now >= lim->duration_ns)
        return 1;
    if (lim->cycles && counted >= 0) {
        if (__atomic_load_n(&rt->prof[counted].cycles, __ATOMIC_ACQUIRE) >= lim->cycles)
            return 1;
        if (__atomic_load_n(&rt->service_mode, __ATOMIC_ACQUIRE))
            return 1; /* the counted class will not cycle again */
    }
    return 0;
}

/* Join a thread, waking it again if it went to sleep just after the first signal. */
static void join_waking(pthread_t th)
{
    for (;;) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 10000000L;
        if (ts.tv_nsec >= 1000000000L) {
            ts.tv_sec++;
            ts.tv_nsec -= 1000000000L;
        }
        if (pthread_timedjoin_np(th, NULL, &ts) != ETIMEDOUT)
            return;
        pthread_kill(th, SIGUSR2);
    }
}

static void stop_threads(Rt *r)
{
    __atomic_store_n(&r->stop, 1, __ATOMIC_RELEASE);
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        if (r->cls[c].created)
            pthread_kill(r->cls[c].thread, SIGUSR2);
    if (r->watchdog_created)
        pthread_kill(r->watchdog, SIGUSR2);
    if (r->io_created)
        pthread_kill(r->io, SIGUSR2);
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        if (r->cls[c].created)
            join_waking(r->cls[c].thread);
    if (r->watchdog_created)
        join_waking(r->watchdog);
    if (r->io_created)
        join_waking(r->io);
    for (int i = 0; i < r->rt->nsvc; i++)
        if (r->svc[i].created) {
            pthread_kill(r->svc[i].thread, SIGUSR2);
            join_waking(r->svc[i].thread);
            sem_destroy(&r->svc[i].started);
            r->svc[i].created = 0;
        }
}

/* Before the threads: the stop signal, locked memory, shallow idle states, the trace buffers
 * (allocated here, never in a cycle) and the supervisor on the non-real-time CPU. */
static void prepare(Rt *r, PlcTrace *trace, PlcRtReport *rep)
{
    PlcRuntime *rt = r->rt;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_wake; /* no SA_RESTART: interrupts clock_nanosleep on stop */
    sigaction(SIGUSR2, &sa, NULL);

    rep->locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    int lock_errno = errno; /* said below, after calls that overwrite errno */
    /* Like cyclictest: keep the CPUs out of deep idle states while the PLC runs. */
    r->dma_fd = open("/dev/cpu_dma_latency", O_WRONLY);
    if (r->dma_fd >= 0) {
        int32_t zero = 0;
        if (write(r->dma_fd, &zero, sizeof zero) != (ssize_t)sizeof zero) {
            close(r->dma_fd);
            r->dma_fd = -1;
        }
    }
    if (!rep->locked && rt->log_file)
        fprintf(rt->log_file, "plc: mlockall failed (%s): page faults may delay cycles\n",
                strerror(lock_errno));
    r->counted = -1;
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        RtClass *k = &r->cls[c];
        k->rt = rt;
        k->c = c;
        if (rt->cfg.cls[c].defined && r->counted < 0)
            r->counted = c;
        if (trace && rt->cfg.cls[c].defined) {
            k->cap = TRACE_EVENTS_PER_CLASS;
            k->events = calloc(k->cap, sizeof *k->events);
            if (!k->events)
                k->cap = 0;
        }
    }
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    r->restore_affinity = sched_getaffinity(0, sizeof r->caller_cpus, &r->caller_cpus) == 0;
    if (rt->cfg.nonrt_cpu >= 0 && rt->cfg.nonrt_cpu < ncpu) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(rt->cfg.nonrt_cpu, &set);
        sched_setaffinity(0, sizeof set, &set);
    }
    sem_init(&r->wake, 0, 0);
    rt->wake_arg = &r->wake;
    __atomic_store_n(&rt->wake, wake_supervisor, __ATOMIC_RELEASE); /* a run is on */
}

/* One thread per configured class, then the watchdog; 0 or the pthread error. */
static int start_threads(Rt *r, ThreadArg *args, PlcRtReport *rep)
{
    PlcRuntime *rt = r->rt;
    int realtime = 1, rc = 0;
    rt->epoch_ns = plc_mono_ns() + START_DELAY_NS;
    for (int c = 0; c < PLC_CLASS_COUNT && rc == 0; c++) {
        if (!rt->cfg.cls[c].defined)
            continue;
        args[c] = (ThreadArg){r, &r->cls[c]};
        rc = start_thread(&r->cls[c].thread, class_main, &args[c],
                          plc_config_class_priority(&rt->cfg, c), plc_config_class_cpu(&rt->cfg, c),
                          &realtime, rep);
        r->cls[c].created = rc == 0;
    }
    if (rc == 0 && rt->io) {
        /* Below the watchdog on the same CPU: the watchdog's look is short and must not wait
         * behind a bus cycle. */
        rc = start_thread(&r->io, io_main, r, rt->cfg.priority - 1, rt->cfg.nonrt_cpu,
                          &realtime, rep);
        r->io_created = rc == 0;
    }
    if (rc == 0) {
        rc = start_thread(&r->watchdog, watchdog_main, r, rt->cfg.priority, rt->cfg.nonrt_cpu,
                          &realtime, rep);
        r->watchdog_created = rc == 0;
    }
    rep->realtime = realtime;
    if (!realtime && rt->log_file)
        fprintf(rt->log_file, "plc: %s\n", rep->note);
    if (rc != 0 && rt->log_file)
        fprintf(rt->log_file, "plc: cannot start a task class thread: %s\n", strerror(rc));
    return rc;
}

/* Every service started on its own thread, before the class threads (a service may declare
 * nothing more, but a client it serves may act at once). 0, or -1 after the refusal is said. */
static int start_services(Rt *r, PlcRtReport *rep)
{
    PlcRuntime *rt = r->rt;
    int realtime = 0, failed = 0;
    for (int i = 0; i < rt->nsvc; i++) {
        RtService *s = &r->svc[i];
        s->r = r;
        s->i = i;
        sem_init(&s->started, 0, 0);
        int rc = start_thread(&s->thread, service_main, s, 0, rt->cfg.nonrt_cpu, &realtime, rep);
        if (rc != 0) {
            sem_destroy(&s->started);
            if (rt->log_file)
                fprintf(rt->log_file, "plc: cannot start the thread of service '%s': %s\n",
                        rt->svc[i].svc.name, strerror(rc));
            return -1;
        }
        s->created = 1;
        while (sem_wait(&s->started) != 0 && errno == EINTR)
            ;
        if (s->rc != 0) {
            if (rt->log_file)
                fprintf(rt->log_file, "plc: %s\n", s->why);
            failed = 1;
            break;
        }
    }
    return failed ? -1 : 0;
}

/* A reset asked for by plc_client_service_reset (another thread) or a signal handler
 * (`plc run`'s SIGUSR1): left here, in the thread that entered service mode and calls the
 * hooks. The classes resume RESUME_DELAY_NS on. */
static void service_reset(Rt *r, int64_t now)
{
    PlcRuntime *rt = r->rt;
    if (!__atomic_load_n(&rt->reset_request, __ATOMIC_ACQUIRE))
        return;
    if (__atomic_load_n(&rt->service_mode, __ATOMIC_ACQUIRE)) {
        __atomic_store_n(&r->resume_ns, now + RESUME_DELAY_NS, __ATOMIC_RELAXED);
        plc_runtime_service_reset(rt, now); /* publishes resume_ns with the new reset count */
    } else if (rt->log_file) {
        plc_log_time(rt->log_file, now);
        fprintf(rt->log_file, " service reset asked for: not in service mode, nothing to do\n");
    }
    __atomic_store_n(&rt->reset_request, 0, __ATOMIC_RELEASE);
}

/* The supervisor: logs, service mode, resets and the limits, every 5 ms or at once when
 * woken. */
static void supervise(Rt *r, const PlcRunLimits *lim)
{
    PlcRuntime *rt = r->rt;
    for (;;) {
        int64_t now = plc_mono_ns() - rt->epoch_ns;
        plc_runtime_drain_logs(rt);
        if (__atomic_load_n(&rt->service_mode, __ATOMIC_ACQUIRE))
            plc_runtime_enter_service_mode(rt, plc_mono_ns() - rt->epoch_ns);
        service_reset(r, plc_mono_ns() - rt->epoch_ns);
        plc_retain_tick(rt, now);
        if (limits_reached(r, lim, r->counted, now))
            return;
        int64_t next = now + SUPERVISOR_PERIOD_NS;
        if (lim->duration_ns > 0 && lim->duration_ns < next)
            next = lim->duration_ns;
        /* sem_timedwait takes CLOCK_REALTIME: convert the monotonic wait into it. */
        int64_t wait = next - now > 0 ? next - now : 0;
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts = to_ts((int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec + wait);
        sem_timedwait(&r->wake, &ts); /* a signal (Ctrl-C) ends the wait early: fine */
    }
}

/* After the threads: give back what prepare() took. */
static void release(Rt *r)
{
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        free(r->cls[c].events);
    __atomic_store_n(&r->rt->wake, NULL, __ATOMIC_RELEASE); /* the semaphore goes with this run */
    munlockall();
    if (r->dma_fd >= 0)
        close(r->dma_fd);
    sem_destroy(&r->wake);
    if (r->restore_affinity)
        sched_setaffinity(0, sizeof r->caller_cpus, &r->caller_cpus);
}

int plc_rt_run(PlcRuntime *rt, const PlcRunLimits *lim, PlcTrace *trace, PlcRtReport *rep)
{
    Rt rts;                              /* outlives every thread: joined below */
    ThreadArg args[PLC_CLASS_COUNT];
    Rt *r = &rts;
    memset(r, 0, sizeof *r);
    memset(rep, 0, sizeof *rep);
    r->rt = rt;
    r->max_cycles = lim->cycles;
    prepare(r, trace, rep);
    if (start_services(r, rep) != 0 || start_threads(r, args, rep) != 0) {
        stop_threads(r);
        release(r);
        return -1;
    }
    __atomic_store_n(&r->svc_go, 1, __ATOMIC_RELEASE);
    supervise(r, lim);
    stop_threads(r);
    rt->elapsed_ns = plc_mono_ns() - rt->epoch_ns;
    plc_runtime_drain_logs(rt);
    if (__atomic_load_n(&rt->service_mode, __ATOMIC_ACQUIRE))
        plc_runtime_enter_service_mode(rt, plc_mono_ns() - rt->epoch_ns);
    if (trace)
        write_trace(r, trace);
    release(r);
    return 0;
}
