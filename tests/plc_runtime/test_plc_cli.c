/* test_plc_cli.c -- the plc executable as an engineer uses it: the application's table
 * (tasks/tasks.cfg) is found without --config and runs the application on the twin, bad options
 * and files exit 1 with a message, emulated runs write the
 * profile and trace, an injected fault makes the run exit 2, SIGTERM stops cleanly. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "tests/support/cli_run.h"
#include <limits.h>

#include "tests/plc_runtime/plc_rt_lock.h"

static char plc[512];
static char out[1 << 16];

/* Run `plc ARGS` (stdout + stderr into out); returns the exit status. */
static int run(const char *args)
{
    return cli_run(plc, args, out, sizeof out);
}

static void expect_out(const char *text)
{
    cli_expect(out, text);
}

static int setup(void **state)
{
    (void)state;
    const char *build = getenv("BUILD");
    snprintf(plc, sizeof plc, "%s/bin/plc", build ? build : "build");
    return access(plc, X_OK) == 0 ? 0 : -1;
}

/* Read a file the run wrote into out (for expect_out). */
static void slurp(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        fail_msg("cannot open %s", path);
    size_t n = fread(out, 1, sizeof out - 1, f);
    out[n] = '\0';
    fclose(f);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_default_table_runs_the_application(void **state)
{
    (void)state;
    /* Without --config: the application's table, at the source-tree path the build gave
     * (run from elsewhere, so a path relative to the working directory would not do). */
    char cmd[700], abs[PATH_MAX];
    assert_non_null(realpath(plc, abs));
    assert_true(snprintf(cmd, sizeof cmd,
                         "cd /tmp && %s run --emulate x20cp1486 --cycles 10 2>&1", abs) <
                (int)sizeof cmd);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    out[fread(out, 1, sizeof out - 1, p)] = '\0';
    int st = pclose(p);
    /* Every program of the table is registered and its [io] driver is the twin: the whole
     * application runs (10 class-#1 cycles = 10 bus cycles of the twin). */
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    expect_out("/tasks/tasks.cfg; cost model");
    expect_out("I/O driver twin: 10 bus cycles");
    /* `plc config`: the table in force, as the file format, naming its file. */
    assert_int_equal(run("config"), 0);
    expect_out("/tasks/tasks.cfg)\n[system]\n");
    expect_out("programs = AxisConfig, Main1, Axis_00");
    expect_out("cycle = 62.4 ms");
    expect_out("failure_reaction = log\n");
    /* $PLC_CONFIG overrides the build's path, --config overrides both. */
    assert_int_equal(run("check --config plc_runtime/examples/load.cfg"), 0);
    char env[700];
    assert_true(snprintf(env, sizeof env, "PLC_CONFIG=plc_runtime/examples/load.cfg %s", plc) <
                (int)sizeof plc);
    char saved[512];
    memcpy(saved, plc, sizeof saved);
    memcpy(plc, env, sizeof plc);
    int rc = run("check");
    expect_out("task configuration: plc_runtime/examples/load.cfg");
    assert_int_equal(run("config"), 0);
    expect_out("(source: plc_runtime/examples/load.cfg)");
    assert_true(snprintf(plc, sizeof plc, "PLC_CONFIG=/nonexistent.cfg %s", saved) <
                (int)sizeof plc);
    assert_int_equal(run("run"), 1);
    expect_out("plc: /nonexistent.cfg: cannot open: No such file or directory");
    memcpy(plc, saved, sizeof saved);
    assert_int_equal(rc, 0);
}

static void test_bad_options_and_files(void **state)
{
    (void)state;
    assert_int_equal(run("run --frobnicate"), 1);
    expect_out("unknown option '--frobnicate'");
    assert_int_equal(run("run --cycles -3"), 1);
    expect_out("--cycles");
    assert_int_equal(run("run --emulate x20cp9999"), 1);
    expect_out("unknown target");
    assert_int_equal(run("run --duration"), 1);
    expect_out("needs a value");
    assert_int_equal(run("run --duration inf"), 1);
    expect_out("--duration: 'inf' is not a positive number of seconds (at most 10000000)");
    assert_int_equal(run("run --cpu-factor inf"), 1);
    expect_out("--cpu-factor: 'inf' is not a positive number up to 1000");
    assert_int_equal(run("explode"), 1);
    expect_out("unknown command 'explode'");
    assert_int_equal(run("config --config x.cfg"), 1);
    expect_out("'config' takes no options");
    assert_int_equal(run(""), 1);
    expect_out("usage: plc run");
    assert_int_equal(run("run --reaction reboot"), 1);
    expect_out("--reaction: 'reboot' is not log or service");
    assert_int_equal(run("run --cost-model guess"), 1);
    expect_out("--cost-model: 'guess' is not fixed, reported or measured");
    assert_int_equal(run("run --cpu-factor 0"), 1);
    expect_out("--cpu-factor: '0' is not a positive number");
    assert_int_equal(run("run --duration soon"), 1);
    expect_out("--duration: 'soon' is not a positive number of seconds");
    assert_int_equal(run("run --cycles 0"), 1);
    expect_out("--cycles: '0' is not a positive integer");
    char many[1024] = "run --stub-missing";
    for (int i = 0; i <= 16; i++)
        strcat(many, " --fault Main1:1:1");
    assert_int_equal(run(many), 1);
    expect_out("too many --fault options");
    assert_int_equal(run("run --stub-missing --emulate x20cp1486 --cycles 1 --trace /nonexistent/t.json"), 1);
    expect_out("--trace /nonexistent/t.json: cannot create");
    assert_int_equal(run("run --stub-missing --emulate x20cp1486 --cycles 1 --profile /nonexistent/p.json"), 1);
    expect_out("--profile /nonexistent/p.json: cannot write");
    assert_int_equal(run("run --config /nonexistent/plc.cfg"), 1);
    expect_out("/nonexistent/plc.cfg: cannot open");
    assert_int_equal(run("check --config /tmp"), 1); /* once "file larger than 1048575 bytes" */
    expect_out("plc: /tmp: not a regular file (a directory)\n");
    write_file("/tmp/plc_cli_bad.cfg", "[class 1]\ncycle = 0.4 ms\ntolerance = 0 ms\n"
                                       "programs = Ghost\n");
    assert_int_equal(run("run --config /tmp/plc_cli_bad.cfg --emulate x20cp1486"), 1);
    expect_out("/tmp/plc_cli_bad.cfg:4: unknown program 'Ghost' in class 1");
    write_file("/tmp/plc_cli_bad.cfg", "[class 1]\ncycle = 0.3 ms\ntolerance = 0 ms\n");
    assert_int_equal(run("check --config /tmp/plc_cli_bad.cfg"), 1);
    expect_out("/tmp/plc_cli_bad.cfg:1: cycle 0.3 ms of class 1 is not a multiple of the system tick 0.4 ms");
    assert_int_equal(run("run --stub-missing --emulate x20cp1486 --fault Nobody:5:1"), 1);
    expect_out("'Nobody' is in no task class");
    remove("/tmp/plc_cli_bad.cfg");
}

static void test_emulated_run_profile_and_trace(void **state)
{
    (void)state;
    assert_int_equal(run("run --config plc_runtime/examples/load.cfg --emulate x20cp1486 "
                         "--duration 2 --profile /tmp/plc_cli_p.json --trace /tmp/plc_cli_t.json"), 0);
    expect_out("#1     0.4 ms");
    expect_out("Motion");
    expect_out("cycle-time violations: 0");
    slurp("/tmp/plc_cli_p.json");
    expect_out("\"mode\":\"emulated\"");
    expect_out("\"class\":1,\"cycle_us\":400.000,\"tolerance_us\":400.000,\"cycles\":5000,");
    slurp("/tmp/plc_cli_t.json");
    expect_out("\"name\":\"Cyclic #1 [0.4 ms]\"");
    remove("/tmp/plc_cli_p.json");
    remove("/tmp/plc_cli_t.json");
}

static void test_fault_makes_exit_status_2(void **state)
{
    (void)state;
    /* Motion costs <= 70 us; +900 us on cycle 77 passes cycle + tolerance (800 us). */
    assert_int_equal(run("run --config plc_runtime/examples/load.cfg --emulate x20cp1486 "
                         "--cycles 200 --fault Motion:900:77 --reaction service"), 2);
    expect_out("CYCLE-TIME VIOLATION: task class #1 (cycle 0.4 ms, tolerance 0.4 ms) cycle 77, "
               "program Motion running");
    expect_out("SERVICE MODE");
    expect_out("cycle-time violations: 1 (service mode)");
}

/* A real-time run stopped by sig: exits normally (0, or 2 after a host stall) having
 * stopped the classes and printed the profile, which comes after the exit functions. */
static void stop_by_signal(int sig)
{
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        freopen("/tmp/plc_cli_sig.txt", "w", stdout);
        execl(plc, plc, "run", "--config", "plc_runtime/examples/load.cfg", "--quiet", (char *)NULL);
        _exit(127);
    }
    struct timespec ts = {0, 300000000L};
    nanosleep(&ts, NULL);
    kill(pid, sig);
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    assert_true(WEXITSTATUS(st) == 0 || WEXITSTATUS(st) == 2); /* 2: the host overran */
    slurp("/tmp/plc_cli_sig.txt");
    remove("/tmp/plc_cli_sig.txt");
    expect_out("Profile: real time (host)");
}

