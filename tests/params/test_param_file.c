/* test_param_file.c -- the parameter file: bit-exact save/load round trip, every read
 * error with its line, a rejected file leaving the set untouched, and saves that fail
 * without leaving a temporary file or truncating the existing one. */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>
#include "params/param_file.h"

static char dir[256]; /* a fresh temporary folder per test */

static int make_dir(void **state)
{
    (void)state;
    snprintf(dir, sizeof(dir), "/tmp/test_param_file.XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int remove_dir(void **state)
{
    char cmd[300];
    (void)state;
    snprintf(cmd, sizeof(cmd), "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static const char *in_dir(const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s", dir, name);
    return buf;
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(fputs(text, f) >= 0, 1);
    assert_int_equal(fclose(f), 0);
}

/* Whole file into buf (NUL-terminated); returns its length. */
static size_t read_text(const char *path, char *buf, size_t n)
{
    FILE *f = fopen(path, "r");
    size_t got;
    assert_non_null(f);
    got = fread(buf, 1, n - 1, f);
    buf[got] = '\0';
    fclose(f);
    return got;
}

static int entries_in_dir(void)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    assert_non_null(d);
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            n++;
    closedir(d);
    return n;
}

/* A set that differs from the defaults in every bit pattern it can: each field moved by
 * one ulp (GearInertia from 0 to the smallest subnormal), still a valid set. */
static void awkward_set(RobotParameter *P)
{
    int i;
    robot_param_default(P);
    for (i = 0; i < robot_param_field_count; i++) {
        double *v = robot_param_ref(P, &robot_param_fields[i]);
        *v = nextafter(*v, INFINITY);
    }
}

/* --- the field table ---------------------------------------------------------------- */

/* Every double of struct RobotParameter has exactly one row in robot_param_fields[]: a
 * field added to the struct but not to the table would never be read, written or
 * validated. The struct holds only doubles, so the rows' offsets must be 0, 8, 16, ... */
static void test_table_covers_struct(void **state)
{
    enum { N = sizeof(RobotParameter) / sizeof(double) };
    int seen[N], i;
    (void)state;
    assert_int_equal(sizeof(RobotParameter) % sizeof(double), 0);
    assert_int_equal(robot_param_field_count, N);
    memset(seen, 0, sizeof(seen));
    for (i = 0; i < robot_param_field_count; i++) {
        unsigned long off = robot_param_fields[i].offset;
        assert_int_equal(off % sizeof(double), 0);
        assert_true(off / sizeof(double) < N);
        seen[off / sizeof(double)]++;
        assert_ptr_equal(robot_param_find(robot_param_fields[i].section,
                                          robot_param_fields[i].name),
                         &robot_param_fields[i]);
        assert_ptr_equal(robot_param_find(NULL, robot_param_fields[i].name),
                         &robot_param_fields[i]); /* names unique across sections */
    }
    for (i = 0; i < N; i++)
        assert_int_equal(seen[i], 1);
}

/* --- round trip --------------------------------------------------------------------- */

static void test_round_trip_bit_exact(void **state)
{
    RobotParameter saved, loaded;
    ParseError err;
    char path[300];
    (void)state;
    in_dir("set.params", path, sizeof(path));
    awkward_set(&saved);
    assert_int_equal(robot_param_validate(&saved, &err), 0);
    assert_int_equal(robot_param_save(path, &saved, &err), 0);
    /* Start from zeros: a field the file forgot would stay 0 and fail the memcmp. */
    memset(&loaded, 0, sizeof(loaded));
    if (robot_param_load(path, &loaded, &err) != 0)
        fail_msg("%s", err.reason);
    assert_memory_equal(&saved, &loaded, sizeof(saved));
    assert_int_equal(entries_in_dir(), 1); /* no temporary file left behind */
}

static void test_saved_file_lists_every_field_by_section(void **state)
{
    RobotParameter P;
    ParseError err;
    char path[300], text[16384], needle[128];
    const char *cursor;
    int i;
    (void)state;
    in_dir("d.params", path, sizeof(path));
    robot_param_default(&P);
    assert_int_equal(robot_param_save(path, &P, &err), 0);
    read_text(path, text, sizeof(text));
    /* Fields appear in table order, each under its section header, with its unit. */
    cursor = text;
    for (i = 0; i < robot_param_field_count; i++) {
        const RobotParamField *f = &robot_param_fields[i];
        const char *hit;
        if (i == 0 || strcmp(f->section, robot_param_fields[i - 1].section) != 0) {
            snprintf(needle, sizeof(needle), "\n[%s]\n", f->section);
            assert_non_null(cursor = strstr(cursor, needle));
        }
        snprintf(needle, sizeof(needle), "; %s [%s]\n%s = ", f->help, f->unit, f->name);
        hit = strstr(cursor, needle);
        if (!hit)
            fail_msg("field %s.%s missing or out of place", f->section, f->name);
        cursor = hit;
    }
}

/* The shipped robot/default.params is the save of the defaults, byte for byte (run from
 * the repository root, as tests/run_tests.sh does). */
static void test_shipped_defaults_file(void **state)
{
    RobotParameter def, loaded;
    ParseError err;
    char path[300], fresh[16384], shipped[16384];
    (void)state;
    robot_param_default(&def);
    memset(&loaded, 0, sizeof(loaded));
    if (robot_param_load("robot/default.params", &loaded, &err) != 0)
        fail_msg("robot/default.params: %s", err.reason);
    assert_memory_equal(&def, &loaded, sizeof(def));
    in_dir("fresh.params", path, sizeof(path));
    assert_int_equal(robot_param_save(path, &def, &err), 0);
    read_text(path, fresh, sizeof(fresh));
    read_text("robot/default.params", shipped, sizeof(shipped));
    assert_string_equal(fresh, shipped);
}

static void test_partial_file_keeps_other_fields(void **state)
{
    RobotParameter P, expect;
    ParseError err;
    char path[300];
    (void)state;
    in_dir("part.params", path, sizeof(path));
    /* Indented keys and an inline comment are ordinary INI. */
    write_text(path, "; only two fields\n[masses]\n  MassLoad = 0.25 ; kg\n"
                     "  MassTravel = 0.6\n");
    robot_param_default(&P);
    P.Iloady = 2e-4; /* a non-default value the file does not mention */
    expect = P;
    expect.MassLoad = 0.25;
    expect.MassTravel = 0.6;
    if (robot_param_load(path, &P, &err) != 0)
        fail_msg("%s", err.reason);
    assert_memory_equal(&expect, &P, sizeof(P));
}

/* --- read errors ------------------------------------------------------------------- */

/* Loading TEXT fails in the file on LINE, in SECTION at KEY (either may be "": none),
 * with CODE and a reason containing WHAT, and leaves the caller's set exactly as it was. */
static void expect_load_error(const char *text, int line, const char *section,
                              const char *key, ParseErrorCode code, const char *what)
{
    RobotParameter P, before;
    ParseError err;
    char path[300];
    in_dir("bad.params", path, sizeof(path));
    write_text(path, text);
    awkward_set(&P); /* not the defaults, so "untouched" is not "reset" */
    before = P;
    memset(&err, 0, sizeof(err));
    assert_int_equal(robot_param_load(path, &P, &err), -1);
    assert_memory_equal(&before, &P, sizeof(P));
    if (err.line != line || strcmp(err.section, section) != 0 || strcmp(err.key, key) != 0 ||
        err.code != code || strcmp(err.file, path) != 0 || !strstr(err.reason, what))
        fail_msg("expected line %d [%s] '%s' %s '%s', got %s:%d [%s] '%s' %s: %s", line,
                 section, key, parse_error_code_name(code), what, err.file, err.line,
                 err.section, err.key, parse_error_code_name(err.code), err.reason);
    /* The reason is the why only: the location is made into text at the edge. */
    snprintf(path, sizeof(path), "line %d: ", line);
    assert_int_not_equal(strncmp(err.reason, path, strlen(path)), 0);
}

static void test_unknown_section(void **state)
{
    (void)state;
    expect_load_error("; comment\n\n[geometri]\nRAD = 0.2\n", 3, "geometri", "",
                      PARSE_ERR_UNKNOWN, "unknown section [geometri]");
    expect_load_error("[geometry]\nRAD = 0.2\n[empty]\n", 3, "empty", "", PARSE_ERR_UNKNOWN,
                      "unknown section [empty]");
}

static void test_unknown_key(void **state)
{
    (void)state;
    expect_load_error("[geometry]\nRAD = 0.2\nRADD = 0.3\n", 3, "geometry", "RADD",
                      PARSE_ERR_UNKNOWN, "unknown key 'RADD'");
    /* Trivial suggestions: the key belongs to another section, or differs in case. */
    expect_load_error("[masses]\nl3 = 0.8\n", 2, "masses", "l3", PARSE_ERR_UNKNOWN,
                      "did you mean [geometry] l3?");
    expect_load_error("[masses]\nmassload = 0.1\n", 2, "masses", "massload", PARSE_ERR_UNKNOWN,
                      "did you mean [masses] MassLoad?");
    expect_load_error("RAD = 0.2\n", 1, "", "RAD", PARSE_ERR_SYNTAX, "before any [section]");
}

static void test_bad_number(void **state)
{
    (void)state;
    expect_load_error("[geometry]\nl3 = 0.8x\n", 2, "geometry", "l3", PARSE_ERR_VALUE,
                      "'0.8x' is not a finite");
    expect_load_error("[geometry]\nl3 = 0.8 # m\n", 2, "geometry", "l3", PARSE_ERR_VALUE,
                      "not a finite");
    expect_load_error("[geometry]\n\nl3 =\n", 3, "geometry", "l3", PARSE_ERR_VALUE,
                      "'' is not a finite");
    expect_load_error("[geometry]\nl3 = nan\n", 2, "geometry", "l3", PARSE_ERR_VALUE,
                      "not a finite");
    expect_load_error("[limits]\nThetaMax = 1e999\n", 2, "limits", "ThetaMax", PARSE_ERR_VALUE,
                      "not a finite");
}

static void test_duplicate_key(void **state)
{
    (void)state;
    expect_load_error("[geometry]\nl3 = 0.8\n\n[geometry]\nl3 = 0.8\n", 5, "geometry", "l3",
                      PARSE_ERR_DUPLICATE, "duplicate key (first set on line 2)");
}

static void test_syntax_error_and_long_line(void **state)
{
    char text[400];
    (void)state;
    expect_load_error("[geometry]\nl3 0.8\n", 2, "", "", PARSE_ERR_SYNTAX, "syntax error");
    memset(text, 'x', sizeof(text));
    memcpy(text, "[geometry]\n; ", 13);
    text[sizeof(text) - 2] = '\n';
    text[sizeof(text) - 1] = '\0';
    expect_load_error(text, 2, "", "", PARSE_ERR_SYNTAX, "longer than");
}

/* What inih would drop silently (issue 10), refused naming the line: old Mac line ends
 * (CR only: the whole file one line), text after a section header, a NUL byte. CR LF is an
 * ordinary line end. */
static void test_cr_line_ends(void **state)
{
    RobotParameter P;
    ParseError err;
    char path[300];
    (void)state;
    expect_load_error("[masses]\rMassLoad = 0.3\r", 1, "", "", PARSE_ERR_SYNTAX,
                      "carriage return without a line feed");
    in_dir("crlf.params", path, sizeof(path));
    write_text(path, "[masses]\r\nMassLoad = 0.3\r\n");
    robot_param_default(&P);
    if (robot_param_load(path, &P, &err) != 0)
        fail_msg("%s", err.reason);
    assert_true(P.MassLoad == 0.3);
}

static void test_text_after_section_header(void **state)
{
    RobotParameter P;
    ParseError err;
    char path[300];
    (void)state;
    expect_load_error("[masses] MassLoad = 0.3\n", 1, "", "", PARSE_ERR_SYNTAX,
                      "text after the section header");
    in_dir("comment.params", path, sizeof(path));
    write_text(path, "[masses]   ; the masses [kg]\nMassLoad = 0.3\n");
    robot_param_default(&P);
    if (robot_param_load(path, &P, &err) != 0)
        fail_msg("%s", err.reason);
    assert_true(P.MassLoad == 0.3);
}

/* TEXT of N bytes (NULs included) must fail on LINE with a NUL reason, the set untouched. */
static void expect_nul_refused(const char *text, size_t n, int line)
{
    RobotParameter P, before;
    ParseError err;
    char path[300];
    FILE *f;
    in_dir("nul.params", path, sizeof(path));
    f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
    robot_param_default(&P);
    before = P;
    assert_int_equal(robot_param_load(path, &P, &err), -1);
    assert_memory_equal(&before, &P, sizeof(P));
    assert_int_equal(err.code, PARSE_ERR_SYNTAX);
    assert_int_equal(err.line, line);
    assert_non_null(strstr(err.reason, "NUL byte"));
}

static void test_nul_byte(void **state)
{
    static const char last_line[] = "[masses]\nMassLoad = 0.3\0junk";
    (void)state;
    expect_nul_refused(last_line, sizeof(last_line) - 1, 2);
    expect_nul_refused("\0", 1, 1);
}

/* A FIFO (or a device) is refused by its kind at once; opening it used to block for ever.
 * The alarm turns a regression into a failure instead of a hang. */
static void test_fifo_refused(void **state)
{
    RobotParameter P;
    ParseError err;
    char path[300];
    (void)state;
    in_dir("fifo.params", path, sizeof(path));
    unlink(path);
    assert_int_equal(mkfifo(path, 0600), 0);
    alarm(10);
    assert_int_equal(robot_param_load(path, &P, &err), -1);
    alarm(0);
    unlink(path);
    assert_int_equal(err.code, PARSE_ERR_IO);
    assert_non_null(strstr(err.reason, "not a regular file (a FIFO)"));
    assert_int_equal(robot_param_load("/dev/null", &P, &err), -1);
    assert_non_null(strstr(err.reason, "not a regular file (a character device)"));
}

/* A set the validator rejects: the message carries the line the field was set on. */
static void test_invalid_set_names_line(void **state)
{
    (void)state;
    expect_load_error("[geometry]\n\nl3 = 0.4\n", 3, "geometry", "l3", PARSE_ERR_INVALID,
                      "home position");
    expect_load_error("[masses]\nMassLoad = -1\n", 2, "masses", "MassLoad", PARSE_ERR_VALUE,
                      "> 0");
}

static void test_invalid_inherited_field_has_no_line(void **state)
{
    RobotParameter P, before;
    ParseError err;
    char path[300];
    (void)state;
    in_dir("ok.params", path, sizeof(path));
    write_text(path, "[masses]\nMassLoad = 0.2\n");
    robot_param_default(&P);
    P.l3 = 0.4; /* invalid already, and the file does not set it */
    before = P;
    assert_int_equal(robot_param_load(path, &P, &err), -1);
    assert_memory_equal(&before, &P, sizeof(P));
    assert_int_equal(err.line, 0);
    assert_string_equal(err.section, "geometry");
    assert_string_equal(err.key, "l3");
    assert_int_equal(err.code, PARSE_ERR_INVALID);
}

static void test_unreadable_file(void **state)
{
    RobotParameter P, before;
    ParseError err;
    char path[300];
    (void)state;
    robot_param_default(&P);
    before = P;
    in_dir("missing.params", path, sizeof(path));
    assert_int_equal(robot_param_load(path, &P, &err), -1);
    assert_memory_equal(&before, &P, sizeof(P));
    assert_int_equal(err.line, 0);
    assert_non_null(strstr(err.reason, "cannot open"));
    assert_non_null(strstr(err.reason, path));
    /* A folder is no parameter file: refused by its kind before any read. */
    assert_int_equal(robot_param_load(dir, &P, &err), -1);
    assert_memory_equal(&before, &P, sizeof(P));
    assert_int_equal(err.code, PARSE_ERR_IO);
    assert_non_null(strstr(err.reason, "not a regular file (a directory)"));
}

/* --- failing saves ----------------------------------------------------------------- */

static void tmp_name(const char *path, char *buf, size_t n)
{
    snprintf(buf, n, "%s.tmp.%ld", path, (long)getpid());
}

static void test_save_to_unwritable_folder(void **state)
{
    RobotParameter P;
    ParseError err;
    char path[300], tmp[340];
    (void)state;
    robot_param_default(&P);
    /* A folder that does not exist. */
    in_dir("no/such/folder/x.params", path, sizeof(path));
    assert_int_equal(robot_param_save(path, &P, &err), -1);
    assert_non_null(strstr(err.reason, "cannot create"));
    assert_int_equal(entries_in_dir(), 0);
    /* /proc takes no new files, even for root (tests run as root here, so a chmod-ed
     * folder would not be unwritable). */
    assert_int_equal(robot_param_save("/proc/delta-test.params", &P, &err), -1);
    tmp_name("/proc/delta-test.params", tmp, sizeof(tmp));
    assert_int_equal(access(tmp, F_OK), -1);
    assert_int_equal(access("/proc/delta-test.params", F_OK), -1);
}

static const char *old_text = "[masses]\nMassLoad = 0.2\n"; /* a valid earlier save */

static void assert_old_file_intact(const char *path)
{
    char text[256];
    read_text(path, text, sizeof(text));
    assert_string_equal(text, old_text);
}

/* The temporary file cannot be created (no file descriptor left: the temporary's name is
 * unique now, so nothing can be put in its way): PATH keeps its text. */
static void test_failed_create_keeps_file(void **state)
{
    RobotParameter P;
    ParseError err;
    char path[300];
    struct rlimit old, none;
    int rc, lowest;
    (void)state;
    in_dir("keep.params", path, sizeof(path));
    write_text(path, old_text);
    robot_param_default(&P);
    lowest = dup(0); /* the next descriptor open() would give */
    assert_true(lowest >= 0);
    close(lowest);
    assert_int_equal(getrlimit(RLIMIT_NOFILE, &old), 0);
    none = old;
    none.rlim_cur = (rlim_t)lowest;
    assert_int_equal(setrlimit(RLIMIT_NOFILE, &none), 0);
    rc = robot_param_save(path, &P, &err);
    setrlimit(RLIMIT_NOFILE, &old);
    assert_int_equal(rc, -1);
    assert_non_null(strstr(err.reason, "cannot create"));
    assert_old_file_intact(path);
    assert_int_equal(entries_in_dir(), 1);
}

/* The disk fills mid-write (a file size limit of 64 bytes, SIGXFSZ ignored so write()
 * returns EFBIG): the save fails, the temporary file is removed, PATH is untouched. */
static void test_failed_write_keeps_file(void **state)
{
    RobotParameter P;
    ParseError err;
    char path[300];
    struct rlimit old, small;
    void (*old_handler)(int);
    int rc;
    (void)state;
    in_dir("keep.params", path, sizeof(path));
    write_text(path, old_text);
    robot_param_default(&P);
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    small = old;
    small.rlim_cur = 64;
    old_handler = signal(SIGXFSZ, SIG_IGN);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &small), 0);
    rc = robot_param_save(path, &P, &err);
    setrlimit(RLIMIT_FSIZE, &old);
    signal(SIGXFSZ, old_handler);
    assert_int_equal(rc, -1);
    assert_non_null(strstr(err.reason, "cannot write"));
    assert_old_file_intact(path);
    assert_int_equal(entries_in_dir(), 1);
}

