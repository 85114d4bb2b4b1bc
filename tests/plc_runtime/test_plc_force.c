/* test_plc_force.c -- forcing on the emulated timeline: a forced member and a forced variable
 * replace the producer's values for every consumer (two other task classes, a client read, the
 * I/O driver and the class reading the driver's input) from each consumer's first cycle after
 * the force, and the producer's values come back from the first cycle after the release; the
 * refusals (no [force], not allowed, unknown, wrong type, out of range, overlap) change
 * nothing; the list, the log lines with who asked, `plc vars`; a new runtime has no force. */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "plc_runtime/plc_client.h"
#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_iodriver.h"
#include "plc_runtime/plc_runtime.h"
#include "tests/plc_runtime/plc_test.h"

#define T 400000LL /* ns: class #1 and the bus cycle */
#define N 128      /* cycles recorded per class */

/* A drive-status-like STRUCT: a state, a bit word, a position. */
typedef struct Status {
    int32_t state;
    uint16_t word;
    double x;
} Status;
static const PlcMember STATUS_MEMBERS[] = {
    PLC_MEMBER(Status, state, &plc_type_dint, ""),
    PLC_MEMBER(Status, word, &plc_type_uint, ""),
    PLC_MEMBER(Status, x, &plc_type_lreal, "m"),
};
static const PlcType STATUS = PLC_STRUCT_TYPE(Status, STATUS_MEMBERS, PLC_COUNT(STATUS_MEMBERS));
static const PlcEnumValue MODES[] = {{"Off", 0}, {"Jog", 1}, {"Auto", 2}};
static const PlcType MODE = PLC_ENUM_TYPE("Mode", MODES, 3);
static const PlcType Q3 = PLC_ARRAY_TYPE(&plc_type_lreal, 3);
static const PlcType NAME8 = PLC_STRING_TYPE(8);

/* What each consumer saw of P.count and P.status, by its cycle number. */
typedef struct Seen { int32_t count, state; uint16_t word; } Seen;
static struct {
    int h_count, h_status, h_level, h_secret, h_cmd, h_io_status;
    Seen c2[N], c3[N];            /* classes #2 and #3, by cycle */
    Seen client[N];               /* a client read at each bus instant k (index k) */
    uint16_t drv_cmd[N];          /* io.cmd as the driver saw it, by bus instant k */
    uint16_t c1_io_word[N];       /* io.status.word as class #1 saw it, by cycle */
    int force_at, release_at;     /* bus instants (units of T), -1: none */
    int force_io;                 /* force the driver's output and input too */
    int h_ext, ext_at;            /* a client's variable: forced at ext_at, written 5 T on */
    double ext2[N], ext_client[N];
    int rc_state, rc_count, rc_release, rc_all, rc_cmd, rc_io;
    char why[PLC_ERR_MAX];
} W;

static int drive_init(PlcContext *ctx, void *user)
{
    (void)user;
    double level = 0.5;
    W.h_count = plc_pv_declare_typed(ctx, "P.count", &plc_type_dint, "", 0, NULL);
    W.h_status = plc_pv_declare_typed(ctx, "P.status", &STATUS, "", 0, NULL);
    W.h_level = plc_pv_declare_typed(ctx, "P.level", &plc_type_lreal, "m", PLC_PV_RETAIN, &level);
    W.h_secret = plc_pv_declare_typed(ctx, "P.secret", &plc_type_lreal, "", 0, NULL);
    int ok = plc_pv_declare_typed(ctx, "P.small", &plc_type_sint, "", 0, NULL) >= 0 &&
             plc_pv_declare_typed(ctx, "P.mode", &MODE, "", 0, NULL) >= 0 &&
             plc_pv_declare_typed(ctx, "P.q", &Q3, "rad", 0, NULL) >= 0 &&
             plc_pv_declare_typed(ctx, "P.name", &NAME8, "", 0, "drive") >= 0 &&
             plc_pv_declare_typed(ctx, "P.flag", &plc_type_bool, "", 0, NULL) >= 0;
    return ok && W.h_count >= 0 && W.h_status >= 0 && W.h_level >= 0 && W.h_secret >= 0 ? 0 : -1;
}

