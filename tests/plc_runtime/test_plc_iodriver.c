/* test_plc_iodriver.c -- the I/O (fieldbus) driver interface with an echo driver that counts
 * its bus cycles: inputs latched at the class-#1 start, outputs taken at its end, one bus
 * cycle per class-#1 cycle at k x T to the ns, byte-identical runs, no PLC cost on the
 * emulated timeline, a slow driver in real time that never holds class #1 up, and refusals. */
#define _GNU_SOURCE /* flock (plc_rt_lock.h), open_memstream */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "plc_runtime/plc_clock.h"
#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_iodriver.h"
#include "plc_runtime/plc_rt.h"
#include "plc_runtime/plc_runtime.h"
#include "plc_runtime/plc_trace.h"
#include "tests/plc_runtime/plc_rt_lock.h"
#include "tests/plc_runtime/plc_test.h"

#define US 1000LL
#define T_BUS (400 * US)   /* the bus cycle = class #1's, as in Figure 8.1 */
#define MAXC 4096

/* --- the echo driver: input echo.in = {bus cycles so far, t_ns of this one, the output it
 * took}; output echo.out (LREAL, class #1's) --- */
typedef struct EchoIn { int64_t count; int64_t t_ns; double echo; } EchoIn;
static const PlcMember ECHO_IN_MEMBERS[] = {
    PLC_MEMBER(EchoIn, count, &plc_type_lint, ""),
    PLC_MEMBER(EchoIn, t_ns, &plc_type_lint, "ns"),
    PLC_MEMBER(EchoIn, echo, &plc_type_lreal, ""),
};
static const PlcType ECHO_IN_TYPE = PLC_STRUCT_TYPE(EchoIn, ECHO_IN_MEMBERS, 3);

typedef struct Echo {
    int h_in, h_out;
    int64_t count;
    int64_t burn_ns;           /* host time burnt per bus cycle (a slow driver) */
    int exited;
    PlcIoSetup *kept;          /* for the declare-after-start refusal */
    int64_t t_seen[MAXC];      /* t_ns of each bus cycle */
    double out_seen[MAXC];     /* the output it took */
} Echo;
static Echo echo;

static int echo_init(PlcIoSetup *io, const char *const *options, void *user)
{
    Echo *e = user;
    for (int i = 0; options[i]; i++) {
        const char *v = plc_io_option(options, "burn_us");
        if (strncmp(options[i], "burn_us=", 8) != 0) {
            plc_io_fail(io, "unknown option '%s' (burn_us)", options[i]);
            return -1;
        }
        char *end;
        double us = strtod(v, &end);
        if (end == v || *end || !(us >= 0)) {
            plc_io_fail(io, "burn_us: '%s' is not a number >= 0", v);
            return -1;
        }
        e->burn_ns = (int64_t)(us * 1000);
    }
    e->kept = io;
    e->h_in = plc_io_declare_input(io, "echo.in", &ECHO_IN_TYPE, NULL);
    e->h_out = plc_io_declare_output(io, "echo.out", &plc_type_lreal, "rad");
    return e->h_in >= 0 && e->h_out >= 0 ? 0 : -1;
}

static void echo_cycle(PlcIoBus *bus, int64_t t_ns, void *user)
{
    Echo *e = user;
    const double *out = plc_io_output(bus, e->h_out);
    EchoIn *in = plc_io_input(bus, e->h_in);
    if (e->count < MAXC) {
        e->t_seen[e->count] = t_ns;
        e->out_seen[e->count] = *out;
    }
    e->count++;
    in->count = e->count;
    in->t_ns = t_ns;
    in->echo = *out;
    plc_burn_cpu_ns(e->burn_ns);
}

static void echo_exit(void *user) { ((Echo *)user)->exited++; }

/* --- class-#1 program: records what it latched, writes the output twice (only the last
 * value of a cycle may reach the driver) --- */
typedef struct Seen { EchoIn in; int64_t start, now; } Seen;
static Seen seen[MAXC];
static int nseen, h_in, h_out, prog_inits;
static int other_rc_out, other_rc_in;

