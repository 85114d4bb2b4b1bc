/* test_plc_retain.c -- RETAIN variables: a warm restart restores them (the parameter set in
 * force, a RobotParameter STRUCT, and a counter of a cyclic program), a cold reset starts from
 * the initial values, a file for another layout or a damaged one is refused whole (the start
 * refused, the file kept; a cold start keeps it aside), a second runtime on the file is
 * refused, a process killed while saving leaves the old or the new file complete, and the
 * real-time supervisor saves periodically. */
#define _GNU_SOURCE /* flock (plc_rt_lock.h), pthread_setaffinity_np */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_rt.h"
#include "tests/plc_runtime/plc_pv_test.h"
#include "tests/plc_runtime/plc_rt_lock.h"
#include "tests/plc_runtime/plc_test.h"

static PlcConfig cfg;
static char path[256];
static int pv_count, pv_scratch, pv_param;
static unsigned count_flags = PLC_PV_RETAIN;

/* Main1 counts its cycles in a RETAIN LINT (in place) and keeps a non-retained LREAL. */
static int main_init(PlcContext *ctx, void *u)
{
    (void)u;
    int64_t zero = 0;
    pv_count = plc_pv_declare_typed(ctx, "main.cycles", &plc_type_lint, "", count_flags, &zero);
    pv_scratch = plc_pv_declare(ctx, "main.scratch", -1.0);
    return pv_count >= 0 && pv_scratch >= 0 ? 0 : -1;
}
static void main_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    int64_t *n;
    if (plc_pv_edit(ctx, pv_count, &plc_type_lint, (void **)&n) == PLC_OK)
        (*n)++;
    plc_pv_write(ctx, pv_scratch, 42.0);
}

/* A runtime with the parameter set (version 0, RETAIN, of type ptype) and Main1, warm or
 * cold on path; log: where the restore is said (or NULL). */
static PlcRuntime *prepare(const PlcType *ptype, int cold, FILE *log)
{
    plc_registry_clear();
    PlcProgram m = {"Main1", main_init, main_cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&m), PLC_OK);
    PlcRuntime *rt = plc_test_create(&cfg, "[system]\ncost_model = fixed\ncost = 10 us\n"
                                          "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
                                          "programs = Main1\n", 1, 0);
    rt->log_file = log;
    RobotParameter p;
    robot_fill_version(&p, 0);
    pv_param = plc_client_declare(rt, "robot.parameter", ptype, "", PLC_PV_RETAIN, &p);
    assert_true(pv_param >= 0);
    assert_int_equal(plc_runtime_set_retain(rt, path, cold, 0), PLC_OK);
    return rt;
}

static PlcRuntime *start(const PlcType *ptype, int cold, FILE *log)
{
    char err[PLC_ERR_MAX + 128];
    PlcRuntime *rt = prepare(ptype, cold, log);
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    return rt;
}

/* A start that must be refused: err must say why (text) and name the file. */
static void start_refused(const PlcType *ptype, int cold, const char *why)
{
    char err[PLC_ERR_MAX + 1024];
    PlcRuntime *rt = prepare(ptype, cold, NULL);
    alarm(10); /* a FIFO used to block the start for ever: a regression fails, not hangs */
    int rc = plc_runtime_init(rt, err, sizeof err);
    alarm(0);
    if (rc == 0)
        fail_msg("the start with %s was not refused", path);
    if (!strstr(err, why) || !strstr(err, path))
        fail_msg("the refusal does not say '%s' and name %s: %s", why, path, err);
    assert_int_equal(rt->started, 0);
    plc_runtime_destroy(rt);
}

/* The whole of a file (at most n - 1 bytes) into buf; its length, -1 when it cannot be read. */
static long file_bytes(const char *name, char *buf, size_t n)
{
    FILE *f = fopen(name, "rb");
    if (!f)
        return -1;
    size_t k = fread(buf, 1, n - 1, f);
    buf[k] = '\0';
    fclose(f);
    return (long)k;
}

static void set_version(PlcRuntime *rt, uint64_t k)
{
    PlcTx tx;
    RobotParameter p;
    robot_fill_version(&p, k);
    assert_int_equal(plc_client_begin(rt, &tx), PLC_OK);
    assert_int_equal(plc_client_tx_write(&tx, pv_param, robot_param_type(), &p), PLC_OK);
    assert_int_equal(plc_client_commit(&tx), PLC_OK);
}

