/* bench_record.c -- what the per-cycle record costs class #1 (make bench-record; figures in
 * docs/ring.md). Real time: class #1 at 0.4 ms (SCHED_FIFO 90, CPU 1, like
 * plc_runtime/bench/class1.cfg) writing NVARS LREALs, in alternating runs without a record,
 * with a record of them drained every 1 ms by a consumer thread (a service's poll), and with
 * a consumer that waits for each hand-over (class #1 wakes it); its start latency and cycle
 * time in each, and their ratios. `--count K`: K hand-overs of class #1 in a loop
 * (no scheduler), with (`ring`) or without a record, for callgrind's instruction count.
 * usage: bench_record [SECONDS_PER_RUN [ROUNDS]] | --count K [ring] */
#define _GNU_SOURCE /* flock (plc_rt_lock.h) */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "plc_runtime/plc_clock.h"
#include "plc_runtime/plc_rt.h"
#include "plc_runtime/plc_runtime.h"
#include "tests/plc_runtime/plc_rt_lock.h"

#define NVARS 32                 /* 256 bytes a record: a recorder's axis and path signals */
#define CAPACITY 4096            /* 1.6 s of 0.4 ms cycles */
#define MS 1000000LL

static int pv[NVARS];
static char names[NVARS][PLC_PV_NAME_MAX];

static int sig_init(PlcContext *ctx, void *u)
{
    (void)u;
    for (int i = 0; i < NVARS; i++) {
        snprintf(names[i], sizeof names[i], "Rec.s%02d", i);
        if ((pv[i] = plc_pv_declare(ctx, names[i], 0.0)) < 0)
            return -1;
    }
    return 0;
}

static void sig_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    double k = (double)plc_cycle_count(ctx);
    for (int i = 0; i < NVARS; i++)
        plc_pv_write(ctx, pv[i], k + i);
}

static const char TABLE[] = "[system]\ntick = 400 us\nreaction = log\ncpu = 1\nnonrt_cpu = 0\n"
                            "priority = 90\n[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
                            "programs = Signals\n";

static PlcRuntime *make(int emulated)
{
    PlcConfig cfg;
    ParseError perr;
    char err[PLC_ERR_MAX + 256], text[PARSE_ERROR_TEXT_MAX];
    if (plc_config_parse_string(&cfg, TABLE, "bench_record.cfg", &perr) != 0) {
        fprintf(stderr, "bench_record: %s\n", parse_error_text(&perr, text, sizeof text));
        exit(1);
    }
    PlcRuntime *rt = plc_runtime_create(&cfg, emulated, err, sizeof err);
    if (!rt || plc_runtime_init(rt, err, sizeof err) != 0) {
        fprintf(stderr, "bench_record: %s\n", err);
        exit(1);
    }
    rt->log_file = NULL;
    return rt;
}

static int open_ring(PlcRuntime *rt)
{
    const char *list[NVARS];
    char why[256];
    for (int i = 0; i < NVARS; i++)
        list[i] = names[i];
    int rec = plc_client_record_open(rt, list, NVARS, CAPACITY, why, sizeof why);
    if (rec < 0) {
        fprintf(stderr, "bench_record: %s\n", why);
        exit(1);
    }
    return rec;
}

typedef struct Consumer {
    PlcRuntime *rt;
    int rec;
    int wait;                    /* 1: wait for each hand-over; 0: poll every 1 ms */
    volatile int stop;
    uint64_t records, gaps;
} Consumer;

static void *consumer(void *arg)
{
    Consumer *c = arg;
    double v[NVARS];
    void *outs[NVARS];
    for (int i = 0; i < NVARS; i++)
        outs[i] = &v[i];
    uint64_t seen = 0;
    while (!__atomic_load_n(&c->stop, __ATOMIC_ACQUIRE)) {
        if (c->wait)
            plc_client_wait_handover(c->rt, seen, 50 * MS, &seen);
        else
            nanosleep(&(struct timespec){0, 1000000L}, NULL); /* a service's poll period */
        PlcCycleRecord r;
        while (plc_client_record_read(c->rt, c->rec, &r, outs) == 1) {
            c->records++;
            c->gaps += r.gap_before;
        }
    }
    return NULL;
}

typedef struct Figures { double lat_mean_us, lat_p99_us, lat_max_us, run_mean_us; uint64_t cycles, lost; } Figures;

/* One real-time run of secs seconds: ring 0 without the record, 1 with it polled by its
 * consumer, 2 with a consumer waiting for every hand-over (class #1 then wakes it). */
static Figures run_rt(double secs, int ring, int *realtime)
{
    PlcRuntime *rt = make(0);
    Consumer c = {rt, -1, ring == 2, 0, 0, 0};
    pthread_t th;
    if (ring) {
        c.rec = open_ring(rt);
        pthread_create(&th, NULL, consumer, &c);
        /* The consumer beside the supervisor, off class #1's CPU. */
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(0, &set);
        pthread_setaffinity_np(th, sizeof set, &set);
    }
    PlcRunLimits lim = {0, (int64_t)(secs * 1e9), NULL};
    PlcRtReport rep;
    plc_rt_run(rt, &lim, NULL, &rep);
    *realtime = rep.realtime;
    if (ring) {
        __atomic_store_n(&c.stop, 1, __ATOMIC_RELEASE);
        pthread_join(th, NULL);
    }
    const PlcClassProfile *p = &rt->prof[0];
    Figures f = {(double)p->latency.sum_ns / (double)p->latency.n / 1e3,
                 (double)plc_hist_percentile_us(p, 0.99), (double)p->latency.max_ns / 1e3,
                 (double)p->run.sum_ns / (double)p->run.n / 1e3, p->cycles,
                 ring ? plc_client_record_lost(rt, c.rec) : 0};
    plc_runtime_destroy(rt);
    return f;
}