/* PATH is a folder: refused by its kind before anything is written (a rename over it used
 * to be tried and fail); the folder stays and no temporary is left. */
static void test_failed_rename_removes_temp(void **state)
{
    RobotParameter P;
    ParseError err;
    char path[300];
    struct stat st;
    (void)state;
    in_dir("folder.params", path, sizeof(path));
    assert_int_equal(mkdir(path, 0700), 0);
    robot_param_default(&P);
    assert_int_equal(robot_param_save(path, &P, &err), -1);
    assert_int_equal(err.code, PARSE_ERR_IO);
    assert_non_null(strstr(err.reason, "not a regular file (a directory)"));
    assert_int_equal(stat(path, &st), 0);
    assert_true(S_ISDIR(st.st_mode));
    assert_int_equal(entries_in_dir(), 1);
}

/* A successful save replaces an existing file completely. */
static void test_save_replaces_file(void **state)
{
    RobotParameter P, loaded;
    ParseError err;
    char path[300];
    (void)state;
    in_dir("keep.params", path, sizeof(path));
    write_text(path, old_text);
    robot_param_default(&P);
    P.MassLoad = 0.3;
    assert_int_equal(robot_param_save(path, &P, &err), 0);
    memset(&loaded, 0, sizeof(loaded));
    assert_int_equal(robot_param_load(path, &loaded, &err), 0);
    assert_memory_equal(&P, &loaded, sizeof(P));
    assert_int_equal(entries_in_dir(), 1);
}

