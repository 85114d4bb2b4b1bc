/* plc_doctor.c -- the real-time readiness check of `plc doctor` (plc_doctor.h): each check
 * reads one /proc or /sys file under the root folder and says what it found and the fix;
 * the latency run measures what a SCHED_FIFO task class would see on this machine. */
#define _GNU_SOURCE /* pthread_attr_setaffinity_np, CPU_SET */
#include "plc_runtime/plc_doctor.h"

#include <ctype.h>
#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <time.h>

#define DOCTOR_PRIORITY 90       /* class #1's default SCHED_FIFO priority (plc_config.c) */
#define CAP_BIT_IPC_LOCK 14      /* linux/capability.h */
#define CAP_BIT_SYS_NICE 23

/* --- readings ---------------------------------------------------------------------------- */

/* The file root/rel, its first len-1 bytes, trailing white space cut. 0, or -1 if absent. */
static int read_text(const char *root, const char *rel, char *buf, size_t len)
{
    char path[512];
    snprintf(path, sizeof path, "%s%s", strcmp(root, "/") == 0 ? "" : root, rel);
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    size_t n = fread(buf, 1, len - 1, f);
    fclose(f);
    buf[n] = '\0';
    while (n > 0 && isspace((unsigned char)buf[n - 1]))
        buf[--n] = '\0';
    return 0;
}

/* 1 if cpu is in a Linux CPU list ("1", "1-3,6"), 0 if not (an empty list: none). */
static int cpu_in_list(const char *list, int cpu)
{
    const char *p = list;
    while (*p) {
        char *end;
        long a = strtol(p, &end, 10), b = a;
        if (end == p)
            return 0;
        if (*end == '-') {
            p = end + 1;
            b = strtol(p, &end, 10);
            if (end == p)
                return 0;
        }
        if (cpu >= a && cpu <= b)
            return 1;
        p = *end == ',' ? end + 1 : end;
        if (*end != ',' )
            break;
    }
    return 0;
}

/* The soft limit of "Max <what>" in /proc/self/limits: -2 absent, -1 unlimited, else value. */
static long long read_limit(const char *root, const char *what)
{
    static char text[8192];
    if (read_text(root, "/proc/self/limits", text, sizeof text) != 0)
        return -2;
    const char *l = strstr(text, what);
    if (!l)
        return -2;
    l += strlen(what);
    while (*l == ' ')
        l++;
    if (strncmp(l, "unlimited", 9) == 0)
        return -1;
    return strtoll(l, NULL, 10);
}

/* Bit `bit` of CapEff in /proc/self/status: 1 / 0, -1 when unreadable. */
static int read_cap(const char *root, int bit)
{
    static char text[8192];
    if (read_text(root, "/proc/self/status", text, sizeof text) != 0)
        return -1;
    const char *l = strstr(text, "CapEff:");
    if (!l)
        return -1;
    unsigned long long caps = strtoull(l + 7, NULL, 16);
    return (int)((caps >> bit) & 1u);
}

static PlcFinding *add(PlcDoctorReport *r, const char *check, PlcDoctorLevel level,
                       const char *fix, const char *fmt, ...)
{
    if (r->n >= PLC_DOCTOR_MAX_FINDINGS)
        return NULL;
    PlcFinding *f = &r->f[r->n++];
    va_list ap;
    f->check = check;
    f->level = level;
    va_start(ap, fmt);
    vsnprintf(f->value, sizeof f->value, fmt, ap);
    va_end(ap);
    snprintf(f->fix, sizeof f->fix, "%s", level == PLC_DOCTOR_OK ? "" : fix);
    return f;
}

/* --- the checks ---------------------------------------------------------------------------- */

