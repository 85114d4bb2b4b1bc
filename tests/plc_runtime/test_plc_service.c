/* test_plc_service.c -- runtime services (plc_service.h): the registry and [service NAME]
 * sections; declare before the programs' init, start before the first cycle, poll at every
 * bus instant of the emulated timeline at zero PLC cost (the trace unchanged), stop at the
 * end; refusals naming the service; in real time a thread of its own bound to nonrt_cpu. */
#define _GNU_SOURCE /* flock (plc_rt_lock.h), sched_getaffinity */
#include <sched.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_rt.h"
#include "plc_runtime/plc_runtime.h"
#include "plc_runtime/plc_service.h"
#include "tests/plc_runtime/plc_rt_lock.h"
#include "tests/plc_runtime/plc_test.h"

#define US 1000LL
#define MAXP 4096

/* --- a recording service: the order of its steps and the runtime times of its polls --- */
typedef struct Rec {
    int declared, started, stopped;
    int order_ok;            /* declare came before Prog's init, start after it */
    int refuse_declare, refuse_start;
    int pv;                  /* rec.value, which it produces */
    int npoll;
    int64_t poll_t[MAXP];
    int cpu_ok;              /* real time: start ran on a thread bound to nonrt_cpu only */
    int nonrt_cpu;
    char option[64];
} Rec;
static Rec rec;
static int prog_inits;

static int rec_declare(PlcRuntime *rt, const char *const *options, char *why, size_t len, void *u)
{
    Rec *r = u;
    const char *v = plc_service_option(options, "note");
    snprintf(r->option, sizeof r->option, "%s", v ? v : "");
    if (r->refuse_declare) {
        snprintf(why, len, "told to refuse");
        return -1;
    }
    r->declared++;
    r->order_ok = prog_inits == 0;
    r->pv = plc_client_declare_lreal(rt, "rec.value", 0.0);
    return r->pv >= 0 ? 0 : -1;
}

static int rec_start(PlcRuntime *rt, char *why, size_t len, void *u)
{
    Rec *r = u;
    (void)rt;
    if (r->refuse_start) {
        snprintf(why, len, "no socket today");
        return -1;
    }
    r->order_ok = r->order_ok && prog_inits == 1;
    cpu_set_t set;
    r->cpu_ok = sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) == 1 &&
                CPU_ISSET(r->nonrt_cpu, &set);
    r->started++;
    return 0;
}

static void rec_poll(PlcRuntime *rt, int64_t t_ns, void *u)
{
    Rec *r = u;
    (void)rt;
    if (r->npoll < MAXP)
        r->poll_t[r->npoll] = t_ns;
    r->npoll++;
}

static void rec_stop(PlcRuntime *rt, void *u)
{
    (void)rt;
    ((Rec *)u)->stopped++;
}

static int prog_init(PlcContext *ctx, void *u)
{
    (void)ctx;
    (void)u;
    prog_inits++;
    return 0;
}
static void prog_cyclic(PlcContext *ctx, void *u) { (void)ctx; (void)u; }

static int setup(void **state)
{
    (void)state;
    memset(&rec, 0, sizeof rec);
    prog_inits = 0;
    plc_registry_clear();
    plc_service_registry_clear();
    PlcProgram p = {"Prog", prog_init, prog_cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&p), PLC_OK);
    PlcService s = {"rec", rec_declare, rec_start, rec_poll, rec_stop, 0, &rec};
    assert_int_equal(plc_service_register(&s), PLC_OK);
    return 0;
}

static const char TABLE[] =
    "[system]\ntick = 400 us\ncost = 10 us\nnonrt_cpu = 0\ncpu = 1\n"
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = Prog\n"
    "[class 4]\ncycle = 100 ms\ntolerance = 100 ms\n"
    "[service rec]\nnote = hello\n";

static PlcConfig cfg;