/* --- issue 10, item 5: how a save treats the file it replaces ------------------------ */

/* Two saves in a row over a file of mode 0600: the mode stays 0600 (it used to become
 * 0644, opening a private file to every user) and no temporary is left. */
static void test_save_keeps_mode(void **state)
{
    RobotParameter P, loaded;
    ParseError err;
    char path[300];
    struct stat st;
    (void)state;
    in_dir("private.params", path, sizeof(path));
    write_text(path, old_text);
    assert_int_equal(chmod(path, 0600), 0);
    robot_param_default(&P);
    assert_int_equal(robot_param_save(path, &P, &err), 0);
    P.MassLoad = 0.3;
    assert_int_equal(robot_param_save(path, &P, &err), 0);
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0600);
    assert_int_equal(robot_param_load(path, &loaded, &err), 0);
    assert_memory_equal(&P, &loaded, sizeof(P));
    assert_int_equal(entries_in_dir(), 1);
}

/* A symbolic link is written through: the link stays a link (it used to be replaced by a
 * regular file), the file it names gets the new set. */
static void test_save_through_symlink(void **state)
{
    RobotParameter P, loaded;
    ParseError err;
    char real[300], link[300];
    struct stat st;
    (void)state;
    in_dir("real.params", real, sizeof(real));
    in_dir("link.params", link, sizeof(link));
    write_text(real, old_text);
    assert_int_equal(symlink("real.params", link), 0); /* relative, as an installer makes it */
    robot_param_default(&P);
    P.MassLoad = 0.3;
    assert_int_equal(robot_param_save(link, &P, &err), 0);
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    memset(&loaded, 0, sizeof(loaded));
    assert_int_equal(robot_param_load(real, &loaded, &err), 0);
    assert_memory_equal(&P, &loaded, sizeof(P));
    assert_int_equal(entries_in_dir(), 2);
}