/* The producer: cycle n writes n into P.count and P.status.state, n + 1000 into the word. */
static void drive_cyclic(PlcContext *ctx, void *user)
{
    (void)user;
    int32_t n = (int32_t)plc_cycle_count(ctx);
    Status s = {n, (uint16_t)(n + 1000), 0.001 * n};
    plc_pv_set(ctx, W.h_count, &plc_type_dint, &n);
    plc_pv_set(ctx, W.h_status, &STATUS, &s);
    {
        uint16_t cmd = (uint16_t)n;
        plc_pv_set(ctx, W.h_cmd, &plc_type_uint, &cmd);
        const Status *in;
        if (plc_pv_view(ctx, W.h_io_status, &STATUS, (const void **)&in) == PLC_OK && n < N)
            W.c1_io_word[n] = in->word;
    }
}

static void watch(PlcContext *ctx, Seen *into)
{
    uint64_t m = plc_cycle_count(ctx);
    Status s;
    if (m >= N)
        return;
    plc_pv_get(ctx, W.h_count, &plc_type_dint, &into[m].count);
    plc_pv_get(ctx, W.h_status, &STATUS, &s);
    into[m].state = s.state;
    into[m].word = s.word;
}
static void watch2(PlcContext *ctx, void *user)
{
    (void)user;
    watch(ctx, W.c2);
    if (W.h_ext >= 0 && plc_cycle_count(ctx) < N)
        plc_pv_read(ctx, W.h_ext, &W.ext2[plc_cycle_count(ctx)]);
}
static void watch3(PlcContext *ctx, void *user) { (void)user; watch(ctx, W.c3); }

/* The I/O driver: an output io.cmd (class #1's) and an input io.status whose word is the bus
 * instant k. */
static int drv_init(PlcIoSetup *io, const char *const *options, void *user)
{
    (void)options;
    (void)user;
    W.h_cmd = plc_io_declare_output(io, "io.cmd", &plc_type_uint, "");
    W.h_io_status = plc_io_declare_input(io, "io.status", &STATUS, "");
    return W.h_cmd >= 0 && W.h_io_status >= 0 ? 0 : -1;
}

static void drv_cycle(PlcIoBus *bus, int64_t t_ns, void *user)
{
    (void)user;
    int k = (int)(t_ns / T);
    const uint16_t *cmd = plc_io_output(bus, W.h_cmd);
    Status *st = plc_io_input(bus, W.h_io_status);
    if (k < N)
        W.drv_cmd[k] = *cmd;
    st->word = (uint16_t)k;
}

/* The non-cyclic world at bus instant k: force, release, and a client read after them. */
static void between(PlcRuntime *rt, int64_t t, void *user)
{
    (void)user;
    int k = (int)(t / T);
    if (k == W.force_at) {
        int32_t count = 123456;
        W.rc_state = plc_client_force_text(rt, "P.status.state", "-77", "alice", W.why, sizeof W.why);
        W.rc_count = plc_client_force(rt, "P.count", &plc_type_dint, &count, "bob", NULL, 0);
        if (W.force_io) {
            W.rc_cmd = plc_client_force_text(rt, "io.cmd", "16#BEEF", "carol", NULL, 0);
            W.rc_io = plc_client_force_text(rt, "io.status.word", "4242", "carol", NULL, 0);
        }
    }
    if (k == W.release_at) {
        W.rc_release = plc_client_release(rt, "P.status.state", "dave");
        W.rc_all = plc_client_release_all(rt, "dave");
    }
    if (W.h_ext >= 0 && W.ext_at > 0) {
        if (k == W.ext_at)
            plc_client_force_text(rt, "ext.set", "9.5", "alice", NULL, 0);
        if (k == W.ext_at + 5)
            plc_client_write_lreal(rt, W.h_ext, 2.5); /* the producer writes on, unseen */
        if (k == W.ext_at + 10)
            plc_client_release(rt, "ext.set", "alice");
        if (k < N)
            plc_client_read_lreal(rt, W.h_ext, &W.ext_client[k]);
    }
    if (k < N) {
        Status s;
        plc_client_read(rt, W.h_count, &plc_type_dint, &W.client[k].count);
        plc_client_read(rt, W.h_status, &STATUS, &s);
        W.client[k].state = s.state;
        W.client[k].word = s.word;
    }
}

#define TABLE_CLASSES \
    "[system]\ncost_model = fixed\ncost = 10 us\n" \
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = Drive\n" \
    "[class 2]\ncycle = 0.8 ms\ntolerance = 0.8 ms\nprograms = Watch2\n" \
    "[class 3]\ncycle = 1.6 ms\ntolerance = 1.6 ms\nprograms = Watch3\n"