static long long version_in(PlcRuntime *rt)
{
    RobotParameter p;
    PlcPvInfo in; /* read with the type declared, which may be a changed one */
    assert_int_equal(plc_client_info(rt, pv_param, &in), PLC_OK);
    assert_int_equal(plc_client_read(rt, pv_param, in.type, &p), PLC_OK);
    return robot_version_of(&p);
}

static int64_t count_in(PlcRuntime *rt)
{
    int64_t n = -1;
    assert_int_equal(plc_client_read(rt, pv_count, &plc_type_lint, &n), PLC_OK);
    return n;
}

static void run(PlcRuntime *rt, uint64_t cycles)
{
    PlcRunLimits lim = {cycles, 0, NULL};
    plc_emulate_run(rt, &lim, NULL);
}

/* A first run: 10 cycles, parameter version 7, saved at its end. */
static void first_run(void)
{
    PlcRuntime *rt = start(robot_param_type(), 0, NULL);
    run(rt, 10);
    set_version(rt, 7);
    assert_int_equal(plc_retain_final(rt), 0);
    plc_runtime_destroy(rt);
}

static int setup(void **state)
{
    (void)state;
    snprintf(path, sizeof path, "/tmp/plc_retain_test.%ld.ret", (long)getpid());
    unlink(path);
    count_flags = PLC_PV_RETAIN;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char lock[300];
    unlink(path);
    snprintf(lock, sizeof lock, "/tmp/.%s.lock", strrchr(path, '/') + 1);
    unlink(lock);
    snprintf(lock, sizeof lock, "/tmp/.%s.real.lock", strrchr(path, '/') + 1);
    unlink(lock); /* test_save_through_symlink's target */
    plc_registry_clear();
    return 0;
}

static void test_warm_restart_restores(void **state)
{
    (void)state;
    first_run();
    FILE *log = tmpfile();
    char text[2048];
    PlcRuntime *rt = start(robot_param_type(), 0, log);
    assert_int_equal(version_in(rt), 7);
    assert_int_equal(count_in(rt), 10);
    double scratch = 0;
    assert_int_equal(plc_client_read_lreal(rt, pv_scratch, &scratch), PLC_OK);
    assert_true(scratch == -1.0);          /* not RETAIN: its initial value */
    run(rt, 5);
    assert_int_equal(count_in(rt), 15);    /* Main1 counts on from the restored value */
    plc_test_read_log(log, text, sizeof text);
    assert_non_null(strstr(text, "warm restart: RETAIN variables restored"));
    rt->log_file = NULL;
    plc_runtime_destroy(rt);
}

static void test_cold_reset_clears(void **state)
{
    (void)state;
    first_run();
    PlcRuntime *rt = start(robot_param_type(), 1, NULL);
    assert_int_equal(version_in(rt), 0);
    assert_int_equal(count_in(rt), 0);
    assert_int_equal(plc_runtime_set_retain(rt, path, 0, 0), PLC_ERR_STATE); /* too late */
    assert_int_equal(plc_retain_final(rt), 0);   /* the cold values replace the file */
    plc_runtime_destroy(rt);
    rt = start(robot_param_type(), 0, NULL);
    assert_int_equal(version_in(rt), 0);
    plc_runtime_destroy(rt);
}

/* A file the reader refuses is never replaced: the warm start is refused, naming the file and
 * why, the file keeps its bytes; a cold start then starts from the initial values and keeps
 * the file aside as PATH.refused with the same bytes, and saves a new one at PATH. */
static void expect_refused(const PlcType *ptype, const char *why)
{
    static char before[1 << 16], after[1 << 16];
    char aside[300];
    long n = file_bytes(path, before, sizeof before);
    assert_true(n >= 0);
    start_refused(ptype, 0, why);
    assert_int_equal(file_bytes(path, after, sizeof after), n);
    assert_memory_equal(before, after, (size_t)n);
    /* Cold: refused file aside, initial values, a save of our own at PATH. */
    FILE *log = tmpfile();
    char text[4096];
    PlcRuntime *rt = start(ptype, 1, log);
    assert_int_equal(version_in(rt), 0);
    assert_int_equal(count_in(rt), 0);
    snprintf(aside, sizeof aside, "%s.refused", path);
    assert_int_equal(file_bytes(aside, after, sizeof after), n);
    assert_memory_equal(before, after, (size_t)n);
    assert_int_equal(access(path, F_OK), -1); /* moved, not copied: nothing is at PATH */
    assert_int_equal(plc_retain_final(rt), 0);
    plc_test_read_log(log, text, sizeof text);
    if (!strstr(text, why) || !strstr(text, "is kept as") || !strstr(text, aside))
        fail_msg("the cold start's log does not say '%s' and where the file is kept: %s", why,
                 text);
    rt->log_file = NULL;
    plc_runtime_destroy(rt);
    rt = start(ptype, 0, NULL); /* the file the cold start saved is ours */
    plc_runtime_destroy(rt);
    unlink(aside);
}