static void test_registry(void **state)
{
    (void)state;
    PlcService s = {"rec", NULL, NULL, NULL, NULL, 0, NULL};
    assert_int_equal(plc_service_register(&s), PLC_ERR_DUPLICATE);
    s.name = "bad name";
    assert_int_equal(plc_service_register(&s), PLC_ERR_ARG);
    s.name = NULL;
    assert_int_equal(plc_service_register(&s), PLC_ERR_ARG);
    assert_int_equal(plc_service_register(NULL), PLC_ERR_ARG);
    char name[16];
    int added = 0;
    for (int i = 0; i < PLC_SERVICES_MAX; i++) {
        snprintf(name, sizeof name, "s%d", i);
        s.name = name;
        added += plc_service_register(&s) == PLC_OK;
    }
    assert_int_equal(added, PLC_SERVICES_MAX - 1);   /* "rec" holds one slot */
    assert_int_equal(plc_service_count(), PLC_SERVICES_MAX);
    assert_string_equal(plc_service_find("s0")->name, "s0");   /* the registry's copy */
    assert_null(plc_service_find("nope"));
    const char *opts[] = {"a=1", "ab=2", NULL};
    assert_string_equal(plc_service_option(opts, "ab"), "2");
    assert_null(plc_service_option(opts, "b"));
}

static void expect_parse_error(const char *text, const char *what, int line)
{
    ParseError perr;
    char msg[PARSE_ERROR_TEXT_MAX];
    assert_int_not_equal(plc_config_parse_string(&cfg, text, "t.cfg", &perr), 0);
    parse_error_text(&perr, msg, sizeof msg);
    if (!strstr(msg, what))
        fail_msg("'%s' does not say '%s'", msg, what);
    assert_int_equal(perr.line, line);
}

static void test_sections(void **state)
{
    (void)state;
    ParseError perr;
    assert_int_equal(plc_config_parse_string(&cfg, TABLE, "t.cfg", &perr), 0);
    assert_int_equal(cfg.nservices, 1);
    assert_string_equal(cfg.service[0].name, "rec");
    assert_string_equal(cfg.service[0].option[0], "note=hello");
    assert_int_equal(cfg.service[0].line, 13);
    /* plc config prints it back, and that text reads the same */
    char buf[8192];
    FILE *f = fmemopen(buf, sizeof buf, "w");
    plc_config_write(f, &cfg);
    fclose(f);
    assert_non_null(strstr(buf, "[service rec]\nnote = hello\n"));
    expect_parse_error("[service rec]\n[service rec]\n", "duplicate section [service rec] (first on line 1)", 2);
    expect_parse_error("[service a-b]\n", "bad service name 'a-b'", 1);
    expect_parse_error("[service rec]\nx-y = 1\n", "bad option name 'x-y' in [service rec]", 2);
    expect_parse_error("[servic rec]\n", "unknown section [servic rec]", 1);
}

static void test_unknown_service_refused(void **state)
{
    (void)state;
    ParseError perr;
    char err[PLC_ERR_MAX + 128];
    assert_int_equal(plc_config_parse_string(&cfg, "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
                                             "\n[service dds]\n", "t.cfg", &perr), 0);
    assert_null(plc_runtime_create(&cfg, 1, err, sizeof err));
    assert_string_equal(err, "t.cfg:5: unknown service 'dds' in [service dds] (registered: rec)");
}

/* Emulated: declare before the programs, start after, a poll at every bus instant k x 0.4 ms
 * (class #1's releases: there is no I/O driver), stop at the end. */