#define ALLOW "[force]\nallow = P.status, P.count, P.level, P.small, P.mode, P.q[1], P.name, " \
              "P.flag, io.*, ext.*\n"

static PlcConfig cfg;

/* The runtime with the driver: the emulator calls the non-cyclic world at its bus instants. */
static PlcRuntime *create(const char *force_section)
{
    static const PlcProgram progs[] = {{"Drive", drive_init, drive_cyclic, NULL, NULL},
                                       {"Watch2", NULL, watch2, NULL, NULL},
                                       {"Watch3", NULL, watch3, NULL, NULL}};
    static const PlcIoDriver drv = {"bus", drv_init, drv_cycle, NULL, NULL};
    char table[1024];
    snprintf(table, sizeof table, "%s%s[io]\ndriver = bus\n", TABLE_CLASSES, force_section);
    memset(&W, 0, sizeof W);
    W.force_at = W.release_at = -1;
    plc_registry_clear();
    plc_io_registry_clear();
    W.h_ext = -1;
    for (int i = 0; i < 3; i++)
        assert_int_equal(plc_register_program(&progs[i]), PLC_OK);
    assert_int_equal(plc_io_register_driver(&drv), PLC_OK);
    return plc_test_create(&cfg, table, 1, 0);
}

static PlcRuntime *start(const char *force_section)
{
    char err[PLC_ERR_MAX + 128];
    PlcRuntime *rt = create(force_section);
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    return rt;
}

static void finish(PlcRuntime *rt)
{
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    plc_registry_clear();
    plc_io_registry_clear();
}