static void test_another_layout_is_refused(void **state)
{
    (void)state;
    first_run();
    /* The parameter set of the next release: the same struct, one unit changed (m -> mm). */
    static PlcMember members[ROBOT_FIELDS_MAX];
    static PlcType changed;
    changed = *robot_param_type();
    memcpy(members, changed.members, sizeof(PlcMember) * changed.nmembers);
    members[0].unit = "mm";
    changed.members = members;
    expect_refused(&changed, "was saved for another layout of the RETAIN variables");
    /* And a program that no longer retains its counter. */
    count_flags = 0;
    expect_refused(robot_param_type(), "another layout");
}

static void damage(long at, int truncate_instead)
{
    FILE *f = fopen(path, "r+b");
    assert_non_null(f);
    if (truncate_instead) {
        assert_int_equal(ftruncate(fileno(f), at), 0);
    } else {
        fseek(f, at, SEEK_SET);
        int c = fgetc(f);
        fseek(f, at, SEEK_SET);
        fputc(c ^ 0x40, f);
    }
    fclose(f);
}

static void test_damaged_file_is_refused(void **state)
{
    (void)state;
    first_run();
    damage(100, 0);                 /* one bit in the payload */
    expect_refused(robot_param_type(), "is corrupt (checksum)");
    first_run();
    damage(60, 1);                  /* a file cut short */
    expect_refused(robot_param_type(), "is truncated");
    FILE *f = fopen(path, "w");
    fputs("not a retain file\n", f);
    fclose(f);
    expect_refused(robot_param_type(), "is not a retain file");
}

/* --- a kill while saving ------------------------------------------------------------------ */

/* Temporaries of path in its folder (/tmp): .NAME.tmp.PID.XXXXXX of saver pid (0: any);
 * remove: unlink them. */
static int temps_of(pid_t pid, int remove)
{
    char prefix[300], full[600];
    const char *base = strrchr(path, '/') + 1;
    int n = 0;
    struct dirent *e;
    DIR *d = opendir("/tmp");
    assert_non_null(d);
    if (pid)
        snprintf(prefix, sizeof prefix, ".%s.tmp.%ld.", base, (long)pid);
    else
        snprintf(prefix, sizeof prefix, ".%s.tmp.", base);
    while ((e = readdir(d)) != NULL)
        if (strncmp(e->d_name, prefix, strlen(prefix)) == 0) {
            n++;
            snprintf(full, sizeof full, "/tmp/%s", e->d_name);
            if (remove)
                unlink(full);
        }
    closedir(d);
    return n;
}

/* The child saves version 1, 2, 3, ... as fast as it can until it is killed. */
static void saver_child(void)
{
    PlcRuntime *rt = start(robot_param_type(), 1, NULL);
    char err[512];
    for (uint64_t k = 1;; k++) {
        set_version(rt, k);
        if (plc_retain_save(rt, path, err, sizeof err) != 0) {
            fprintf(stderr, "child: %s\n", err);
            _exit(3);
        }
    }
}