static int check_rights(const char *root, PlcDoctorReport *r)
{
    int nice = read_cap(root, CAP_BIT_SYS_NICE), lock = read_cap(root, CAP_BIT_IPC_LOCK);
    long long rtprio = read_limit(root, "Max realtime priority");
    long long memlock = read_limit(root, "Max locked memory");
    int fifo = nice == 1 || rtprio == -1 || rtprio >= DOCTOR_PRIORITY;
    add(r, "sched_fifo", fifo ? PLC_DOCTOR_OK : PLC_DOCTOR_FAIL,
        "run as root, or give the user the right: LimitRTPRIO=99 in the systemd unit "
        "(plc.service has it), '@plc - rtprio 99' in /etc/security/limits.conf, or "
        "setcap cap_sys_nice+ep on the binary",
        "%s, RLIMIT_RTPRIO %lld (class #1 needs %d)", nice == 1 ? "CAP_SYS_NICE" : "no CAP_SYS_NICE",
        rtprio, DOCTOR_PRIORITY);
    add(r, "mlockall", lock == 1 || memlock == -1 ? PLC_DOCTOR_OK : PLC_DOCTOR_FAIL,
        "LimitMEMLOCK=infinity in the systemd unit (plc.service has it), '@plc - memlock "
        "unlimited' in /etc/security/limits.conf, or run as root",
        "%s, RLIMIT_MEMLOCK %s", lock == 1 ? "CAP_IPC_LOCK" : "no CAP_IPC_LOCK",
        memlock == -1 ? "unlimited" : memlock == -2 ? "unknown" : "limited");
    return fifo;
}

static void check_kernel(const char *root, int cpu, PlcDoctorReport *r)
{
    char rt[64] = "", version[160] = "", list[256];
    read_text(root, "/sys/kernel/realtime", rt, sizeof rt);
    read_text(root, "/proc/sys/kernel/version", version, sizeof version); /* uname -v */
    int preempt_rt = strcmp(rt, "1") == 0 || strstr(version, "PREEMPT_RT") != NULL;
    add(r, "preempt_rt", preempt_rt ? PLC_DOCTOR_OK : PLC_DOCTOR_FAIL,
        "boot a PREEMPT_RT kernel (Debian: apt install linux-image-rt-amd64)",
        "%s (uname -v: %s)", preempt_rt ? "PREEMPT_RT kernel" : "not a PREEMPT_RT kernel",
        version[0] ? version : "unknown");
    char fix[160];
    int isolated = read_text(root, "/sys/devices/system/cpu/isolated", list, sizeof list) == 0 &&
                   cpu_in_list(list, cpu);
    snprintf(fix, sizeof fix, "add isolcpus=%d to the kernel command line (the PLC classes then "
             "have CPU %d to themselves)", cpu, cpu);
    add(r, "isolated_cpu", isolated ? PLC_DOCTOR_OK : PLC_DOCTOR_WARN, fix,
        "CPU %d %s (isolated: '%s')", cpu, isolated ? "isolated" : "not isolated",
        isolated ? list : list[0] ? list : "none");
    int nohz = read_text(root, "/sys/devices/system/cpu/nohz_full", list, sizeof list) == 0 &&
               cpu_in_list(list, cpu);
    snprintf(fix, sizeof fix, "add nohz_full=%d rcu_nocbs=%d to the kernel command line (no "
             "scheduler tick on the PLC CPU)", cpu, cpu);
    add(r, "nohz_full", nohz ? PLC_DOCTOR_OK : PLC_DOCTOR_WARN, fix, "CPU %d %s", cpu,
        nohz ? "tickless (nohz_full)" : "not in nohz_full");
}