static void test_emulated_life(void **state)
{
    (void)state;
    PlcRuntime *rt = plc_test_start(&cfg, TABLE, 1, 0);
    assert_int_equal(rec.declared, 1);
    assert_string_equal(rec.option, "hello");
    assert_int_equal(rec.started, 0);   /* not before the run */
    PlcRunLimits lim = {0, 100 * 400 * US, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    assert_int_equal(rec.started, 1);
    assert_true(rec.order_ok);
    assert_int_equal(rec.stopped, 1);
    assert_int_equal(rec.npoll, 100);   /* instants 0 .. 99 x 0.4 ms before the end at 100 */
    for (int k = 0; k < rec.npoll; k++)
        assert_int_equal(rec.poll_t[k], k * 400 * US);
    assert_int_equal(rt->prof[0].cycles, 100);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
}

/* A service costs the PLC nothing: the emulated trace of a table is byte for byte the same
 * with and without it. */
static void trace_of(const char *text, char *buf, size_t len)
{
    PlcTrace tr;
    char err[256];
    const char *path = "/tmp/test_plc_service_trace.json";
    PlcRuntime *rt = plc_test_start(&cfg, text, 1, 0);
    assert_int_equal(plc_trace_open(&tr, path, &cfg, "emulated x20cp1486", 0, err, sizeof err), 0);
    PlcRunLimits lim = {0, 500 * 400 * US, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, &tr), 0);
    assert_int_equal(plc_trace_close(&tr, err, sizeof err), 0);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t n = fread(buf, 1, len - 1, f);
    buf[n] = '\0';
    fclose(f);
    remove(path);
}

static void test_zero_cost(void **state)
{
    (void)state;
    static char with[1 << 20], without[1 << 20];
    trace_of(TABLE, with, sizeof with);
    char plain[sizeof TABLE];
    memcpy(plain, TABLE, sizeof TABLE);
    *strstr(plain, "[service rec]") = '\0';
    trace_of(plain, without, sizeof without);
    assert_true(strlen(with) > 1000);
    assert_string_equal(with, without);
}

static void test_refusals(void **state)
{
    (void)state;
    char err[PLC_ERR_MAX + 128];
    rec.refuse_declare = 1;
    PlcRuntime *rt = plc_test_create(&cfg, TABLE, 1, 0);
    assert_int_not_equal(plc_runtime_init(rt, err, sizeof err), 0);
    assert_string_equal(err, "test.cfg:13: service 'rec' refused to declare: told to refuse");
    assert_int_equal(prog_inits, 0);   /* nothing of the programs ran */
    plc_runtime_destroy(rt);

    rec.refuse_declare = 0;
    rec.refuse_start = 1;
    FILE *log = tmpfile();
    rt = plc_test_start(&cfg, TABLE, 1, 0);
    rt->log_file = log;
    PlcRunLimits lim = {10, 0, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), -1);
    assert_int_equal(rt->prof[0].cycles, 0);   /* not one cycle */
    assert_int_equal(rec.stopped, 0);          /* never started: not stopped */
    char buf[1024];
    plc_test_read_log(log, buf, sizeof buf);
    assert_non_null(strstr(buf, "test.cfg:13: service 'rec' refused to start: no socket today"));
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
}

/* Real time: start on a thread bound to nonrt_cpu, polls every period (1 ms) while the
 * classes run, stop at the end. */
static void test_realtime_thread(void **state)
{
    (void)state;
    PlcRtReport rep;
    rec.nonrt_cpu = 0;
    PlcRuntime *rt = plc_test_start(&cfg, TABLE, 0, 0);
    PlcRunLimits lim = {0, 200000 * US, NULL};   /* 0.2 s */
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    assert_int_equal(rec.started, 1);
    assert_true(rec.cpu_ok);
    assert_int_equal(rec.stopped, 1);
    /* 1 ms from runtime time 0 to the end at 0.2 s: about 200 polls (the supervisor sees
     * the end within its 5 ms period); a shared VM may stall the thread: at least a quarter */
    assert_true(rec.npoll >= 50 && rec.npoll <= 206);
    assert_true(rec.poll_t[0] >= 0);
    for (int k = 1; k < rec.npoll && k < MAXP; k++)
        assert_true(rec.poll_t[k] > rec.poll_t[k - 1]);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
}

int main(void)
{
    plc_rt_lock();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_registry, setup),
        cmocka_unit_test_setup(test_sections, setup),
        cmocka_unit_test_setup(test_unknown_service_refused, setup),
        cmocka_unit_test_setup(test_emulated_life, setup),
        cmocka_unit_test_setup(test_zero_cost, setup),
        cmocka_unit_test_setup(test_refusals, setup),
        cmocka_unit_test_setup(test_realtime_thread, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