static void test_kill_during_saves_leaves_a_complete_file(void **state)
{
    (void)state;
    first_run();
    long long last = 7;
    int mid_save = 0;
    srand(12345);
    for (int round = 0; round < 12; round++) {
        pid_t pid = fork();
        assert_true(pid >= 0);
        if (pid == 0)
            saver_child();
        struct timespec ts = {0, 20000000L + (rand() % 20000) * 1000L}; /* 20..40 ms */
        nanosleep(&ts, NULL);
        kill(pid, SIGKILL);
        int st;
        waitpid(pid, &st, 0);
        assert_true(WIFSIGNALED(st));       /* killed while saving, not ended by an error */
        FILE *log = tmpfile();
        char text[2048];
        PlcRuntime *rt = start(robot_param_type(), 0, log);
        long long k = version_in(rt);
        plc_test_read_log(log, text, sizeof text);
        if (!strstr(text, "warm restart: RETAIN variables restored"))
            fail_msg("round %d: the file left by the kill was not restored: %s", round, text);
        assert_true(k >= 1);                /* a whole version the child saved, never a mix */
        last = k;
        rt->log_file = NULL;
        plc_runtime_destroy(rt);
        mid_save += temps_of(pid, 0) > 0;   /* what a kill between create and rename leaves */
    }
    /* The next save removes the temporaries of every killed saver (their PIDs have ended). */
    PlcRuntime *rt = start(robot_param_type(), 0, NULL);
    char err[512];
    if (plc_retain_save(rt, path, err, sizeof err) != 0)
        fail_msg("save after the kills: %s", err);
    plc_runtime_destroy(rt);
    assert_int_equal(temps_of(0, 0), 0);
    print_message("last version restored after a kill: %lld; %d of 12 kills hit a save between "
                  "create and rename\n", last, mid_save);
}

/* --- issue 10, item 5: how a save treats the file it replaces --------------------------- */

static void save_ok(PlcRuntime *rt)
{
    char err[512];
    if (plc_retain_save(rt, path, err, sizeof err) != 0)
        fail_msg("save: %s", err);
}

/* Two saves in a row over a file of mode 0600: the mode stays (it used to become 0644), no
 * temporary is left. */
static void test_save_keeps_mode(void **state)
{
    (void)state;
    first_run();
    assert_int_equal(chmod(path, 0600), 0);
    PlcRuntime *rt = start(robot_param_type(), 0, NULL);
    save_ok(rt);
    set_version(rt, 8);
    save_ok(rt);
    plc_runtime_destroy(rt);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0600);
    assert_int_equal(temps_of(0, 1), 0);
}

/* The RETAIN file as a symbolic link: written through, the link stays a link, the file it
 * names holds the new version (read back through the link by a warm restart). */
static void test_save_through_symlink(void **state)
{
    (void)state;
    char real[300];
    snprintf(real, sizeof real, "%s.real", path);
    first_run();
    assert_int_equal(rename(path, real), 0);
    assert_int_equal(symlink(real, path), 0);
    PlcRuntime *rt = start(robot_param_type(), 0, NULL);
    assert_int_equal(version_in(rt), 7);
    set_version(rt, 9);
    save_ok(rt);
    plc_runtime_destroy(rt);
    struct stat st;
    assert_int_equal(lstat(path, &st), 0);
    int is_link = S_ISLNK(st.st_mode);
    rt = start(robot_param_type(), 0, NULL);
    long long k = version_in(rt);
    plc_runtime_destroy(rt);
    unlink(real);
    assert_true(is_link);
    assert_int_equal(k, 9);
    assert_int_equal(temps_of(0, 1), 0);
}

/* A temporary of a killed saver (its PID ended; also the naming before issue 10) is removed
 * by the next save. */
static void test_stale_temporary_removed(void **state)
{
    (void)state;
    pid_t dead = fork();
    assert_true(dead >= 0);
    if (dead == 0)
        _exit(0);
    assert_int_equal(waitpid(dead, NULL, 0), dead);
    char stale[400], legacy[400];
    snprintf(stale, sizeof stale, "/tmp/.%s.tmp.%ld.abc123", strrchr(path, '/') + 1, (long)dead);
    snprintf(legacy, sizeof legacy, "%s.tmp.%ld", path, (long)dead);
    FILE *f = fopen(stale, "w");
    assert_non_null(f);
    fclose(f);
    f = fopen(legacy, "w");
    assert_non_null(f);
    fclose(f);
    first_run();
    int left = access(stale, F_OK) == 0, left_legacy = access(legacy, F_OK) == 0;
    unlink(stale);
    unlink(legacy);
    assert_false(left);
    assert_false(left_legacy);
}

/* A FIFO or a folder where the RETAIN file should be: refused with its kind, without blocking
 * (alarm: a regression fails instead of hanging), left as it was. */