static int p1_init(PlcContext *ctx, void *u)
{
    (void)u;
    prog_inits++;
    h_in = plc_pv_find(ctx, "echo.in");   /* < 0 in a run without the driver */
    h_out = plc_pv_find(ctx, "echo.out");
    return 0;
}

static void p1_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    const EchoIn *in;
    double *out;
    if (h_in < 0)
        return; /* the run without [io] */
    assert_int_equal(plc_pv_view(ctx, h_in, &ECHO_IN_TYPE, (const void **)&in), PLC_OK);
    assert_int_equal(plc_pv_edit(ctx, h_out, &plc_type_lreal, (void **)&out), PLC_OK);
    if (nseen < MAXC)
        seen[nseen++] = (Seen){*in, plc_cycle_start_ns(ctx),
                               plc_is_emulated(ctx) ? 0 : plc_mono_ns() - ctx->rt->epoch_ns};
    *out = -1.0; /* overwritten below: the driver must never see it */
    *out = (double)plc_cycle_count(ctx);
}

/* a class-#2 program: may read the I/O, may not write the output; nor may class #1 write an
 * input */
static int p2_init(PlcContext *ctx, void *u) { (void)u; (void)ctx; return 0; }
static void p2_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    void *p;
    other_rc_out = plc_pv_edit(ctx, plc_pv_find(ctx, "echo.out"), &plc_type_lreal, &p);
}
static void p1w_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    void *p;
    other_rc_in = plc_pv_edit(ctx, plc_pv_find(ctx, "echo.in"), &ECHO_IN_TYPE, &p);
}

static int setup(void **state)
{
    (void)state;
    plc_registry_clear();
    plc_io_registry_clear();
    memset(&echo, 0, sizeof echo);
    nseen = prog_inits = 0;
    other_rc_out = other_rc_in = 0;
    PlcIoDriver d = {"echo", echo_init, echo_cycle, echo_exit, &echo};
    assert_int_equal(plc_io_register_driver(&d), PLC_OK);
    PlcProgram progs[] = {{"P1", p1_init, p1_cyclic, NULL, NULL},
                          {"P2", p2_init, p2_cyclic, NULL, NULL},
                          {"P1w", NULL, p1w_cyclic, NULL, NULL}};
    for (size_t i = 0; i < sizeof progs / sizeof progs[0]; i++)
        assert_int_equal(plc_register_program(&progs[i]), PLC_OK);
    return 0;
}

#define SYSTEM "[system]\ntick = 400 us\ncost_model = fixed\ncost = 100 us\nreaction = log\n"
#define CLASS1 "[class 1]\ncycle = 400 us\ntolerance = 400 us\nprograms = P1\n"
#define CLASS1_P1W "[class 1]\ncycle = 400 us\ntolerance = 400 us\nprograms = P1, P1w\n"
#define CLASS2 "[class 2]\ncycle = 1.2 ms\ntolerance = 1.2 ms\nprograms = P2\n"
#define IO "[io]\ndriver = echo\n"

static PlcConfig cfg;