static void check_cpu(const char *root, int cpu, int fifo, PlcDoctorReport *r)
{
    char rel[128], text[64], fix[200];
    snprintf(rel, sizeof rel, "/sys/devices/system/cpu/cpu%d/cpufreq/scaling_governor", cpu);
    if (read_text(root, rel, text, sizeof text) != 0)
        add(r, "governor", PLC_DOCTOR_OK, "", "no cpufreq on CPU %d: a fixed clock (or the "
            "hypervisor's)", cpu);
    else {
        snprintf(fix, sizeof fix, "echo performance > /sys/devices/system/cpu/cpu%d/cpufreq/"
                 "scaling_governor (or cpupower frequency-set -g performance)", cpu);
        add(r, "governor", strcmp(text, "performance") == 0 ? PLC_DOCTOR_OK : PLC_DOCTOR_WARN,
            fix, "CPU %d governor '%s'", cpu, text);
    }
    long long slack = -1;
    if (read_text(root, "/proc/self/timerslack_ns", text, sizeof text) == 0)
        slack = strtoll(text, NULL, 10);
    else if (strcmp(root, "/") == 0)
        slack = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
    /* The kernel gives SCHED_FIFO tasks no slack: only ordinary threads wake this late. */
    add(r, "timer_slack", fifo || slack <= 1000 ? PLC_DOCTOR_OK : PLC_DOCTOR_WARN,
        "grant the SCHED_FIFO right (real-time threads sleep without slack)",
        "%lld ns%s", slack, fifo ? " (ignored for SCHED_FIFO threads)" : "");
    if (read_text(root, "/sys/devices/system/cpu/smt/active", text, sizeof text) != 0)
        add(r, "smt", PLC_DOCTOR_OK, "", "no SMT control (one thread per core)");
    else
        add(r, "smt", strcmp(text, "0") == 0 ? PLC_DOCTOR_OK : PLC_DOCTOR_WARN,
            "a sibling hyperthread shares the PLC CPU's core and its caches: add nosmt to the "
            "kernel command line, or echo off > /sys/devices/system/cpu/smt/control",
            "SMT %s", strcmp(text, "0") == 0 ? "off" : "on");
    if (read_text(root, "/proc/sys/kernel/sched_rt_runtime_us", text, sizeof text) != 0)
        add(r, "rt_throttling", PLC_DOCTOR_OK, "", "unknown (no sched_rt_runtime_us)");
    else
        add(r, "rt_throttling", strcmp(text, "-1") == 0 ? PLC_DOCTOR_OK : PLC_DOCTOR_WARN,
            "sysctl -w kernel.sched_rt_runtime_us=-1 (the runtime's cycle-time monitoring "
            "then guards against a runaway class instead)",
            strcmp(text, "-1") == 0 ? "off" : "real-time tasks stopped after %s us of every "
            "second: a class that overruns is frozen until the next second", text);
}

void plc_doctor_check(const char *root, int cpu, PlcDoctorReport *r)
{
    memset(r, 0, sizeof *r);
    r->cpu = cpu;
    int fifo = check_rights(root, r);
    check_kernel(root, cpu, r);
    check_cpu(root, cpu, fifo, r);
}

/* --- the latency run --------------------------------------------------------------------- */

typedef struct LatRun { int64_t period_ns; long n; int64_t *lat; } LatRun;

static int64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static void *lat_thread(void *arg)
{
    LatRun *l = arg;
    int64_t next = mono_ns() + l->period_ns;
    for (long i = 0; i < l->n; i++, next += l->period_ns) {
        struct timespec ts = {(time_t)(next / 1000000000LL), (long)(next % 1000000000LL)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR)
            ;
        l->lat[i] = mono_ns() - next;
    }
    return NULL;
}

static int cmp_i64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