/* Service mode in real time: the cyclic classes stop, the process stays up (its interfaces
 * alive) until SIGTERM, then exits 2 (a violation) after the exit functions and the profile.
 * The fault burns 240 ms on cycle 3 against a budget of 80 ms, above the host stalls here. */
static void test_service_mode_keeps_process_alive(void **state)
{
    (void)state;
    write_file("/tmp/plc_cli_service.cfg", "[system]\ntick = 1 ms\nreaction = service\n"
                                           "[class 1]\ncycle = 40 ms\ntolerance = 40 ms\n"
                                           "programs = Empty\n[program Empty]\nbusy = 0 us\n"
                                           "[fault]\nprogram = Empty\nextra = 240 ms\ncycles = 3\n");
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        freopen("/tmp/plc_cli_service.txt", "w", stdout);
        dup2(fileno(stdout), fileno(stderr));
        execl(plc, plc, "run", "--config", "/tmp/plc_cli_service.cfg", "--quiet", (char *)NULL);
        _exit(127);
    }
    struct timespec ts = {0, 700000000L}; /* 20 ms start + 80 ms + 240 ms burn, and margin */
    nanosleep(&ts, NULL);
    int st;
    assert_int_equal(waitpid(pid, &st, WNOHANG), 0); /* still running */
    kill(pid, SIGTERM);
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 2);
    slurp("/tmp/plc_cli_service.txt");
    remove("/tmp/plc_cli_service.txt");
    remove("/tmp/plc_cli_service.cfg");
    expect_out("cycle 3, program Empty running");
    expect_out("SERVICE MODE: cyclic task classes stopped");
    expect_out("cycle-time violations: 1 (service mode)");
}

