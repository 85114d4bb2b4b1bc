/* test_plc_doctor.c -- `plc doctor`: each check read from a prepared root folder (so the test
 * owns the /proc and /sys files), a ready and a not-ready machine, the CPU-list reading, and
 * the subcommand itself: text / JSON, a latency run of the asked length, exit 0 / 3 / 1. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>

#include "plc_runtime/plc_doctor.h"

static char root[64];

static void put(const char *rel, const char *text)
{
    char path[256], cmd[320];
    snprintf(path, sizeof path, "%s%s", root, rel);
    snprintf(cmd, sizeof cmd, "mkdir -p \"$(dirname '%s')\"", path);
    assert_int_equal(system(cmd), 0);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void fresh_root(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", root);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(mkdir(root, 0755), 0);
}

/* A PREEMPT_RT target as plc_runtime/README.md describes it. */
static void ready_machine(void)
{
    fresh_root();
    put("/proc/self/status", "Name:\tplc\nCapEff:\t0000000000804000\n"); /* SYS_NICE, IPC_LOCK */
    put("/proc/self/limits", "Limit                     Soft Limit           Hard Limit           Units\n"
                             "Max locked memory         unlimited            unlimited            bytes\n"
                             "Max realtime priority     99                   99\n");
    put("/sys/kernel/realtime", "1\n");
    put("/proc/sys/kernel/version", "#1 SMP PREEMPT_RT Debian 6.1.0-rt\n");
    put("/sys/devices/system/cpu/isolated", "1-3\n");
    put("/sys/devices/system/cpu/nohz_full", "1\n");
    put("/sys/devices/system/cpu/cpu1/cpufreq/scaling_governor", "performance\n");
    put("/proc/self/timerslack_ns", "50000\n");
    put("/sys/devices/system/cpu/smt/active", "0\n");
    put("/proc/sys/kernel/sched_rt_runtime_us", "-1\n");
}

/* A desktop kernel, an ordinary user, defaults everywhere. */
static void desktop_machine(void)
{
    fresh_root();
    put("/proc/self/status", "Name:\tplc\nCapEff:\t0000000000000000\n");
    put("/proc/self/limits", "Max locked memory         65536                65536                bytes\n"
                             "Max realtime priority     0                    0\n");
    put("/proc/sys/kernel/version", "#1 SMP PREEMPT_DYNAMIC Debian 6.1.0\n");
    put("/sys/devices/system/cpu/isolated", "\n");
    put("/sys/devices/system/cpu/cpu1/cpufreq/scaling_governor", "powersave\n");
    put("/proc/self/timerslack_ns", "50000\n");
    put("/sys/devices/system/cpu/smt/active", "1\n");
    put("/proc/sys/kernel/sched_rt_runtime_us", "950000\n");
}

static const PlcFinding *finding(const PlcDoctorReport *r, const char *check)
{
    for (int i = 0; i < r->n; i++)
        if (strcmp(r->f[i].check, check) == 0)
            return &r->f[i];
    fail_msg("no finding '%s'", check);
    return NULL;
}

static void expect(const PlcDoctorReport *r, const char *check, PlcDoctorLevel level)
{
    const PlcFinding *f = finding(r, check);
    if (f->level != level)
        fail_msg("%s: level %d, expected %d (%s)", check, f->level, level, f->value);
    if ((level == PLC_DOCTOR_OK) != (f->fix[0] == '\0'))
        fail_msg("%s: a fix exactly when not ok (fix '%s')", check, f->fix);
}

static void test_ready_machine(void **state)
{
    (void)state;
    PlcDoctorReport r;
    ready_machine();
    plc_doctor_check(root, 1, &r);
    static const char *const all[] = {"sched_fifo", "mlockall", "preempt_rt", "isolated_cpu",
                                      "nohz_full", "governor", "timer_slack", "smt",
                                      "rt_throttling"};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        expect(&r, all[i], PLC_DOCTOR_OK);
    assert_int_equal(plc_doctor_ready(&r), 1);
    char why[128];
    plc_doctor_summary(&r, why, sizeof why);
    assert_string_equal(why, "");
}

static void test_desktop_machine(void **state)
{
    (void)state;
    PlcDoctorReport r;
    desktop_machine();
    plc_doctor_check(root, 1, &r);
    expect(&r, "sched_fifo", PLC_DOCTOR_FAIL);
    expect(&r, "mlockall", PLC_DOCTOR_FAIL);
    expect(&r, "preempt_rt", PLC_DOCTOR_FAIL);
    expect(&r, "isolated_cpu", PLC_DOCTOR_WARN);
    expect(&r, "nohz_full", PLC_DOCTOR_WARN);  /* file absent: not tickless */
    expect(&r, "governor", PLC_DOCTOR_WARN);
    expect(&r, "timer_slack", PLC_DOCTOR_WARN); /* 50 us for ordinary threads */
    expect(&r, "smt", PLC_DOCTOR_WARN);
    expect(&r, "rt_throttling", PLC_DOCTOR_WARN);
    assert_non_null(strstr(finding(&r, "governor")->value, "'powersave'"));
    assert_non_null(strstr(finding(&r, "rt_throttling")->value, "950000 us"));
    assert_non_null(strstr(finding(&r, "isolated_cpu")->fix, "isolcpus=1"));
    assert_int_equal(plc_doctor_ready(&r), 0);
    char why[128];
    plc_doctor_summary(&r, why, sizeof why);
    assert_string_equal(why, "sched_fifo, mlockall, preempt_rt");
}