/* A PID that has ended: a child's, reaped. */
static long dead_pid(void)
{
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0)
        _exit(0);
    assert_int_equal(waitpid(pid, NULL, 0), pid);
    return (long)pid;
}

/* The temporaries of a killed save (its PID no longer alive; the naming of today and the one
 * before issue 10) are removed by the next save; a live saver's one is kept. */
static void test_stale_temporaries_removed(void **state)
{
    RobotParameter P;
    ParseError err;
    char path[300], stale[340], legacy[340], live[340];
    long pid = dead_pid();
    (void)state;
    in_dir("x.params", path, sizeof(path));
    write_text(path, old_text);
    snprintf(stale, sizeof(stale), "%s/.x.params.tmp.%ld.abc123", dir, pid);
    snprintf(legacy, sizeof(legacy), "%s.tmp.%ld", path, pid);
    snprintf(live, sizeof(live), "%s/.x.params.tmp.1.abc123", dir); /* init never ends */
    write_text(stale, "[masses]\n");
    write_text(legacy, "[masses]\n");
    write_text(live, "[masses]\n");
    robot_param_default(&P);
    assert_int_equal(robot_param_save(path, &P, &err), 0);
    assert_int_equal(access(stale, F_OK), -1);
    assert_int_equal(access(legacy, F_OK), -1);
    assert_int_equal(access(live, F_OK), 0);
    assert_int_equal(entries_in_dir(), 2);
}