/* The operator's reset in real time: the same overrun, then SIGUSR1 (as `systemctl kill -s
 * USR1 plc`) leaves service mode, class #1 cycles again, SIGTERM ends the run: status 2 (the
 * violation stays counted), the reset logged, more cycles than the three before it. */
static void test_sigusr1_leaves_service_mode(void **state)
{
    (void)state;
    write_file("/tmp/plc_cli_reset.cfg", "[system]\ntick = 1 ms\nreaction = service\n"
                                         "[class 1]\ncycle = 40 ms\ntolerance = 40 ms\n"
                                         "programs = Empty\n[program Empty]\nbusy = 0 us\n"
                                         "[fault]\nprogram = Empty\nextra = 240 ms\ncycles = 3\n");
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        freopen("/tmp/plc_cli_reset.txt", "w", stdout);
        dup2(fileno(stdout), fileno(stderr));
        execl(plc, plc, "run", "--config", "/tmp/plc_cli_reset.cfg", "--quiet", "--profile",
              "/tmp/plc_cli_reset.json", (char *)NULL);
        _exit(127);
    }
    struct timespec ts = {0, 700000000L}; /* 20 ms start + 80 ms + 240 ms burn, and margin */
    nanosleep(&ts, NULL);
    int st;
    assert_int_equal(waitpid(pid, &st, WNOHANG), 0); /* still running, in service mode */
    kill(pid, SIGUSR1);
    nanosleep(&ts, NULL); /* the restart 20 ms on, then 40 ms cycles */
    kill(pid, SIGTERM);
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 2);
    slurp("/tmp/plc_cli_reset.txt");
    expect_out("cycle 3, program Empty running");
    expect_out("SERVICE MODE: cyclic task classes stopped");
    expect_out("SERVICE RESET: leaving service mode");
    slurp("/tmp/plc_cli_reset.json");
    expect_out("\"service_mode\":false");
    const char *c = strstr(out, "\"cycles\":");
    assert_non_null(c);
    assert_true(atoi(c + 9) > 3); /* class #1 ran again after the reset */
    remove("/tmp/plc_cli_reset.txt");
    remove("/tmp/plc_cli_reset.json");
    remove("/tmp/plc_cli_reset.cfg");
}