static PlcRuntime *run_emulated(const char *text, uint64_t cycles)
{
    PlcRuntime *rt = plc_test_start(&cfg, text, 1, 0);
    PlcRunLimits lim = {cycles, 0, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    return rt;
}

/* Class-#1 cycle k (1-based, released at (k-1)T) latches the bus cycle that ran at its own
 * release: the k-th, t = (k-1)T, which took the output of cycle k-1 (handed over at the end
 * of k-1, 100 us after its start). Exact: integers and small integers in doubles. */
static void test_latch_and_hand_over(void **state)
{
    (void)state;
    const uint64_t n = 1000;
    PlcRuntime *rt = run_emulated(SYSTEM CLASS1 IO, n);
    assert_int_equal(nseen, (int)n);
    assert_int_equal(echo.count, (int64_t)n); /* one bus cycle per class-#1 cycle */
    assert_int_equal(rt->io->cycles, n);
    for (int k = 1; k <= (int)n; k++) {
        const Seen *s = &seen[k - 1];
        assert_int_equal(s->start, (int64_t)(k - 1) * T_BUS);
        assert_int_equal(s->in.count, k);
        assert_int_equal(s->in.t_ns, (int64_t)(k - 1) * T_BUS); /* to the ns */
        assert_true(s->in.echo == (double)(k - 1));          /* 0: the initial value */
        assert_int_equal(echo.t_seen[k - 1], (int64_t)(k - 1) * T_BUS);
        assert_true(echo.out_seen[k - 1] != -1.0);           /* only a cycle's last value */
    }
    plc_runtime_exit(rt);
    assert_int_equal(echo.exited, 1);
    plc_runtime_destroy(rt);
}

/* Class #1 costs 500 us > T (tolerance 400 us: no violation). The bus keeps its own period:
 * at 400 us cycle 1 still runs, so the driver takes the initial output, not cycle 1's; cycle
 * 2 starts at 500 us and latches the bus cycle of 400 us. */
static void test_outputs_taken_at_end(void **state)
{
    (void)state;
    PlcRuntime *rt = run_emulated("[system]\ntick = 400 us\ncost_model = fixed\ncost = 500 us\n"
                                  "reaction = log\n" CLASS1 IO, 3);
    assert_int_equal(nseen, 3);
    assert_int_equal(seen[1].in.count, 2);
    assert_int_equal(seen[1].in.t_ns, 400 * US);
    assert_true(seen[1].in.echo == 0.0);     /* cycle 1 had not ended at 400 us */
    assert_true(echo.out_seen[2] == 1.0);    /* at 800 us: cycle 1 ended at 500 us */
    assert_int_equal(rt->prof[0].run.max_ns, 500 * US);
    plc_runtime_destroy(rt);
}

/* The driver is the outside world: with it (even one burning host time) the class-#1 profile
 * is the one without it, to the ns. */
static void test_zero_cost(void **state)
{
    (void)state;
    PlcRuntime *a = run_emulated(SYSTEM CLASS1 CLASS2, 600);
    PlcRuntime *b = run_emulated(SYSTEM CLASS1 CLASS2 IO "burn_us = 50\n", 600);
    for (int c = 0; c < 2; c++) {
        assert_int_equal(a->prof[c].cycles, b->prof[c].cycles);
        assert_int_equal(a->prof[c].busy_ns, b->prof[c].busy_ns);
        assert_int_equal(a->prof[c].response.max_ns, b->prof[c].response.max_ns);
        assert_int_equal(a->prof[c].latency.max_ns, b->prof[c].latency.max_ns);
    }
    assert_int_equal(a->prof[0].latency.max_ns, 0); /* class #1 starts at its release */
    assert_int_equal(a->elapsed_ns, b->elapsed_ns);
    assert_int_equal(b->io->cycles, 600);
    plc_runtime_destroy(a);
    plc_runtime_destroy(b);
}

/* Two emulated runs with the driver: the trace and the JSON profile byte-identical. */
static char *run_to_files(const char *dir, int i, size_t *len)
{
    char tpath[256], ppath[256], err[256];
    snprintf(tpath, sizeof tpath, "%s/trace%d.json", dir, i);
    snprintf(ppath, sizeof ppath, "%s/profile%d.json", dir, i);
    setup(NULL);
    PlcRuntime *rt = plc_test_start(&cfg, SYSTEM CLASS1 CLASS2 IO, 1, 0);
    PlcTrace tr;
    assert_int_equal(plc_trace_open(&tr, tpath, &cfg, "emulated x20cp1486", 0, err, sizeof err), 0);
    PlcRunLimits lim = {200, 0, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, &tr), 0);
    assert_int_equal(plc_trace_close(&tr, err, sizeof err), 0);
    assert_int_equal(plc_profile_write_json(ppath, rt), 0);
    plc_runtime_destroy(rt);
    char *buf = NULL;
    FILE *m = open_memstream(&buf, len);
    const char *paths[] = {tpath, ppath};
    for (int k = 0; k < 2; k++) {
        FILE *f = fopen(paths[k], "r");
        assert_non_null(f);
        for (int c; (c = fgetc(f)) != EOF;)
            fputc(c, m);
        fclose(f);
    }
    fwrite(seen, sizeof seen[0], (size_t)nseen, m); /* and what the program latched */
    fclose(m);
    return buf;
}