#define ROUNDS_MAX 64

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

/* K hand-overs of class #1 in a loop, the record drained every 1000 (callgrind). */
static int count_mode(long k, int ring)
{
    PlcRuntime *rt = make(1);
    int rec = ring ? open_ring(rt) : -1;
    double v[NVARS];
    void *outs[NVARS];
    for (int i = 0; i < NVARS; i++)
        outs[i] = &v[i];
    int64_t t0 = plc_mono_ns();
    for (long i = 1; i <= k; i++) {
        plc_class_begin(rt, 0, (uint64_t)i, (int64_t)(i - 1) * 400000);
        plc_class_run_program(rt, 0, 0);
        plc_class_end(rt, 0);
        PlcCycleRecord r;
        if (ring && i % 1000 == 0)
            while (plc_client_record_read(rt, rec, &r, outs) == 1) {
            }
    }
    int64_t t1 = plc_mono_ns();
    printf("%ld hand-overs %s the record: %.1f ns each (host, the whole class-#1 cycle)\n", k,
           ring ? "with" : "without", (double)(t1 - t0) / (double)k);
    plc_runtime_destroy(rt);
    return 0;
}

int main(int argc, char **argv)
{
    PlcProgram p = {"Signals", sig_init, sig_cyclic, NULL, NULL};
    plc_register_program(&p);
    if (argc >= 3 && strcmp(argv[1], "--count") == 0)
        return count_mode(atol(argv[2]), argc >= 4 && strcmp(argv[3], "ring") == 0);
    double secs = argc >= 2 ? atof(argv[1]) : 5.0;
    int rounds = argc >= 3 ? atoi(argv[2]) : 4;
    plc_rt_lock();
    static const char *const VARIANT[3] = {"without the record", "record, polled 1 ms",
                                           "record, woken/cycle"};
    Figures sum[3];
    double lat[3][ROUNDS_MAX], p99[3][ROUNDS_MAX], run[3][ROUNDS_MAX];
    memset(sum, 0, sizeof sum);
    int realtime = 0;
    printf("== per-cycle record: class #1 at 0.4 ms writing %d LREAL, %d x (%s, %s, %s) x "
           "%.0f s\n", NVARS, rounds, VARIANT[0], VARIANT[1], VARIANT[2], secs);
    for (int r = 0; r < rounds; r++)
        for (int ring = 0; ring < 3; ring++) {
            Figures f = run_rt(secs, ring, &realtime);
            printf("  run %d %-20s: %llu cycles, start latency mean %.2f us p99 %.0f us max "
                   "%.1f us, cycle time mean %.2f us\n", r + 1, VARIANT[ring],
                   (unsigned long long)f.cycles, f.lat_mean_us, f.lat_p99_us, f.lat_max_us,
                   f.run_mean_us);
            if (ring && f.lost)
                printf("    (%llu records dropped: the consumer fell behind)\n",
                       (unsigned long long)f.lost);
            if (r < ROUNDS_MAX) {
                lat[ring][r] = f.lat_mean_us;
                p99[ring][r] = f.lat_p99_us;
                run[ring][r] = f.run_mean_us;
            }
            if (f.lat_max_us > sum[ring].lat_max_us)
                sum[ring].lat_max_us = f.lat_max_us;
        }
    /* The median round: a host stall of the VM in one run moves its mean, not the median. */
    int nr = rounds < ROUNDS_MAX ? rounds : ROUNDS_MAX;
    for (int ring = 0; ring < 3; ring++) {
        sum[ring].lat_mean_us = median(lat[ring], nr);
        sum[ring].lat_p99_us = median(p99[ring], nr);
        sum[ring].run_mean_us = median(run[ring], nr);
    }
    printf("scheduling: %s\n", realtime ? "SCHED_FIFO" : "ordinary threads (no real-time rights)");
    printf("median of the rounds (max: of all):\n");
    for (int ring = 0; ring < 3; ring++)
        printf("%-20s: start latency mean %.2f us, p99 %.1f us, max %.1f us; cycle time mean "
               "%.2f us\n", VARIANT[ring], sum[ring].lat_mean_us, sum[ring].lat_p99_us,
               sum[ring].lat_max_us, sum[ring].run_mean_us);
    /* p99 is a 1 us bin's lower edge (0 when nearly every start is within 1 us): the ratios
     * are of the means and the maxima. */
    for (int ring = 1; ring < 3; ring++)
        printf("ratio %s / without: start latency mean %.3f, max %.3f; cycle time mean %.3f\n",
               VARIANT[ring], sum[ring].lat_mean_us / sum[0].lat_mean_us,
               sum[ring].lat_max_us / sum[0].lat_max_us, sum[ring].run_mean_us / sum[0].run_mean_us);
    return 0;
}