static void test_sigterm_stops_cleanly(void **state)
{
    (void)state;
    stop_by_signal(SIGTERM);
}

static void test_ctrl_c_stops_cleanly(void **state)
{
    (void)state;
    stop_by_signal(SIGINT);
}

static void test_realtime_trace(void **state)
{
    (void)state;
    /* 2 would be a host stall past the 0.8 ms budget: possible on a loaded VM. */
    int rc = run("run --config plc_runtime/bench/class1.cfg --cycles 50 --quiet "
                 "--trace /tmp/plc_cli_rt.json --profile /tmp/plc_cli_rt_p.json");
    assert_true(rc == 0 || rc == 2);
    slurp("/tmp/plc_cli_rt_p.json");
    expect_out("\"mode\":\"realtime\"");
    expect_out("\"cycles\":50,");
    slurp("/tmp/plc_cli_rt.json");
    expect_out("\"name\":\"Cyclic #1 cycle\",\"cat\":\"cycle\"");
    expect_out("\"args\":{\"cycle\":50}");
    remove("/tmp/plc_cli_rt.json");
    remove("/tmp/plc_cli_rt_p.json");
}

static void test_make_install(void **state)
{
    (void)state;
    const char *build = getenv("BUILD");
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "rm -rf /tmp/plc_inst && make -s BUILD=%s plc-install "
             "PREFIX=/tmp/plc_inst > /dev/null 2>&1", build ? build : "build");
    assert_int_equal(system(cmd), 0);
    assert_int_equal(access("/tmp/plc_inst/bin/plc", X_OK), 0);
    slurp("/tmp/plc_inst/lib/systemd/system/plc.service");
    expect_out("ExecStart=/tmp/plc_inst/bin/plc run --config /tmp/plc_inst/etc/plc/plc.cfg");
    expect_out("LimitRTPRIO=99");
    /* The application's table, installed as it is in the source tree (comments and all). */
    static char shipped[1 << 14];
    slurp("tasks/tasks.cfg");
    memcpy(shipped, out, sizeof shipped);
    slurp("/tmp/plc_inst/etc/plc/plc.cfg");
    assert_string_equal(out, shipped);
    expect_out("cycle = 62.4 ms");
    assert_int_equal(access("/tmp/plc_inst/share/doc/plc/examples/load.cfg", R_OK), 0);
    /* The installed default is the Figure 8.1 table, every program of it registered. */
    assert_int_equal(run("check --config /tmp/plc_inst/etc/plc/plc.cfg"), 0);
    /* The twin's drive table and plant file, installed as they are in the source tree. */
    static const char *const twin_files[][2] = {
        {"twin/acopos.params", "/tmp/plc_inst/etc/plc/acopos.params"},
        {"twin/plant.params", "/tmp/plc_inst/etc/plc/plant.params"}};
    for (int i = 0; i < 2; i++) {
        slurp(twin_files[i][0]);
        memcpy(shipped, out, sizeof shipped);
        slurp(twin_files[i][1]);
        assert_string_equal(out, shipped);
    }
    /* The installed plc, started from an empty directory, reads the installed table without
     * --config and the twin's installed files, none of the source tree's: the whole
     * application runs on the twin. */
    assert_int_equal(system("rm -rf /tmp/plc_inst_cwd && mkdir /tmp/plc_inst_cwd"), 0);
    char saved[512];
    memcpy(saved, plc, sizeof saved);
    snprintf(plc, sizeof plc, "cd /tmp/plc_inst_cwd && /tmp/plc_inst/bin/plc");
    int rc = run("run --emulate x20cp1486 --cycles 10");
    int rc_app = rc;
    static char app_out[sizeof out];
    memcpy(app_out, out, sizeof app_out);
    /* A broken installed file is the one refused: the installed plc reads these two. */
    int rc_bad[2];
    static char bad_out[2][2048];
    for (int i = 0; i < 2 && rc_app == 0; i++) {
        write_file(twin_files[i][1], "[broken]\n");
        rc_bad[i] = run("run --emulate x20cp1486 --cycles 10");
        memcpy(bad_out[i], out, sizeof bad_out[i] - 1); /* the error is in its first line */
        slurp(twin_files[i][0]);
        write_file(twin_files[i][1], out);
    }
    memcpy(plc, saved, sizeof saved);
    memcpy(out, app_out, sizeof out);
    assert_int_equal(rc_app, 0);
    expect_out("config /tmp/plc_inst/etc/plc/plc.cfg; cost model");
    expect_out("I/O driver twin: 10 bus cycles");
    for (int i = 0; i < 2; i++) {
        assert_int_equal(rc_bad[i], 1);
        cli_expect(bad_out[i], twin_files[i][1]);
        cli_expect(bad_out[i], ":1: unknown section [broken]");
    }
    /* A second install keeps the table and the twin's files the user edited. */
    write_file("/tmp/plc_inst/etc/plc/plc.cfg", "# edited\n");
    write_file("/tmp/plc_inst/etc/plc/plant.params", "; edited\n");
    snprintf(cmd, sizeof cmd, "make -s BUILD=%s plc-install PREFIX=/tmp/plc_inst > /dev/null 2>&1",
             build ? build : "build");
    assert_int_equal(system(cmd), 0);
    slurp("/tmp/plc_inst/etc/plc/plc.cfg");
    assert_string_equal(out, "# edited\n");
    slurp("/tmp/plc_inst/etc/plc/plant.params");
    assert_string_equal(out, "; edited\n");
    assert_int_equal(system("rm -rf /tmp/plc_inst_cwd"), 0);
    assert_int_equal(system("rm -rf /tmp/plc_inst"), 0);
}