int plc_doctor_latency(int cpu, double seconds, int64_t period_ns, PlcDoctorReport *r)
{
    LatRun l = {period_ns, (long)(seconds * 1e9 / (double)period_ns), NULL};
    if (l.n < 1 || !(l.lat = calloc((size_t)l.n, sizeof *l.lat)))
        return -1;
    pthread_attr_t attr;
    struct sched_param sp = {DOCTOR_PRIORITY};
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_attr_init(&attr);
    pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
    pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
    pthread_attr_setschedparam(&attr, &sp);
    pthread_attr_setaffinity_np(&attr, sizeof set, &set);
    pthread_t th;
    r->fifo = pthread_create(&th, &attr, lat_thread, &l) == 0;
    if (!r->fifo) { /* no right to SCHED_FIFO: what an ordinary thread gets */
        pthread_attr_setinheritsched(&attr, PTHREAD_INHERIT_SCHED);
        if (pthread_create(&th, &attr, lat_thread, &l) != 0) {
            pthread_attr_destroy(&attr);
            free(l.lat);
            return -1;
        }
    }
    pthread_attr_destroy(&attr);
    pthread_join(th, NULL);
    qsort(l.lat, (size_t)l.n, sizeof *l.lat, cmp_i64);
    r->samples = l.n;
    r->period_ns = period_ns;
    r->min_us = (double)l.lat[0] / 1e3;
    r->median_us = (double)l.lat[l.n / 2] / 1e3;
    r->p99_us = (double)l.lat[(long)((double)(l.n - 1) * 0.99)] / 1e3;
    r->max_us = (double)l.lat[l.n - 1] / 1e3;
    free(l.lat);
    double period_us = (double)period_ns / 1e3;
    /* A wake-up a whole cycle late misses the cycle; a quarter of it eats the budget. */
    PlcDoctorLevel lv = r->max_us >= period_us ? PLC_DOCTOR_FAIL
                        : r->max_us >= period_us / 4 ? PLC_DOCTOR_WARN : PLC_DOCTOR_OK;
    add(r, "latency", lv, "the findings above (PREEMPT_RT, isolated CPU, SMT off) remove the "
        "usual causes; on a VM the host's stalls remain",
        "%ld wake-ups every %g us on CPU %d (%s): min %.1f, median %.1f, p99 %.1f, max %.1f us",
        l.n, period_us, cpu, r->fifo ? "SCHED_FIFO" : "ordinary thread", r->min_us,
        r->median_us, r->p99_us, r->max_us);
    return 0;
}

/* --- output -------------------------------------------------------------------------------- */

int plc_doctor_ready(const PlcDoctorReport *r)
{
    for (int i = 0; i < r->n; i++)
        if (r->f[i].level == PLC_DOCTOR_FAIL)
            return 0;
    return 1;
}

static const char *level_name(PlcDoctorLevel l)
{
    return l == PLC_DOCTOR_OK ? "ok" : l == PLC_DOCTOR_WARN ? "warn" : "fail";
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

void plc_doctor_print(FILE *f, const PlcDoctorReport *r, int json)
{
    int ready = plc_doctor_ready(r);
    if (!json) {
        for (int i = 0; i < r->n; i++) {
            const PlcFinding *x = &r->f[i];
            fprintf(f, "%-4s  %-13s %s\n", level_name(x->level), x->check, x->value);
            if (x->fix[0])
                fprintf(f, "      %-13s fix: %s\n", "", x->fix);
        }
        fprintf(f, "%s\n", ready ? "real-time ready" : "NOT real-time ready");
        return;
    }
    fprintf(f, "{\"ready\":%s,\"cpu\":%d,\"findings\":[", ready ? "true" : "false", r->cpu);
    for (int i = 0; i < r->n; i++) {
        fprintf(f, "%s{\"check\":\"%s\",\"level\":\"%s\",\"value\":", i ? "," : "",
                r->f[i].check, level_name(r->f[i].level));
        json_string(f, r->f[i].value);
        fprintf(f, ",\"fix\":");
        json_string(f, r->f[i].fix);
        fputc('}', f);
    }
    fputc(']', f);
    if (r->samples)
        fprintf(f, ",\"latency\":{\"samples\":%ld,\"period_us\":%.1f,\"fifo\":%s,\"min_us\":%.1f,"
                "\"median_us\":%.1f,\"p99_us\":%.1f,\"max_us\":%.1f}", r->samples,
                (double)r->period_ns / 1e3, r->fifo ? "true" : "false", r->min_us, r->median_us,
                r->p99_us, r->max_us);
    fprintf(f, "}\n");
}

void plc_doctor_summary(const PlcDoctorReport *r, char *buf, size_t len)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < r->n && n < len; i++)
        if (r->f[i].level == PLC_DOCTOR_FAIL)
            n += (size_t)snprintf(buf + n, len - n, "%s%s", n ? ", " : "", r->f[i].check);
}