static void test_save_refuses_non_regular(void **state)
{
    (void)state;
    PlcRuntime *rt = start(robot_param_type(), 1, NULL);
    char err[512];
    struct stat st;
    assert_int_equal(mkfifo(path, 0600), 0);
    alarm(10);
    int rc = plc_retain_save(rt, path, err, sizeof err);
    alarm(0);
    assert_int_equal(rc, -1);
    assert_non_null(strstr(err, "not a regular file (a FIFO)"));
    assert_int_equal(lstat(path, &st), 0);
    assert_true(S_ISFIFO(st.st_mode));
    unlink(path);
    assert_int_equal(mkdir(path, 0700), 0);
    rc = plc_retain_save(rt, path, err, sizeof err);
    int still_dir = stat(path, &st) == 0 && S_ISDIR(st.st_mode);
    rmdir(path);
    plc_runtime_destroy(rt);
    assert_int_equal(rc, -1);
    assert_non_null(strstr(err, "not a regular file (a directory)"));
    assert_true(still_dir);
    assert_int_equal(temps_of(0, 1), 0);
}

/* A FIFO or a folder given as the RETAIN file: the start is refused with its kind at once,
 * warm or cold (no RETAIN file can ever be saved there; a FIFO used to block the start for
 * ever), the FIFO or folder left as it was. */
static void test_restore_refuses_non_regular(void **state)
{
    (void)state;
    struct stat st;
    assert_int_equal(mkfifo(path, 0600), 0);
    start_refused(robot_param_type(), 0, "not a regular file (a FIFO)");
    start_refused(robot_param_type(), 1, "not a regular file (a FIFO)");
    int still_fifo = lstat(path, &st) == 0 && S_ISFIFO(st.st_mode);
    unlink(path);
    assert_true(still_fifo);
    assert_int_equal(mkdir(path, 0700), 0);
    start_refused(robot_param_type(), 0, "not a regular file (a directory)");
    start_refused(robot_param_type(), 1, "not a regular file (a directory)");
    int still_dir = lstat(path, &st) == 0 && S_ISDIR(st.st_mode);
    rmdir(path);
    assert_true(still_dir);
}

/* The RETAIN file is locked while a runtime uses it: a second one on the same file (here
 * through a symbolic link to it) is refused before any init, and starts once the first is
 * gone. A refused file kept aside twice gets a second name, never replacing the first. */
static void test_second_runtime_refused(void **state)
{
    (void)state;
    char err[PLC_ERR_MAX + 1024], link_path[300], aside[300];
    first_run();
    PlcRuntime *a = start(robot_param_type(), 0, NULL);
    snprintf(link_path, sizeof link_path, "%s.link", path);
    unlink(link_path);
    assert_int_equal(symlink(path, link_path), 0);
    PlcRuntime *b = prepare(robot_param_type(), 0, NULL);
    assert_int_equal(plc_runtime_set_retain(b, link_path, 0, 0), PLC_OK);
    assert_int_not_equal(plc_runtime_init(b, err, sizeof err), 0);
    if (!strstr(err, "in use by another PLC"))
        fail_msg("the second runtime's refusal: %s", err);
    plc_runtime_destroy(b);
    plc_runtime_destroy(a);
    b = start(robot_param_type(), 0, NULL);
    plc_runtime_destroy(b);
    unlink(link_path);
    /* Two refused files kept aside: .refused, then .refused.2. */
    for (int k = 0; k < 2; k++) {
        FILE *f = fopen(path, "w");
        fprintf(f, "operator's file %d\n", k);
        fclose(f);
        b = start(robot_param_type(), 1, NULL);
        plc_runtime_destroy(b);
    }
    char text[64];
    snprintf(aside, sizeof aside, "%s.refused", path);
    assert_true(file_bytes(aside, text, sizeof text) > 0);
    assert_string_equal(text, "operator's file 0\n");
    unlink(aside);
    snprintf(aside, sizeof aside, "%s.refused.2", path);
    assert_true(file_bytes(aside, text, sizeof text) > 0);
    assert_string_equal(text, "operator's file 1\n");
    unlink(aside);
}

/* A temporary in /tmp named for path's saver pid, its modification time age_s ago. */
static void make_temp(char *name, size_t n, long pid, const char *sfx, int age_s)
{
    snprintf(name, n, "/tmp/.%s.tmp.%ld.%s", strrchr(path, '/') + 1, pid, sfx);
    FILE *f = fopen(name, "w");
    assert_non_null(f);
    fputs("partial", f);
    fclose(f);
    struct timespec t[2];
    clock_gettime(CLOCK_REALTIME, &t[0]);
    t[0].tv_sec -= age_s;
    t[1] = t[0];
    assert_int_equal(utimensat(AT_FDCWD, name, t, 0), 0);
}