/* --- issue 10: bad values refused, every stop signal handled -------------------------- */

/* run() under `timeout 20`: a hang becomes a failure (status 124), not a stuck test. */
static int run_timeout(const char *args)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "timeout 20 %s %s 2>&1", plc, args);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, sizeof out - 1, p);
    out[n] = '\0';
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* A duration that rounds to 0 ns meant "no limit": the run never ended. */
static void test_duration_rounding_to_zero_refused(void **state)
{
    (void)state;
    assert_int_equal(run_timeout("run --stub-missing --emulate x20cp1486 --duration 1e-10"), 1);
    expect_out("--duration: '1e-10' rounds to 0 ns");
    assert_int_equal(run("run --stub-missing --emulate x20cp1486 --duration '0.4 ns'"), 1);
    expect_out("--duration: '0.4 ns' rounds to 0 ns");
}

/* 128 characters whose first 127 are another valid fault (cycle 1 instead of 12). */
static void test_long_fault_refused(void **state)
{
    (void)state;
    char args[512], spec[160] = "Main1:5:";
    size_t n = strlen(spec);
    memset(spec + n, '0', 118);
    strcpy(spec + n + 118, "12");
    assert_int_equal(strlen(spec), 128);
    snprintf(args, sizeof args, "run --stub-missing --emulate x20cp1486 --cycles 20 --fault %s",
             spec);
    assert_int_equal(run(args), 1);
    expect_out("--fault 'Main1:5:000");
    expect_out("is longer than 127 characters");
}

