/* plc_doctor.h -- `plc doctor`: what stands between this machine and deterministic cycles
 * (real-time rights, a PREEMPT_RT kernel, isolated CPUs, nohz_full, the frequency governor,
 * timer slack, SMT, RT throttling, and a measured wake-up latency), each finding with its
 * fix. The /sys and /proc readings come from a root folder ("/" on the target, a prepared
 * folder in the tests). Not cyclic code: it reads files and allocates. */
#ifndef PLC_DOCTOR_H
#define PLC_DOCTOR_H

#include <stdint.h>
#include <stdio.h>

typedef enum PlcDoctorLevel {
    PLC_DOCTOR_OK,    /* as a real-time target should be */
    PLC_DOCTOR_WARN,  /* costs determinism, the cycles still run */
    PLC_DOCTOR_FAIL   /* deterministic cycles are not possible this way */
} PlcDoctorLevel;

typedef struct PlcFinding {
    const char *check;   /* short name, e.g. "preempt_rt" */
    PlcDoctorLevel level;
    char value[160];     /* what was found */
    char fix[240];       /* what to do about it ("" when ok) */
} PlcFinding;

#define PLC_DOCTOR_MAX_FINDINGS 16

typedef struct PlcDoctorReport {
    PlcFinding f[PLC_DOCTOR_MAX_FINDINGS];
    int n;
    int cpu;                     /* the PLC CPU examined */
    /* The latency run (plc_doctor_latency); samples == 0 when not run. */
    long samples;
    int64_t period_ns;
    int fifo;                    /* the run's thread had SCHED_FIFO */
    double min_us, median_us, p99_us, max_us;
} PlcDoctorReport;

/* The static checks, reading /proc and /sys under root ("/" normally). cpu: the PLC CPU. */
void plc_doctor_check(const char *root, int cpu, PlcDoctorReport *r);

/* A cyclictest-style run: a SCHED_FIFO thread (priority 90, ordinary when not permitted) on
 * cpu waking every period_ns for seconds, its wake-up latency min / median / p99 / max
 * added as the finding "latency". 0, or -1 when the thread could not run. */
int plc_doctor_latency(int cpu, double seconds, int64_t period_ns, PlcDoctorReport *r);

/* 1 when no finding is PLC_DOCTOR_FAIL. */
int plc_doctor_ready(const PlcDoctorReport *r);

/* The findings as text (one line each, with its fix) or as one JSON object. */
void plc_doctor_print(FILE *f, const PlcDoctorReport *r, int json);

/* One line for the start of a real-time run: empty (buf[0] == 0) when nothing fails. */
void plc_doctor_summary(const PlcDoctorReport *r, char *buf, size_t len);

/* Exit statuses of `plc doctor`. */
#define PLC_DOCTOR_EXIT_READY 0
#define PLC_DOCTOR_EXIT_NOT_READY 3

#endif