/* PID reuse: a killed saver's PID may name another, unrelated, live process by the time of
 * the next save. Its temporary (no one holds its lock, an hour old) is removed all the same
 * (it used to stay as long as that process lived); a temporary whose saver holds its lock
 * stays however old, and a fresh one of a live PID stays (a saver between its create and its
 * lock). */
static void test_stale_temporary_of_reused_pid_removed(void **state)
{
    (void)state;
    pid_t other = fork();   /* the process that now has the PID: alive, saves nothing */
    assert_true(other >= 0);
    if (other == 0) {
        pause();
        _exit(0);
    }
    char reused[400], locked[400], fresh[400];
    make_temp(reused, sizeof reused, other, "reused", 3600);
    make_temp(locked, sizeof locked, (long)getpid(), "locked", 3600);
    make_temp(fresh, sizeof fresh, other, "fresh0", 0);
    int fd = open(locked, O_RDWR);
    assert_true(fd >= 0);
    assert_int_equal(flock(fd, LOCK_EX), 0);   /* as a saver holds it while it writes */
    first_run();
    int left_reused = access(reused, F_OK) == 0, left_locked = access(locked, F_OK) == 0,
        left_fresh = access(fresh, F_OK) == 0;
    close(fd);
    kill(other, SIGKILL);
    waitpid(other, NULL, 0);
    unlink(reused);
    unlink(locked);
    unlink(fresh);
    assert_false(left_reused);
    assert_true(left_locked);
    assert_true(left_fresh);
}

/* Real time: the supervisor saves every period while the classes run. */
static void test_real_time_saves_periodically(void **state)
{
    (void)state;
    char err[PLC_ERR_MAX + 128];
    plc_registry_clear();
    PlcProgram m = {"Main1", main_init, main_cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&m), PLC_OK);
    PlcRuntime *rt = plc_test_create(&cfg, "[system]\nreaction = log\n"
                                          "[class 1]\ncycle = 0.8 ms\ntolerance = 0.8 ms\n"
                                          "programs = Main1\n", 0, 0);
    RobotParameter p;
    robot_fill_version(&p, 3);
    pv_param = plc_client_declare(rt, "robot.parameter", robot_param_type(), "", PLC_PV_RETAIN, &p);
    assert_int_equal(plc_runtime_set_retain(rt, path, 1, 20000000LL), PLC_OK); /* every 20 ms */
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    PlcRunLimits lim = {0, 200000000LL, NULL};   /* 200 ms */
    PlcRtReport rep;
    plc_rt_lock();
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    /* 200 ms / 20 ms = 10 periods; the supervisor looks every 5 ms, so at least 7 are met
     * even when the VM stalls it for a period or two. */
    print_message("%llu saves in 200 ms\n", (unsigned long long)rt->retain.saves);
    assert_true(rt->retain.saves >= 7 && rt->retain.saves <= 10);
    plc_runtime_destroy(rt);
    rt = start(robot_param_type(), 0, NULL);
    assert_int_equal(version_in(rt), 3);
    assert_true(count_in(rt) >= 100);             /* 0.8 ms cycles: about 200-250 by the last save */
    plc_runtime_destroy(rt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_warm_restart_restores, setup, teardown),
        cmocka_unit_test_setup_teardown(test_cold_reset_clears, setup, teardown),
        cmocka_unit_test_setup_teardown(test_another_layout_is_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_damaged_file_is_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_kill_during_saves_leaves_a_complete_file, setup, teardown),
        cmocka_unit_test_setup_teardown(test_save_keeps_mode, setup, teardown),
        cmocka_unit_test_setup_teardown(test_save_through_symlink, setup, teardown),
        cmocka_unit_test_setup_teardown(test_stale_temporary_removed, setup, teardown),
        cmocka_unit_test_setup_teardown(test_save_refuses_non_regular, setup, teardown),
        cmocka_unit_test_setup_teardown(test_restore_refuses_non_regular, setup, teardown),
        cmocka_unit_test_setup_teardown(test_second_runtime_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_stale_temporary_of_reused_pid_removed, setup, teardown),
        cmocka_unit_test_setup_teardown(test_real_time_saves_periodically, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