static void test_deterministic(void **state)
{
    (void)state;
    char dir[] = "/tmp/test_plc_iodriver.XXXXXX";
    assert_non_null(mkdtemp(dir));
    size_t n1, n2;
    char *a = run_to_files(dir, 1, &n1), *b = run_to_files(dir, 2, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(a, b, n1);
    assert_non_null(strstr(a, "\"io\":{\"driver\":\"echo\",\"bus_cycles\":200"));
    free(a);
    free(b);
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

/* Real time: the driver burns 1 ms per bus cycle (2.5 bus cycles). Class #1 still runs its
 * N cycles on the other CPU (it never waits), while the driver runs fewer and skips slots,
 * counted. The class-#1 input counter never goes back (each latch is one consistent
 * generation). Wall-clock figures are printed, not asserted. */
static void test_realtime_slow_driver(void **state)
{
    (void)state;
    const uint64_t n = 500;
    PlcRuntime *rt = plc_test_start(&cfg, "[system]\ntick = 400 us\nreaction = log\n"
                                    "cpu = 1\nnonrt_cpu = 0\n" CLASS1 IO "burn_us = 1000\n", 0, 0);
    PlcRunLimits lim = {n, 0, NULL};
    PlcRtReport rep;
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    const PlcIoBus *b = rt->io;
    print_message("real time (%s): class #1 %llu cycles, %llu violations, latency max %.1f us; "
                  "driver %llu bus cycles, %llu late, %llu slots skipped, cycle max %.1f us\n",
                  rep.realtime ? "SCHED_FIFO" : "ordinary threads",
                  (unsigned long long)rt->prof[0].cycles, (unsigned long long)rt->prof[0].violations,
                  rt->prof[0].latency.max_ns / 1e3, (unsigned long long)b->cycles,
                  (unsigned long long)b->late, (unsigned long long)b->skipped, b->run.max_ns / 1e3);
    assert_int_equal(rt->prof[0].cycles, n);
    assert_int_equal(nseen, (int)n);
    /* A driver of 1 ms gets at most one bus cycle per 2 slots, +1 for the last one running
     * while the class stops. */
    assert_true(b->cycles <= n / 2 + 2);
    assert_true(b->skipped >= n / 2 - 2);
    for (int k = 1; k < nseen; k++)
        assert_true(seen[k].in.count >= seen[k - 1].in.count);
    assert_true(seen[nseen - 1].in.count >= 1);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
}

/* Real time with a fast driver: class #1 cycle k latches the bus cycle of its own release
 * (t = (k-1)T), or an older one when the driver was late or skipped (counted); a newer one
 * only when class #1 itself started late, and never one whose slot (t - T/2) had not begun
 * when class #1 latched. */
static void test_realtime_keeps_up(void **state)
{
    (void)state;
    const uint64_t n = 1000;
    PlcRuntime *rt = plc_test_start(&cfg, "[system]\ntick = 400 us\nreaction = log\n"
                                    "cpu = 1\nnonrt_cpu = 0\n" CLASS1 IO, 0, 0);
    PlcRunLimits lim = {n, 0, NULL};
    PlcRtReport rep;
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    const PlcIoBus *b = rt->io;
    uint64_t behind = 0;
    for (int k = 1; k <= nseen; k++) {
        assert_true(seen[k - 1].in.t_ns - T_BUS / 2 <= seen[k - 1].now); /* never ahead */
        behind += seen[k - 1].in.t_ns < (int64_t)(k - 1) * T_BUS;
    }
    print_message("real time (%s): class #1 %llu cycles, %llu violations; driver %llu bus "
                  "cycles, %llu late, %llu skipped, cycle max %.1f us; class #1 latched an older "
                  "generation in %llu cycles\n", rep.realtime ? "SCHED_FIFO" : "ordinary threads",
                  (unsigned long long)rt->prof[0].cycles, (unsigned long long)rt->prof[0].violations,
                  (unsigned long long)b->cycles, (unsigned long long)b->late,
                  (unsigned long long)b->skipped, b->run.max_ns / 1e3, (unsigned long long)behind);
    assert_int_equal(rt->prof[0].cycles, n);
    assert_true(b->cycles + b->skipped >= n);        /* every slot ran or was counted */
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
}

/* --- refusals -------------------------------------------------------------------------- */

static void test_unknown_driver(void **state)
{
    (void)state;
    char err[512];
    ParseError perr;
    assert_int_equal(plc_config_parse_string(&cfg, SYSTEM CLASS1 "[io]\ndriver = nosuch\n", "t.cfg",
                                             &perr), 0);
    assert_null(plc_runtime_create(&cfg, 1, err, sizeof err));
    assert_non_null(strstr(err, "unknown I/O driver 'nosuch'"));
    assert_non_null(strstr(err, "registered: echo"));
}

static void test_bad_option(void **state)
{
    (void)state;
    char err[512];
    PlcRuntime *rt = plc_test_create(&cfg, SYSTEM CLASS1 IO "speed = 3\n", 1, 0);
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), -1);
    assert_non_null(strstr(err, "I/O driver 'echo' refused to start"));
    assert_non_null(strstr(err, "unknown option 'speed=3'"));
    assert_int_equal(prog_inits, 0);   /* nothing started */
    assert_int_equal(rt->pv.count, 0);
    plc_runtime_destroy(rt);
    rt = plc_test_create(&cfg, SYSTEM CLASS1 IO "burn_us = fast\n", 1, 0);
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), -1);
    assert_non_null(strstr(err, "burn_us: 'fast' is not a number"));
    plc_runtime_destroy(rt);
}