/* The Linux CPU-list format of isolated / nohz_full, and uname -v alone naming PREEMPT_RT;
 * the rtprio limit alone (no capability) is the right too, an unreadable governor is none. */
static void test_readings(void **state)
{
    (void)state;
    PlcDoctorReport r;
    desktop_machine();
    put("/sys/devices/system/cpu/isolated", "0,2-3\n");
    put("/sys/devices/system/cpu/nohz_full", "2-3,5\n");
    put("/proc/sys/kernel/version", "#1 SMP PREEMPT_RT Thu Jan 1\n");
    put("/proc/self/limits", "Max locked memory         unlimited            unlimited            bytes\n"
                             "Max realtime priority     95                   95\n");
    plc_doctor_check(root, 1, &r);
    expect(&r, "isolated_cpu", PLC_DOCTOR_WARN);
    expect(&r, "nohz_full", PLC_DOCTOR_WARN);
    expect(&r, "preempt_rt", PLC_DOCTOR_OK);
    expect(&r, "sched_fifo", PLC_DOCTOR_OK);
    expect(&r, "mlockall", PLC_DOCTOR_OK);
    plc_doctor_check(root, 3, &r);
    expect(&r, "governor", PLC_DOCTOR_OK); /* cpu3 has no cpufreq folder: a fixed clock */
    expect(&r, "isolated_cpu", PLC_DOCTOR_OK);
    expect(&r, "nohz_full", PLC_DOCTOR_OK);
    plc_doctor_check(root, 5, &r);
    expect(&r, "isolated_cpu", PLC_DOCTOR_WARN);
    expect(&r, "nohz_full", PLC_DOCTOR_OK);
}

/* Run `plc ARGS` into buf; returns the exit status. */
static int plc(const char *args, char *buf, size_t len)
{
    const char *build = getenv("BUILD");
    char cmd[512];
    snprintf(cmd, sizeof cmd, "%s/bin/plc %s 2>&1", build ? build : "build", args);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(buf, 1, len - 1, p);
    buf[n] = '\0';
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_subcommand(void **state)
{
    (void)state;
    static char out[1 << 14];
    char args[160];
    ready_machine();
    snprintf(args, sizeof args, "doctor --root %s --seconds 0", root);
    assert_int_equal(plc(args, out, sizeof out), 0);
    assert_non_null(strstr(out, "real-time ready"));
    desktop_machine();
    snprintf(args, sizeof args, "doctor --root %s --seconds 0 --json", root);
    assert_int_equal(plc(args, out, sizeof out), 3);
    assert_non_null(strstr(out, "{\"ready\":false,\"cpu\":1,\"findings\":[{\"check\":\"sched_fifo\",\"level\":\"fail\""));
    /* This machine, 0.2 s at 0.4 ms: 500 wake-ups, ordered statistics. */
    int rc = plc("doctor --seconds 0.2 --json --cpu 0", out, sizeof out);
    assert_true(rc == 0 || rc == 3);
    const char *lat = strstr(out, "\"latency\":{\"samples\":500,\"period_us\":400.0,");
    if (!lat)
        fail_msg("no latency run in: %s", out);
    double mn, med, p99, mx;
    assert_int_equal(sscanf(strstr(lat, "\"min_us\":"), "\"min_us\":%lf,\"median_us\":%lf,"
                            "\"p99_us\":%lf,\"max_us\":%lf", &mn, &med, &p99, &mx), 4);
    assert_true(0 <= mn && mn <= med && med <= p99 && p99 <= mx);
    assert_int_equal(plc("doctor --seconds -1", out, sizeof out), 1);
    assert_non_null(strstr(out, "--seconds '-1'"));
    assert_int_equal(plc("doctor --frobnicate x", out, sizeof out), 1);
}

int main(void)
{
    snprintf(root, sizeof root, "/tmp/plc_doctor_root.%ld", (long)getpid());
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ready_machine),
        cmocka_unit_test(test_desktop_machine),
        cmocka_unit_test(test_readings),
        cmocka_unit_test(test_subcommand),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", root);
    if (system(cmd) != 0)
        rc = 1;
    return rc;
}