static void run(PlcRuntime *rt, int instants)
{
    plc_runtime_set_between(rt, between, NULL);
    PlcRunLimits lim = {0, instants * T, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    assert_int_equal(plc_client_violations(rt), 0);
}

/* Class #c's cycle m is released at (m - 1) x its period; class #1 (higher priority) runs
 * first at a common instant and hands over at its end, so the consumer's latch at its start
 * sees class #1's cycle released at the same instant: cycle (m - 1) x ratio + 1. */
static int32_t producer_seen(int ratio, int m) { return (int32_t)((m - 1) * ratio + 1); }

static void check_consumer(const Seen *seen, int ratio, int force_at, int release_at)
{
    int first_forced = force_at / ratio + 1, first_released = release_at / ratio + 1;
    for (int m = 1; (m - 1) * ratio < 60; m++) {
        int32_t own = producer_seen(ratio, m);
        int forced = m >= first_forced && m < first_released;
        assert_int_equal(seen[m].state, forced ? -77 : own);
        assert_int_equal(seen[m].count, forced ? 123456 : own);
        assert_int_equal(seen[m].word, own + 1000); /* the member next to the forced one */
    }
}

static void test_consumers_see_the_force_the_cycle_after_and_the_producer_after_release(void **state)
{
    (void)state;
    PlcRuntime *rt = start(ALLOW);
    W.force_at = 20;
    W.release_at = 40;
    run(rt, 60);
    assert_int_equal(W.rc_state, PLC_OK);
    assert_int_equal(W.rc_count, PLC_OK);
    assert_int_equal(W.rc_release, PLC_OK);
    assert_int_equal(W.rc_all, 1); /* P.count was left */
    /* Class #2 (2 T): cycle 11 is the first released at or after 20 T, cycle 21 at 40 T. */
    check_consumer(W.c2, 2, 20, 40);
    assert_int_equal(W.c2[10].state, 19);
    assert_int_equal(W.c2[11].state, -77);
    assert_int_equal(W.c2[20].state, -77);
    assert_int_equal(W.c2[21].state, 41);
    /* Class #3 (4 T): cycles 6..10 forced. */
    check_consumer(W.c3, 4, 20, 40);
    assert_int_equal(W.c3[5].state, 17);
    assert_int_equal(W.c3[6].state, -77);
    assert_int_equal(W.c3[11].state, 41);
    /* A client read at bus instant k sees class #1's last hand-over, cycle k (released at
     * (k - 1) T), and the force from the instant it was set (the read follows the force). */
    for (int k = 1; k < 60; k++) {
        int forced = k >= 20 && k < 40;
        assert_int_equal(W.client[k].state, forced ? -77 : k);
        assert_int_equal(W.client[k].count, forced ? 123456 : k);
        assert_int_equal(W.client[k].word, k + 1000);
    }
    /* The producer's own value is untouched: what a force replaces is the hand-over. */
    int32_t own;
    assert_int_equal(plc_pv_get(&rt->ctx[0], W.h_count, &plc_type_dint, &own), PLC_OK);
    assert_int_equal(own, (int32_t)rt->ctx[0].cycle);
    finish(rt);
}

/* The I/O driver reads class #1's forced output; class #1 reads the driver's forced input. */
static void test_io_driver_and_its_input_are_consumers_too(void **state)
{
    (void)state;
    PlcRuntime *rt = start(ALLOW);
    W.force_io = 1;
    W.force_at = 10;
    W.release_at = 20;
    run(rt, 30);
    assert_int_equal(W.rc_cmd, PLC_OK);
    assert_int_equal(W.rc_io, PLC_OK);
    /* Bus instant k latches class #1's cycle k (released at (k - 1) T); class #1's cycle n
     * (released at (n - 1) T, after that instant's bus cycle) sees the word n - 1. */
    for (int k = 1; k < 30; k++)
        assert_int_equal(W.drv_cmd[k], k >= 10 && k < 20 ? 0xBEEF : k);
    for (int n = 2; n < 30; n++)
        assert_int_equal(W.c1_io_word[n], n - 1 >= 10 && n - 1 < 20 ? 4242 : n - 1);
    finish(rt);
}

/* A variable of the non-cyclic world: its transactions go on while it is forced (the client
 * reading it sees the force too), and its last written value is seen after the release. */
static void test_a_client_variable_forced(void **state)
{
    (void)state;
    char err[PLC_ERR_MAX + 128];
    PlcRuntime *rt = create(ALLOW);
    W.h_ext = plc_client_declare_lreal(rt, "ext.set", 1.5);
    assert_true(W.h_ext >= 0);
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    W.ext_at = 10;
    run(rt, 30);
    for (int m = 1; 2 * (m - 1) < 30; m++) {
        int t = 2 * (m - 1); /* class #2's cycle m starts at bus instant t */
        double expect = t < 10 ? 1.5 : t < 20 ? 9.5 : 2.5;
        assert_true(W.ext2[m] == expect);
    }
    for (int k = 0; k < 30; k++)
        assert_true(W.ext_client[k] == (k < 10 ? 1.5 : k < 20 ? 9.5 : 2.5));
    finish(rt);
}

/* Every refusal: its code, its reason, and nothing changed (no force, nothing published). */
static void refused(PlcRuntime *rt, int rc, const char *why, int expect_rc, const char *expect_why)
{
    if (rc != expect_rc || !strstr(why, expect_why))
        fail_msg("refusal %d '%s', expected %d with '%s'", rc, why, expect_rc, expect_why);
    PlcForceInfo in[2];
    assert_int_equal(plc_client_forced(rt, in, 2), 0);
    assert_int_equal(rt->pv.force_gen, 0);
}

static void test_refusals_change_nothing(void **state)
{
    (void)state;
    char why[PLC_ERR_MAX * 2];
    double nan_ = NAN, one = 1.0;
    int32_t dint = 5, bad_mode = 7;
    uint8_t bad_bool = 2;
    PlcRuntime *rt = plc_test_create(&cfg, TABLE_CLASSES ALLOW, 1, 1);
    refused(rt, plc_client_force_text(rt, "P.count", "1", "alice", why, sizeof why), why,
            PLC_ERR_STATE, "has not started");
    plc_runtime_destroy(rt);
    rt = start(ALLOW);
    refused(rt, plc_client_force_text(rt, "P.secret", "1", "alice", why, sizeof why), why,
            PLC_ERR_DENIED, "'P.secret' is not allowed to be forced by [force] allow (test.cfg:16)");
    refused(rt, plc_client_force_text(rt, "P.q[0]", "1", "alice", why, sizeof why), why,
            PLC_ERR_DENIED, "not allowed");
    refused(rt, plc_client_force_text(rt, "P.nothing", "1", "alice", why, sizeof why), why,
            PLC_ERR_NOT_FOUND, "no process variable or part 'P.nothing'");
    refused(rt, plc_client_force_text(rt, "P.status.speed", "1", "alice", why, sizeof why), why,
            PLC_ERR_NOT_FOUND, "'P.status.speed'");
    refused(rt, plc_client_force(rt, "P.level", &plc_type_dint, &dint, "alice", why, sizeof why),
            why, PLC_ERR_TYPE, "'P.level' is LREAL, not DINT");
    refused(rt, plc_client_force(rt, "P.level", &plc_type_lreal, &nan_, "alice", why, sizeof why),
            why, PLC_ERR_RANGE, "LREAL is not finite");
    refused(rt, plc_client_force_text(rt, "P.level", "inf", "alice", why, sizeof why), why,
            PLC_ERR_RANGE, "P.level: inf is not a finite LREAL");
    refused(rt, plc_client_force_text(rt, "P.level", "1.5 m", "alice", why, sizeof why), why,
            PLC_ERR_ARG, "'1.5 m' is not a number");
    refused(rt, plc_client_force_text(rt, "P.small", "128", "alice", why, sizeof why), why,
            PLC_ERR_RANGE, "128 is out of the range of SINT (-128..127)");
    refused(rt, plc_client_force_text(rt, "P.small", "-129", "alice", why, sizeof why), why,
            PLC_ERR_RANGE, "out of the range of SINT");
    refused(rt, plc_client_force_text(rt, "P.status.word", "65536", "alice", why, sizeof why), why,
            PLC_ERR_RANGE, "65536 is out of the range of UINT (0..65535)");
    refused(rt, plc_client_force_text(rt, "P.status.word", "-1", "alice", why, sizeof why), why,
            PLC_ERR_RANGE, "out of the range of UINT");
    refused(rt, plc_client_force_text(rt, "P.mode", "3", "alice", why, sizeof why), why,
            PLC_ERR_RANGE, "out of the range of the enumeration Mode");
    refused(rt, plc_client_force_text(rt, "P.mode", "Manual", "alice", why, sizeof why), why,
            PLC_ERR_ARG, "no value of the enumeration Mode");
    refused(rt, plc_client_force(rt, "P.mode", &MODE, &bad_mode, "alice", why, sizeof why), why,
            PLC_ERR_RANGE, "not a value of the enumeration");
    refused(rt, plc_client_force(rt, "P.flag", &plc_type_bool, &bad_bool, "alice", why, sizeof why),
            why, PLC_ERR_RANGE, "BOOL is 2, not 0 or 1");
    refused(rt, plc_client_force_text(rt, "P.name", "drive-one", "alice", why, sizeof why), why,
            PLC_ERR_RANGE, "longer than STRING[8]");
    refused(rt, plc_client_force_text(rt, "P.status", "1", "alice", why, sizeof why), why,
            PLC_ERR_TYPE, "Status has no text form");
    Status bad = {1, 2, INFINITY};
    refused(rt, plc_client_force(rt, "P.status", &STATUS, &bad, "alice", why, sizeof why), why,
            PLC_ERR_RANGE, "LREAL .x is not finite");
    refused(rt, plc_client_force_text(rt, "P.count", "1", "", why, sizeof why), why, PLC_ERR_ARG,
            "who asked must be named");
    refused(rt, plc_client_force_text(rt, "P.count", "1", "a\nb", why, sizeof why), why,
            PLC_ERR_ARG, "who asked");
    assert_int_equal(plc_client_release(rt, "P.count", "alice"), PLC_ERR_NOT_FOUND);
    assert_int_equal(plc_client_release_all(rt, "alice"), 0);
    /* An overlap: a member forced, then the whole STRUCT. */
    Status s = {1, 2, 0.5};
    assert_int_equal(plc_client_force_text(rt, "P.status.word", "16#8001", "alice", why, sizeof why),
                     PLC_OK);
    assert_int_equal(plc_client_force(rt, "P.status", &STATUS, &s, "bob", why, sizeof why),
                     PLC_ERR_STATE);
    assert_non_null(strstr(why, "'P.status' overlaps the force of 'P.status.word'"));
    PlcForceInfo in[4];
    assert_int_equal(plc_client_forced(rt, in, 4), 1);
    assert_string_equal(in[0].value, "32769");
    assert_int_equal(plc_client_force(rt, "P.level", &plc_type_lreal, &one, "bob", NULL, 0), PLC_OK);
    /* Releasing the STRUCT releases its forced member; the other force stays. */
    assert_int_equal(plc_client_force_text(rt, "P.status.state", "3", "alice", NULL, 0), PLC_OK);
    assert_int_equal(plc_client_release(rt, "P.status.x", "bob"), PLC_ERR_NOT_FOUND);
    assert_int_equal(plc_client_release(rt, "P.status", "bob"), PLC_OK);
    assert_int_equal(plc_client_forced(rt, in, 4), 1);
    assert_string_equal(in[0].path, "P.level");
    finish(rt);

    /* No [force] section: forcing is off, for every variable. */
    rt = start("");
    refused(rt, plc_client_force_text(rt, "P.count", "1", "alice", why, sizeof why), why,
            PLC_ERR_DENIED, "forcing is off: the task table test.cfg has no [force] section");
    assert_int_equal(plc_client_force_allowed(rt, "P.count"), 0);
    finish(rt);
}

static void test_list_log_and_vars(void **state)
{
    (void)state;
    char why[PLC_ERR_MAX], text[8192];
    PlcRuntime *rt = start(ALLOW);
    FILE *log = tmpfile();
    assert_non_null(log);
    rt->log_file = log;
    rt->elapsed_ns = 3 * T; /* the emulated clock between cycles */
    assert_int_equal(plc_client_force_text(rt, "P.status.state", "-77", "alice", why, sizeof why),
                     PLC_OK);
    assert_string_equal(why, "forced");
    rt->elapsed_ns = 5 * T;
    assert_int_equal(plc_client_force_text(rt, "P.mode", "Auto", "bob", NULL, 0), PLC_OK);
    FILE *vars = tmpfile();
    assert_non_null(vars);
    plc_runtime_print_vars(rt, vars);
    plc_test_read_log(vars, text, sizeof text);
    assert_non_null(strstr(text, "P.status "));
    assert_non_null(strstr(text, "FORCED:part\n"));   /* P.status: its state member */
    assert_non_null(strstr(text, "FORCED\n"));        /* P.mode, whole */
    assert_non_null(strstr(text, "RETAIN,force\n"));  /* P.level: may be forced */
    assert_non_null(strstr(text, "force:part\n"));    /* P.q: its element [1] may be */
    assert_non_null(strstr(text, "force allowed by test.cfg:16: P.status, P.count,"));
    assert_non_null(strstr(text, "forced: P.status.state := -77 (DINT) by alice since [     0.001200 s]\n"));
    assert_non_null(strstr(text, "forced: P.mode := Auto (Mode) by bob since [     0.002000 s]\n"));
    const char *secret = strstr(text, "P.secret");
    assert_non_null(secret);
    assert_non_null(strstr(secret, " -\n")); /* no flag: not allowed */
    assert_int_equal(plc_client_force_text(rt, "P.q[1]", "0.25", "bob", NULL, 0), PLC_OK);
    assert_int_equal(plc_client_force_text(rt, "P.status.state", "12", "carol", NULL, 0), PLC_OK);
    assert_int_equal(plc_client_force_text(rt, "P.secret", "1", "eve", NULL, 0), PLC_ERR_DENIED);
    PlcForceInfo in[PLC_FORCE_MAX];
    assert_int_equal(plc_client_forced(rt, in, PLC_FORCE_MAX), 3);
    assert_int_equal(plc_client_forced(rt, in, 1), 1);
    assert_int_equal(plc_client_forced(rt, in, PLC_FORCE_MAX), 3);
    assert_string_equal(in[0].path, "P.status.state");
    assert_string_equal(in[0].value, "12");       /* forced again: the new value, who, when */
    assert_string_equal(in[0].who, "carol");
    assert_string_equal(in[0].type_name, "DINT");
    assert_int_equal(in[0].since_ns, 5 * T);
    assert_string_equal(in[1].path, "P.mode");
    assert_string_equal(in[1].value, "Auto");
    assert_string_equal(in[2].path, "P.q[1]");
    assert_string_equal(in[2].value, "0.25");
    assert_int_equal(plc_client_force_allowed(rt, "P.status.x"), 1); /* P.status allows parts */
    assert_int_equal(plc_client_force_allowed(rt, "P.q"), 0);        /* a part, not the whole */


    rt->elapsed_ns = 7 * T;
    assert_int_equal(plc_client_release(rt, "P.mode", "dave"), PLC_OK);
    assert_int_equal(plc_client_release(rt, "P.mode", "dave"), PLC_ERR_NOT_FOUND);
    assert_int_equal(plc_client_release_all(rt, "dave"), 2);
    assert_int_equal(plc_client_forced(rt, in, PLC_FORCE_MAX), 0);
    plc_test_read_log(log, text, sizeof text);
    rt->log_file = NULL;
    assert_non_null(strstr(text, "[     0.001200 s] FORCE P.status.state := -77 (DINT) by alice\n"));
    assert_non_null(strstr(text, "FORCE P.status.state := 12 (was -77) by carol\n"));
    assert_non_null(strstr(text, "FORCE P.mode := Auto (Mode) by bob\n"));
    assert_non_null(strstr(text, "FORCE REFUSED P.secret by eve: 'P.secret' is not allowed"));
    assert_non_null(strstr(text, "[     0.002800 s] FORCE RELEASED P.mode (was Auto, forced by bob) "
                                 "by dave\n"));
    assert_non_null(strstr(text, "FORCE RELEASE REFUSED P.mode by dave: not forced\n"));
    assert_non_null(strstr(text, "FORCE RELEASED P.status.state (was 12, forced by carol) by dave\n"));
    assert_non_null(strstr(text, "FORCE RELEASED P.q[1] (was 0.25, forced by bob) by dave\n"));
    finish(rt);
}

/* Forces are not RETAIN: a restart (a new runtime from the same table) has none. */
static void test_a_new_runtime_starts_with_no_force(void **state)
{
    (void)state;
    PlcRuntime *rt = start(ALLOW);
    assert_int_equal(plc_client_force_text(rt, "P.count", "99", "alice", NULL, 0), PLC_OK);
    run(rt, 4);
    assert_int_equal(W.c2[2].count, 99);
    finish(rt);
    rt = start(ALLOW);
    PlcForceInfo in[1];
    assert_int_equal(plc_client_forced(rt, in, 1), 0);
    run(rt, 4);
    assert_int_equal(W.c2[2].count, producer_seen(2, 2));
    finish(rt);
}

static void test_values_from_text(void **state)
{
    (void)state;
    char why[PLC_ERR_MAX];
    uint8_t u8;
    int8_t i8;
    uint64_t u64;
    int64_t i64;
    float f;
    assert_int_equal(plc_value_parse(&plc_type_usint, "16#FF", &u8, why, sizeof why), PLC_OK);
    assert_int_equal(u8, 255);
    assert_int_equal(plc_value_parse(&plc_type_usint, "16#100", &u8, why, sizeof why), PLC_ERR_RANGE);
    assert_int_equal(plc_value_parse(&plc_type_usint, "2#101", &u8, why, sizeof why), PLC_OK);
    assert_int_equal(u8, 5);
    assert_int_equal(plc_value_parse(&plc_type_sint, "-128", &i8, why, sizeof why), PLC_OK);
    assert_int_equal(i8, -128);
    assert_int_equal(plc_value_parse(&plc_type_sint, "+127", &i8, why, sizeof why), PLC_OK);
    assert_int_equal(i8, 127);
    assert_int_equal(plc_value_parse(&plc_type_sint, "- 1", &i8, why, sizeof why), PLC_ERR_ARG);
    assert_int_equal(plc_value_parse(&plc_type_ulint, "18446744073709551615", &u64, why, sizeof why),
                     PLC_OK);
    assert_true(u64 == UINT64_MAX);
    assert_int_equal(plc_value_parse(&plc_type_ulint, "18446744073709551616", &u64, why, sizeof why),
                     PLC_ERR_RANGE);
    assert_int_equal(plc_value_parse(&plc_type_lint, "-9223372036854775808", &i64, why, sizeof why),
                     PLC_OK);
    assert_true(i64 == INT64_MIN);
    assert_int_equal(plc_value_parse(&plc_type_lint, "9223372036854775808", &i64, why, sizeof why),
                     PLC_ERR_RANGE);
    /* FLT_MAX is about 3.4e38: 1e39 has no REAL. */
    assert_int_equal(plc_value_parse(&plc_type_real, "1e39", &f, why, sizeof why), PLC_ERR_RANGE);
    assert_int_equal(plc_value_parse(&plc_type_real, "nan", &f, why, sizeof why), PLC_ERR_RANGE);
    assert_int_equal(plc_value_parse(&plc_type_bool, "true", &u8, why, sizeof why), PLC_OK);
    assert_int_equal(u8, 1);
    assert_int_equal(plc_value_parse(&plc_type_bool, "yes", &u8, why, sizeof why), PLC_ERR_ARG);
    Status s = {-3, 7, 0.1};
    char text[PLC_VALUE_TEXT_MAX];
    assert_string_equal(plc_value_format(&STATUS, &s, text, sizeof text),
                        "(state := -3, word := 7, x := 0.1)");
    double q[3] = {1, 2.5, -0.125};
    assert_string_equal(plc_value_format(&Q3, q, text, sizeof text), "[1, 2.5, -0.125]");
    assert_string_equal(plc_value_format(&Q3, q, text, 8), "[1, ...");
}

/* The hand-over of the forces between threads: a writer publishes states as fast as it can
 * (a part of 512 LREAL forced to v, all equal, or released), a reader on the other CPU applies
 * them over its own value (-1) as a class does at its latch. A torn state would show two
 * different numbers in the part. */
#define HANDOFF_STATES 100000
#define HANDOFF_WORDS (PLC_FORCE_BYTES / 8) /* the largest state: a copy takes longest */
static PlcPvTable handoff;
static volatile int handoff_done;
static volatile long handoff_taken;   /* states the reader took, for the writer to see */
static long handoff_published;

/* At least HANDOFF_STATES states as fast as it can, then on with a pause of 20 us after
 * each until the reader has taken 1000 of them (a loaded machine may run the writer alone for
 * a while, or overtake every copy of the reader's), at most 100 times as many. */
static void *handoff_writer(void *arg)
{
    static PlcForceSet s;
    (void)arg;
    long v;
    for (v = 1; v <= 100L * HANDOFF_STATES; v++) {
        s.n = v % 3 == 0 ? 0 : 1; /* every third state releases */
        s.offset[0] = 64;
        s.size[0] = HANDOFF_WORDS * sizeof(double);
        s.owner[0] = 0;
        s.at[0] = 0;
        s.used = s.size[0];
        for (int i = 0; i < HANDOFF_WORDS; i++) {
            double x = (double)v;
            memcpy(s.value + 8 * i, &x, 8);
        }
        plc_pv_force_publish(&handoff, &s);
        if (v >= HANDOFF_STATES && __atomic_load_n(&handoff_taken, __ATOMIC_RELAXED) >= 1000)
            break;
        if (v >= HANDOFF_STATES) {
            struct timespec pause = {0, 20000};
            nanosleep(&pause, NULL);
        }
    }
    handoff_published = v > 100L * HANDOFF_STATES ? v - 1 : v;
    __atomic_store_n(&handoff_done, 1, __ATOMIC_RELEASE);
    return NULL;
}

static void test_handoff_between_threads_is_never_torn(void **state)
{
    (void)state;
    static PlcArena image, scratch;
    static PlcForceSet local;
    pthread_t w;
    long torn = 0, taken = 0;
    uint64_t last = 0;
    assert_int_equal(pthread_create(&w, NULL, handoff_writer, NULL), 0);
    while (!__atomic_load_n(&handoff_done, __ATOMIC_ACQUIRE)) {
        double x[HANDOFF_WORDS];
        for (int i = 0; i < HANDOFF_WORDS; i++)
            x[i] = -1.0;
        memcpy(image.b + 64, x, sizeof x);
        plc_pv_force_apply(&handoff, &local, 1, &image, &scratch);
        memcpy(x, image.b + 64, sizeof x);
        for (int i = 1; i < HANDOFF_WORDS; i++)
            torn += x[i] != x[0];
        if (local.n == 0)
            torn += x[0] != -1.0;
        taken += local.gen != last;
        last = local.gen;
        __atomic_store_n(&handoff_taken, taken, __ATOMIC_RELAXED);
    }
    pthread_join(w, NULL);
    plc_pv_force_apply(&handoff, &local, 1, &image, &scratch);
    assert_int_equal(torn, 0);
    assert_true(local.gen == (uint64_t)handoff_published); /* the last, once the writer stops */
    assert_true(taken >= 1000);                            /* the reader overlapped the writer */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_consumers_see_the_force_the_cycle_after_and_the_producer_after_release),
        cmocka_unit_test(test_io_driver_and_its_input_are_consumers_too),
        cmocka_unit_test(test_a_client_variable_forced),
        cmocka_unit_test(test_refusals_change_nothing),
        cmocka_unit_test(test_list_log_and_vars),
        cmocka_unit_test(test_a_new_runtime_starts_with_no_force),
        cmocka_unit_test(test_values_from_text),
        cmocka_unit_test(test_handoff_between_threads_is_never_torn),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