static void test_declare_after_start(void **state)
{
    (void)state;
    PlcRuntime *rt = plc_test_start(&cfg, SYSTEM CLASS1 IO, 1, 0);
    assert_int_equal(plc_io_declare_input(echo.kept, "late", &plc_type_lreal, NULL), PLC_ERR_STATE);
    assert_int_equal(plc_io_declare_output(echo.kept, "late", &plc_type_lreal, NULL), PLC_ERR_STATE);
    assert_int_equal(plc_pv_table_find(&rt->pv, "late"), PLC_ERR_NOT_FOUND);
    /* and the bus answers only for its own inputs / outputs */
    assert_null(plc_io_input(rt->io, echo.h_out));
    assert_null(plc_io_output(rt->io, echo.h_in));
    assert_null(plc_io_input(rt->io, 999));
    plc_runtime_destroy(rt);
}

/* The output is class #1's: class #2 may not write it; class #1 may not write an input. */
static void test_owner(void **state)
{
    (void)state;
    PlcRuntime *rt = run_emulated(SYSTEM CLASS1_P1W CLASS2 IO, 6);
    assert_int_equal(other_rc_out, PLC_ERR_OWNER);
    assert_int_equal(other_rc_in, PLC_ERR_OWNER);
    PlcPvInfo in;
    assert_int_equal(plc_pv_fill_info(&rt->pv, echo.h_in, &in), PLC_OK);
    assert_int_equal(in.owner_class, PLC_OWNER_IODRIVER);
    assert_int_equal(plc_pv_fill_info(&rt->pv, echo.h_out, &in), PLC_OK);
    assert_int_equal(in.owner_class, 1);
    /* plc vars names the driver as the owner of its inputs and the taker of its outputs */
    char *buf = NULL;
    size_t len;
    FILE *m = open_memstream(&buf, &len);
    plc_runtime_print_vars(rt, m);
    fclose(m);
    assert_non_null(strstr(buf, "io:echo"));
    assert_non_null(strstr(buf, "io-out:echo"));
    free(buf);
    plc_runtime_destroy(rt);
}