static void test_sighup_stops_cleanly(void **state)
{
    (void)state;
    stop_by_signal(SIGHUP);
}

/* stdout a pipe whose reader is gone before the first line (`plc run ... | head -1` once
 * head has left): the run ends normally (not status 141), the exit functions ran before the
 * profile is printed and the --profile file is written whole. */
static void test_closed_stdout_pipe(void **state)
{
    (void)state;
    int fd[2];
    assert_int_equal(pipe(fd), 0);
    close(fd[0]);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        dup2(fd[1], STDOUT_FILENO);
        freopen("/tmp/plc_cli_pipe_err.txt", "w", stderr);
        execl(plc, plc, "run", "--config", "plc_runtime/examples/load.cfg", "--emulate",
              "x20cp1486", "--duration", "1", "--profile", "/tmp/plc_cli_pipe.json", (char *)NULL);
        _exit(127);
    }
    close(fd[1]);
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st)); /* not killed by SIGPIPE */
    assert_int_equal(WEXITSTATUS(st), 0);
    slurp("/tmp/plc_cli_pipe.json");
    expect_out("\"class\":1,\"cycle_us\":400.000,\"tolerance_us\":400.000,\"cycles\":2500,");
    remove("/tmp/plc_cli_pipe.json");
    remove("/tmp/plc_cli_pipe_err.txt");
}

int main(void)
{
    /* The shipped table runs the command console: on a socket of this test's own, so that
     * another plc on this machine (another build's tests, an operator's) is no conflict. */
    char sock[64];
    snprintf(sock, sizeof sock, "/tmp/test_plc_cli_%ld.sock", (long)getpid());
    setenv("PLC_CONSOLE_SOCKET", sock, 1);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_table_runs_the_application),
        cmocka_unit_test(test_bad_options_and_files),
        cmocka_unit_test(test_emulated_run_profile_and_trace),
        cmocka_unit_test(test_fault_makes_exit_status_2),
        cmocka_unit_test(test_service_mode_keeps_process_alive),
        cmocka_unit_test(test_sigusr1_leaves_service_mode),
        cmocka_unit_test(test_sigterm_stops_cleanly),
        cmocka_unit_test(test_ctrl_c_stops_cleanly),
        cmocka_unit_test(test_realtime_trace),
        cmocka_unit_test(test_make_install),
        cmocka_unit_test(test_duration_rounding_to_zero_refused),
        cmocka_unit_test(test_long_fault_refused),
        cmocka_unit_test(test_sighup_stops_cleanly),
        cmocka_unit_test(test_closed_stdout_pipe),
    };
    plc_rt_lock(); /* it runs plc in real time too */
    return cmocka_run_group_tests(tests, setup, NULL);
}