/* A FIFO as the target: refused by its kind, without blocking (alarm: a regression fails
 * instead of hanging), the FIFO left a FIFO (it used to be replaced), no temporary left.
 * (A device is refused by the same check; not tried here: a regression run as root would
 * replace /dev/null. The folder case is test_failed_rename_removes_temp.) */
static void test_save_refuses_non_regular(void **state)
{
    RobotParameter P;
    ParseError err;
    char path[300];
    struct stat st;
    int rc;
    (void)state;
    in_dir("fifo.params", path, sizeof(path));
    assert_int_equal(mkfifo(path, 0600), 0);
    robot_param_default(&P);
    alarm(10);
    rc = robot_param_save(path, &P, &err);
    alarm(0);
    assert_int_equal(rc, -1);
    assert_int_equal(err.code, PARSE_ERR_IO);
    assert_non_null(strstr(err.reason, "not a regular file (a FIFO)"));
    assert_int_equal(lstat(path, &st), 0);
    assert_true(S_ISFIFO(st.st_mode));
    assert_int_equal(entries_in_dir(), 1);
}

#define T(f) cmocka_unit_test_setup_teardown(f, make_dir, remove_dir)

int main(void)
{
    const struct CMUnitTest tests[] = {
        T(test_table_covers_struct),
        T(test_round_trip_bit_exact),
        T(test_saved_file_lists_every_field_by_section),
        T(test_shipped_defaults_file),
        T(test_partial_file_keeps_other_fields),
        T(test_unknown_section),
        T(test_unknown_key),
        T(test_bad_number),
        T(test_duplicate_key),
        T(test_syntax_error_and_long_line),
        T(test_cr_line_ends),
        T(test_text_after_section_header),
        T(test_nul_byte),
        T(test_fifo_refused),
        T(test_invalid_set_names_line),
        T(test_invalid_inherited_field_has_no_line),
        T(test_unreadable_file),
        T(test_save_to_unwritable_folder),
        T(test_failed_create_keeps_file),
        T(test_failed_write_keeps_file),
        T(test_failed_rename_removes_temp),
        T(test_save_replaces_file),
        T(test_save_keeps_mode),
        T(test_save_through_symlink),
        T(test_stale_temporaries_removed),
        T(test_save_refuses_non_regular),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