static void test_registry(void **state)
{
    (void)state;
    PlcIoDriver d = {"echo", echo_init, echo_cycle, NULL, NULL};
    assert_int_equal(plc_io_register_driver(&d), PLC_ERR_DUPLICATE);
    PlcIoDriver nocycle = {"other", echo_init, NULL, NULL, NULL};
    assert_int_equal(plc_io_register_driver(&nocycle), PLC_ERR_ARG);
    PlcIoDriver badname = {"bad name", echo_init, echo_cycle, NULL, NULL};
    assert_int_equal(plc_io_register_driver(&badname), PLC_ERR_ARG);
    assert_int_equal(plc_io_register_driver(NULL), PLC_ERR_ARG);
    assert_non_null(plc_io_find_driver("echo"));
    assert_int_equal(plc_io_driver_count(), 1);
}

/* [io] in the table: what is refused, and `plc config` writes it back. */
static void expect_refusal(const char *text, const char *what)
{
    ParseError perr;
    char buf[PARSE_ERROR_TEXT_MAX];
    assert_int_equal(plc_config_parse_string(&cfg, text, "t.cfg", &perr), -1);
    if (!strstr(parse_error_text(&perr, buf, sizeof buf), what))
        fail_msg("expected '%s' in '%s'", what, buf);
}

static void test_config(void **state)
{
    (void)state;
    expect_refusal(SYSTEM CLASS1 "[io]\nplant = x.params\n", "missing field 'driver' in [io]");
    expect_refusal(SYSTEM CLASS2 IO, "[io] needs [class 1]");
    expect_refusal(SYSTEM CLASS1 IO IO, "duplicate section [io]");
    expect_refusal(SYSTEM CLASS1 "[io]\ndriver = no-such\n", "bad driver name 'no-such'");
    expect_refusal(SYSTEM CLASS1 IO "a = 1\na = 2\n", "duplicate key 'a'");
    ParseError perr;
    assert_int_equal(plc_config_parse_string(&cfg, SYSTEM CLASS1 IO "plant = my plant.params\n"
                                             "drive_params = acopos.params\n", "t.cfg", &perr), 0);
    assert_string_equal(cfg.io.driver, "echo");
    assert_int_equal(cfg.io.noptions, 2);
    assert_string_equal(cfg.io.option[0], "plant=my plant.params");
    char *buf = NULL;
    size_t len;
    FILE *m = open_memstream(&buf, &len);
    plc_config_write(m, &cfg);
    fclose(m);
    PlcConfig again;
    assert_int_equal(plc_config_parse_string(&again, buf, "written", &perr), 0);
    free(buf);
    assert_true(again.io.defined);
    assert_string_equal(again.io.driver, "echo");
    assert_int_equal(again.io.noptions, 2);
    assert_string_equal(again.io.option[0], "plant=my plant.params");
    assert_string_equal(again.io.option[1], "drive_params=acopos.params");
    /* no [io]: no driver, as before */
    assert_int_equal(plc_config_parse_string(&cfg, SYSTEM CLASS1, "t.cfg", &perr), 0);
    assert_int_equal(cfg.io.defined, 0);
    char err[256];
    PlcRuntime *rt = plc_runtime_create(&cfg, 1, err, sizeof err);
    assert_null(rt->io);
    plc_runtime_destroy(rt);
}

int main(void)
{
    plc_rt_lock(); /* once: a second flock of this process on a new descriptor would wait */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_latch_and_hand_over, setup),
        cmocka_unit_test_setup(test_outputs_taken_at_end, setup),
        cmocka_unit_test_setup(test_zero_cost, setup),
        cmocka_unit_test_setup(test_deterministic, setup),
        cmocka_unit_test_setup(test_realtime_slow_driver, setup),
        cmocka_unit_test_setup(test_realtime_keeps_up, setup),
        cmocka_unit_test_setup(test_unknown_driver, setup),
        cmocka_unit_test_setup(test_bad_option, setup),
        cmocka_unit_test_setup(test_declare_after_start, setup),
        cmocka_unit_test_setup(test_owner, setup),
        cmocka_unit_test_setup(test_registry, setup),
        cmocka_unit_test_setup(test_config, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
