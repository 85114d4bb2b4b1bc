/* test_plc_config.c -- the task configuration: the application's Figure 8.1 table
 * (tasks/tasks.cfg), a valid file, the round trip through the writer, and every
 * configuration error with its file, line, section, key and reason. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "plc_runtime/plc_config.h"
#include "plc_runtime/plc_runtime.h"

static PlcConfig cfg;
static char err[PARSE_ERROR_TEXT_MAX];
static ParseError perr;

/* The robot application's table, read from the source tree (the tests run from the
 * repository root, as tests/run_tests.sh does). */
#define APP_TABLE "tasks/tasks.cfg"

static void load_app_table(PlcConfig *c)
{
    if (plc_config_parse_file(c, APP_TABLE, &perr) != 0)
        fail_msg("%s", parse_error_text(&perr, err, sizeof err));
}

static void test_app_table_is_figure_8_1(void **state)
{
    (void)state;
    load_app_table(&cfg);
    static const int64_t cycle_us[8] = {400, 3200, 3200, 100000, 62400, 500000, 1000000, 500000};
    for (int c = 0; c < 8; c++) {
        assert_true(cfg.cls[c].defined);
        assert_int_equal(cfg.cls[c].cycle_ns, cycle_us[c] * 1000);
        assert_int_equal(cfg.cls[c].cycle_ns % cfg.tick_ns, 0);
        /* The stated assumption: the thesis gives no tolerances, tolerance = cycle time. */
        assert_int_equal(cfg.cls[c].tolerance_ns, cfg.cls[c].cycle_ns);
    }
    /* Figure 8.1's class #1 plus Axis_03, the 4th axis that issue 8 drives. */
    static const char *const class1[] = {"AxisConfig", "Main1",   "Axis_00",   "Axis_01",
                                         "Axis_02",    "Axis_03", "Jacobian1", "Initial",
                                         "ErrorHandling"};
    assert_int_equal(cfg.cls[0].nprograms, 9);
    for (int s = 0; s < 9; s++)
        assert_string_equal(cfg.program[cfg.cls[0].program[s]].name, class1[s]);
    assert_int_equal(cfg.cls[2].nprograms, 1);
    assert_string_equal(cfg.program[cfg.cls[2].program[0]].name, "NeWmoving");
    assert_int_equal(cfg.cls[4].nprograms, 1);
    assert_string_equal(cfg.program[cfg.cls[4].program[0]].name, "NewDynamic");
    /* Class #8 (500 ms, the lowest): ParamCheck, the parameter set's validation (~7 ms,
     * not real-time work; this project's addition). */
    assert_int_equal(cfg.cls[7].nprograms, 1);
    assert_string_equal(cfg.program[cfg.cls[7].program[0]].name, "ParamCheck");
    for (int c = 0; c < 7; c++)
        if (c != 0 && c != 2 && c != 4)
            assert_int_equal(cfg.cls[c].nprograms, 0);
    /* Real-time defaults of the issue: class #1 highest, PLC on CPU 1, the rest on CPU 0. */
    assert_true(plc_config_class_priority(&cfg, 0) > plc_config_class_priority(&cfg, 7));
    assert_int_equal(plc_config_class_cpu(&cfg, 0), 1);
    assert_int_equal(cfg.nonrt_cpu, 0);
    assert_int_equal(cfg.reaction, PLC_REACT_SERVICE);
    assert_int_equal(cfg.failure_reaction, PLC_REACT_LOG);
    assert_int_equal(cfg.tick_ns, 400000); /* the X20CP1486's 0.4 ms, class #1's cycle */
}

static const char *GOOD =
    "# a comment\n"
    "[system]\n"
    "tick = 200 us\n"
    "reaction = log ; trailing comment\n"
    "failure_reaction = service # the other comment\n"
    "cost_model = fixed\n"
    "cost = 7 us\n"
    "cpu_factor = 12.3456789012345\n"
    "\n"
    "[class 1]\n"
    "cycle = 0.4 ms\n"
    "tolerance = 0 ms\n"
    "programs = A, B C\n"
    "[class 3]\n"
    "cycle = 62.4 ms\n"
    "tolerance = 1 ms\n"
    "programs = D\n"
    "priority = 50\n"
    "cpu = 0\n"
    "[program B]\n"
    "cost = 25 us\n"
    "[program D]\n"
    "busy = 100 us\n"
    "jitter = 20us\n"
    "spike = 1 ms\n"
    "spike_every = 10\n"
    "[fault]\n"
    "program = B\n"
    "extra = 500 us\n"
    "cycles = 100..105\n";

static void test_parse_good(void **state)
{
    (void)state;
    assert_int_equal(plc_config_parse_string(&cfg, GOOD, "good.cfg", &perr), 0);
    assert_int_equal(perr.code, PARSE_OK);
    assert_int_equal(cfg.tick_ns, 200000);
    assert_int_equal(cfg.reaction, PLC_REACT_LOG);
    assert_int_equal(cfg.failure_reaction, PLC_REACT_SERVICE);
    assert_int_equal(cfg.cost_model, PLC_COST_FIXED);
    assert_int_equal(cfg.default_cost_ns, 7000);
    assert_true(cfg.cpu_factor == 12.3456789012345);
    assert_int_equal(cfg.cls[0].cycle_ns, 400000);
    assert_int_equal(cfg.cls[0].tolerance_ns, 0);
    assert_int_equal(cfg.cls[0].nprograms, 3);
    assert_string_equal(cfg.program[cfg.cls[0].program[2]].name, "C");
    assert_false(cfg.cls[1].defined);
    assert_int_equal(cfg.cls[2].cycle_ns, 62400000);
    assert_int_equal(plc_config_class_priority(&cfg, 2), 50);
    assert_int_equal(plc_config_class_cpu(&cfg, 2), 0);
    int b = plc_config_find_program(&cfg, "B"), d = plc_config_find_program(&cfg, "D");
    assert_int_equal(cfg.program[b].cost_ns, 25000);
    assert_true(cfg.program[d].load.defined);
    assert_int_equal(cfg.program[d].load.busy_ns, 100000);
    assert_int_equal(cfg.program[d].load.jitter_ns, 20000);
    assert_int_equal(cfg.program[d].load.spike_ns, 1000000);
    assert_int_equal(cfg.program[d].load.spike_every, 10);
    assert_int_equal(cfg.nfaults, 1);
    assert_int_equal(cfg.fault[0].program, b);
    assert_int_equal(cfg.fault[0].extra_ns, 500000);
    assert_int_equal(cfg.fault[0].first, 100);
    assert_int_equal(cfg.fault[0].last, 105);
}

static void test_round_trip(void **state)
{
    (void)state;
    static char text[8192];
    PlcConfig back;
    assert_int_equal(plc_config_parse_string(&cfg, GOOD, "good.cfg", &perr), 0);
    FILE *f = fmemopen(text, sizeof text, "w");
    plc_config_write(f, &cfg);
    fclose(f);
    assert_int_equal(plc_config_parse_string(&back, text, "written", &perr), 0);
    snprintf(back.source, sizeof back.source, "%s", cfg.source);
    /* The program table may differ only in ref/section line numbers. */
    for (int i = 0; i < back.nprograms; i++) {
        back.program[i].line = cfg.program[i].line;
        back.program[i].ref_line = cfg.program[i].ref_line;
    }
    for (int c = 0; c < 8; c++)
        back.cls[c].line = cfg.cls[c].line;
    back.fault[0].line = cfg.fault[0].line;
    assert_memory_equal(&back, &cfg, sizeof cfg);

    load_app_table(&cfg);
    f = fmemopen(text, sizeof text, "w");
    plc_config_write(f, &cfg);
    fclose(f);
    assert_int_equal(plc_config_parse_string(&back, text, "written", &perr), 0);
    for (int c = 0; c < 8; c++) {
        assert_int_equal(back.cls[c].cycle_ns, cfg.cls[c].cycle_ns);
        assert_int_equal(back.cls[c].tolerance_ns, cfg.cls[c].tolerance_ns);
        assert_int_equal(back.cls[c].nprograms, cfg.cls[c].nprograms);
    }
    assert_int_equal(back.failure_reaction, cfg.failure_reaction);
}

/* Each bad file must be refused naming its file, line and the reason (in the text the
 * edge prints, "FILE:LINE: reason"). */
static void expect_error(const char *text, const char *where, const char *reason)
{
    memset(&perr, 0, sizeof perr);
    assert_int_equal(plc_config_parse_string(&cfg, text, "bad.cfg", &perr), -1);
    parse_error_text(&perr, err, sizeof err);
    if (strstr(err, where) == NULL || strstr(err, reason) == NULL)
        fail_msg("error '%s' lacks '%s' / '%s'", err, where, reason);
    assert_true(perr.code != PARSE_OK);
    assert_string_equal(perr.file, "bad.cfg");
}

#define CLASS1 "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"

static void test_errors(void **state)
{
    (void)state;
    expect_error("[class 1]\ncycle = 0.5 ms\ntolerance = 0 ms\n", "bad.cfg:1:",
                 "not a multiple of the system tick");
    expect_error("[system]\ntick = 100 us\n[class 2]\ncycle = 250 us\ntolerance = 0 ms\n",
                 "bad.cfg:3:", "cycle 250 us of class 2 is not a multiple of the system tick 0.1 ms");
    expect_error(CLASS1 "[class 1]\n", "bad.cfg:4:", "duplicate section [class 1]");
    expect_error(CLASS1 "cycle = 0.8 ms\n", "bad.cfg:4:", "duplicate key 'cycle'");
    expect_error(CLASS1 "programs = A, A\n", "bad.cfg:4:", "duplicate program 'A'");
    expect_error(CLASS1 "programs = A\n[class 2]\ncycle = 0.8 ms\ntolerance = 0 ms\nprograms = A\n",
                 "bad.cfg:8:", "duplicate program 'A' (already in class 1 on line 4)");
    expect_error("[program A]\ncost = 1 us\n[program A]\n", "bad.cfg:3:", "duplicate section [program A]");
    expect_error("[system]\n[system]\n", "bad.cfg:2:", "duplicate section [system]");
    expect_error("[class 1]\ntolerance = 0 ms\n", "bad.cfg:1:", "missing field 'cycle'");
    expect_error("[class 1]\ncycle = 0.4 ms\n", "bad.cfg:1:", "missing field 'tolerance'");
    expect_error(CLASS1 "cycle_time = 1 ms\n", "bad.cfg:4:", "unknown key 'cycle_time'");
    expect_error("[class 9]\n", "bad.cfg:1:", "task class must be 1..8");
    expect_error("[clas 1]\n", "bad.cfg:1:", "unknown section");
    expect_error(CLASS1 "tick = 1\n", "bad.cfg:4:", "unknown key 'tick'");
    expect_error("[system]\ntick = 400\n", "bad.cfg:2:", "bad duration '400'");
    expect_error("[system]\nreaction = reboot\n", "bad.cfg:2:", "bad reaction");
    expect_error("[system]\ncost_model = guess\n", "bad.cfg:2:", "bad cost_model");
    expect_error("cycle = 1 ms\n", "bad.cfg:1:", "outside a section");
    expect_error(CLASS1 "programs\n", "bad.cfg:4:", "expected 'key = value'");
    expect_error(CLASS1 "programs =\n", "bad.cfg:4:", "missing value for 'programs'");
    expect_error(CLASS1 "programs = Bad-Name\n", "bad.cfg:4:", "bad program name");
    expect_error("[system]\n", "bad.cfg:1:", "no [class N] section");
    expect_error(CLASS1 "[program Z]\nbusy = 1 us\n", "bad.cfg:4:", "in no task class");
    expect_error(CLASS1 "programs = A\n[fault]\nprogram = A\nextra = 1 us\n", "bad.cfg:5:",
                 "missing field 'cycles'");
    expect_error(CLASS1 "programs = A\n[fault]\nprogram = A\nextra = 1 us\ncycles = 5..2\n",
                 "bad.cfg:8:", "bad cycles");
    expect_error(CLASS1 "programs = A\n[fault]\nprogram = Q\nextra = 1 us\ncycles = 2\n",
                 "bad.cfg:5:", "fault program 'Q' is in no task class");
    expect_error(CLASS1 "programs = A\n[program A]\nbusy = 1 us\nspeed = 2\n", "bad.cfg:7:",
                 "unknown key 'speed'");
    expect_error(CLASS1 "[class 2]\ncycle = 0.8 ms\ntolerance = 0 ms\npriority = 95\n", "bad.cfg:4:",
                 "priority 95 of class 2 is not below the 90 of class 1");
    /* Values that would overflow the ns clock or are silently meaningless. */
    expect_error(CLASS1 "programs = A\n[fault]\nprogram = A\nextra = 1 us\ncycles = 1..-2\n",
                 "bad.cfg:8:", "bad cycles '1..-2'");
    expect_error(CLASS1 "programs = A\n[program A]\nbusy = 1 us\nspike = 1 ms\n", "bad.cfg:5:",
                 "'spike' without 'spike_every' in [program A]");
    expect_error("[system]\ntick = 20000000 s\n", "bad.cfg:2:", "at most 10000000 s");
    expect_error("[system]\ncpu_factor = 1e300\n", "bad.cfg:2:",
                 "bad value '1e300' for 'cpu_factor' (a positive number up to 1000)");
    expect_error("[system]\nns_per_instruction = 0\n", "bad.cfg:2:",
                 "bad value '0' for 'ns_per_instruction'");
}

/* The rest of the parser's refusals: syntax, value ranges, table sizes, file-level ones. */
static void test_more_errors(void **state)
{
    (void)state;
    expect_error("[class 1\n", "bad.cfg:1:", "malformed section header");
    expect_error(CLASS1 "= 3\n", "bad.cfg:4:", "missing key before '='");
    expect_error("[program a-b]\n", "bad.cfg:1:", "bad program name 'a-b'");
    expect_error("[class x]\n", "bad.cfg:1:", "task class must be 1..8");
    expect_error("[system]\ntick = 0 us\n", "bad.cfg:2:", "system tick must be > 0");
    expect_error("[system]\ncpu = two\n", "bad.cfg:2:", "bad value 'two' for 'cpu' (an integer -1..1023)");
    expect_error("[system]\npriority = 5\n", "bad.cfg:2:", "bad value '5' for 'priority' (an integer 8..99)");
    expect_error(CLASS1 "priority = 100\n", "bad.cfg:4:", "bad value '100' for 'priority' (an integer 1..99)");
    expect_error(CLASS1 "programs = A\n[program A]\nspike_every = 0\n", "bad.cfg:6:",
                 "bad value '0' for 'spike_every'");
    expect_error(CLASS1 "programs = A\n[fault]\nextra = 1 us\ncycles = 2\n", "bad.cfg:5:",
                 "missing field 'program' in [fault]");
    expect_error(CLASS1 "programs = A\n[fault]\nprogram = A\ncycles = 2\n", "bad.cfg:5:",
                 "missing field 'extra' in [fault]");
    expect_error(CLASS1 "[fault]\nprogram = no-name\n", "bad.cfg:5:", "bad program name 'no-name'");
    expect_error(CLASS1 "[fault]\nwhen = 3\n", "bad.cfg:5:", "unknown key 'when' in [fault]");
    expect_error(CLASS1 "cycle = 0 ms\n", "bad.cfg:4:", "duplicate key 'cycle'");
    expect_error("[class 1]\ncycle = 0 ms\ntolerance = 0 ms\n", "bad.cfg:1:",
                 "cycle of class 1 must be > 0 (a multiple of the system tick");

    /* Table sizes: each limit is refused on the line that passes it. */
    static char text[1 << 14];
    size_t n = (size_t)snprintf(text, sizeof text, CLASS1 "programs =");
    for (int i = 0; i <= PLC_MAX_CLASS_PROGRAMS; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, " P%d", i);
    snprintf(text + n, sizeof text - n, "\n");
    expect_error(text, "bad.cfg:4:", "too many programs in class 1 (at most 32)");
    n = (size_t)snprintf(text, sizeof text, CLASS1);
    for (int i = 0; i <= PLC_MAX_PROGRAMS; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "[program P%d]\ncost = 1 us\n", i);
    expect_error(text, "bad.cfg:132:", "too many programs (at most 64)");
    n = (size_t)snprintf(text, sizeof text, CLASS1);
    for (int i = 0; i <= PLC_MAX_FAULTS; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "[fault]\n");
    expect_error(text, "bad.cfg:20:", "too many [fault] sections (at most 16)");
    memset(text, 'x', 1100);
    snprintf(text + 1100, sizeof text - 1100, "\n");
    expect_error(text, "bad.cfg:1:", "line too long (at most 1023 characters)");
}

/* Parse the file at path; its error as text in err. */
static int parse_path(const char *path)
{
    memset(&perr, 0, sizeof perr);
    int rc = plc_config_parse_file(&cfg, path, &perr);
    parse_error_text(&perr, err, sizeof err);
    return rc;
}

/* A valid table padded with comment lines to exactly size bytes. */
static void write_padded(const char *path, long size)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    long n = fputs(CLASS1, f) >= 0 ? (long)strlen(CLASS1) : 0;
    while (size - n >= 16) {
        fputs("# a long file..\n", f);
        n += 16;
    }
    for (; n < size - 1; n++)
        fputc('#', f);
    if (n < size)
        fputc('\n', f);
    fclose(f);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_size, size);
}

/* Files: a NUL byte (not text), the size limit on both sides, what cannot be opened. */
static void test_file_errors(void **state)
{
    (void)state;
    const char *path = "/tmp/plc_test_config_file.cfg";
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fwrite(CLASS1 "\0", 1, sizeof CLASS1, f);
    fclose(f);
    assert_int_equal(parse_path(path), -1);
    assert_non_null(strstr(err, "plc_test_config_file.cfg:4: a NUL byte in the line (not a text file?)"));
    assert_int_equal(perr.code, PARSE_ERR_SYNTAX);
    /* PLC_CONFIG_FILE_MAX (1048575) bytes are read; one byte more is refused. */
    write_padded(path, PLC_CONFIG_FILE_MAX);
    if (parse_path(path) != 0)
        fail_msg("a file of exactly %d bytes: %s", PLC_CONFIG_FILE_MAX, err);
    write_padded(path, PLC_CONFIG_FILE_MAX + 1L);
    assert_int_equal(parse_path(path), -1);
    assert_non_null(strstr(err, "plc_test_config_file.cfg: file larger than 1048575 bytes"));
    assert_int_equal(perr.code, PARSE_ERR_IO);
    assert_int_equal(perr.line, 0);
    remove(path);
    assert_int_equal(parse_path(path), -1);
    assert_non_null(strstr(err, "plc_test_config_file.cfg: cannot open"));
    assert_int_equal(perr.code, PARSE_ERR_IO);
}

/* What is not a regular file is refused with what it is: a directory (once "file larger
 * than 1048575 bytes"), a FIFO (once a read that waited forever for a writer). */
static void test_not_a_regular_file(void **state)
{
    (void)state;
    assert_int_equal(parse_path("/tmp"), -1);
    assert_string_equal(err, "/tmp: not a regular file (a directory)");
    assert_int_equal(perr.code, PARSE_ERR_IO);
    const char *fifo = "/tmp/plc_test_config.fifo";
    remove(fifo);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(parse_path(fifo), -1);
    assert_string_equal(err, "/tmp/plc_test_config.fifo: not a regular file (a FIFO)");
    remove(fifo);
    assert_int_equal(parse_path("/dev/null"), -1);
    assert_string_equal(err, "/dev/null: not a regular file (a device)");
}

/* Every refusal carries where (file, line), which (section, key) and why (a code), not only
 * the text: the edge (plc, an HMI) can point at the field. */
static void expect_fields(const char *text, int line, const char *section, const char *key,
                          ParseErrorCode code)
{
    memset(&perr, 0, sizeof perr);
    assert_int_equal(plc_config_parse_string(&cfg, text, "s.cfg", &perr), -1);
    if (perr.line != line || strcmp(perr.section, section) != 0 || strcmp(perr.key, key) != 0 ||
        perr.code != code || strcmp(perr.file, "s.cfg") != 0)
        fail_msg("expected s.cfg:%d [%s] '%s' %s, got %s:%d [%s] '%s' %s: %s", line, section, key,
                 parse_error_code_name(code), perr.file, perr.line, perr.section, perr.key,
                 parse_error_code_name(perr.code), perr.reason);
}

static void test_structured_errors(void **state)
{
    (void)state;
    expect_fields("[system]\ntick = 400\n", 2, "system", "tick", PARSE_ERR_VALUE);
    expect_fields("[system]\nfailure_reaction = reboot\n", 2, "system", "failure_reaction",
                  PARSE_ERR_VALUE);
    expect_fields(CLASS1 "cycle_time = 1 ms\n", 4, "class 1", "cycle_time", PARSE_ERR_UNKNOWN);
    expect_fields(CLASS1 "cycle = 0.8 ms\n", 4, "class 1", "cycle", PARSE_ERR_DUPLICATE);
    expect_fields("[class 1]\ntolerance = 0 ms\n", 1, "class 1", "cycle", PARSE_ERR_MISSING);
    expect_fields("[class 1]\ncycle = 0.5 ms\ntolerance = 0 ms\n", 1, "class 1", "cycle",
                  PARSE_ERR_INVALID);
    expect_fields("[clas 1]\n", 1, "clas 1", "", PARSE_ERR_UNKNOWN);
    expect_fields(CLASS1 "programs\n", 4, "class 1", "", PARSE_ERR_SYNTAX);
    expect_fields(CLASS1 "programs: A\n", 4, "class 1", "", PARSE_ERR_SYNTAX);
    expect_fields(CLASS1 "programs = A\n[fault]\nprogram = A\nextra = 1 us\n", 5, "fault",
                  "cycles", PARSE_ERR_MISSING);
    expect_fields(CLASS1 "programs = A\n[program A]\nspike = 1 ms\n", 5, "program A",
                  "spike_every", PARSE_ERR_MISSING);
    expect_fields(CLASS1 "[class 2]\ncycle = 0.8 ms\ntolerance = 0 ms\npriority = 95\n", 4,
                  "class 2", "priority", PARSE_ERR_INVALID);
    /* The reason alone, without the location (the text is made at the edge). */
    assert_string_equal(perr.reason, "priority 95 of class 2 is not below the 90 of class 1 "
                                     "(task classes are in priority order, #1 highest)");
    assert_string_equal(parse_error_text(&perr, err, sizeof err),
                        "s.cfg:4: priority 95 of class 2 is not below the 90 of class 1 "
                        "(task classes are in priority order, #1 highest)");
}

static void test_unknown_program_refused_at_start(void **state)
{
    (void)state;
    plc_registry_clear();
    assert_int_equal(plc_config_parse_string(&cfg, CLASS1 "\nprograms = Known, Nobody\n", "u.cfg",
                                             &perr), 0);
    PlcProgram known = {"Known", NULL, NULL, NULL, NULL};
    assert_int_equal(plc_register_program(&known), PLC_OK);
    assert_int_equal(plc_register_program(&known), PLC_ERR_DUPLICATE);
    PlcRuntime *rt = plc_runtime_create(&cfg, 1, err, sizeof err);
    assert_null(rt);
    assert_non_null(strstr(err, "u.cfg:5: unknown program 'Nobody' in class 1"));
    char missing[128];
    assert_int_equal(plc_runtime_missing_programs(&cfg, missing, sizeof missing), 1);
    assert_string_equal(missing, "Nobody");
    /* A registered program may not also be a synthetic load (the stand-in would win). */
    assert_int_equal(plc_config_parse_string(&cfg, CLASS1 "programs = Known\n[program Known]\n"
                                             "busy = 5 us\n", "u.cfg", &perr), 0);
    assert_null(plc_runtime_create(&cfg, 1, err, sizeof err));
    assert_non_null(strstr(err, "u.cfg:5: program 'Known' is registered by the application and "
                                "also configured as a synthetic load"));
    plc_registry_clear();
}

/* The hidden inputs of issue 10, read by the line reader the parameter file and the drive
 * table use (common/ini_lines.h), so each is refused with the same text naming the line:
 * CR-only line ends (once refused as a "malformed section header" or a bad value, whichever
 * line the CRs joined), text after a section header (once "malformed section header"), a
 * NUL byte; CR LF stays an ordinary line end, a comment after a header is allowed. */
static void test_hidden_inputs(void **state)
{
    (void)state;
    expect_error("[class 1]\rcycle = 0.4 ms\rtolerance = 0.4 ms\r", "bad.cfg:1:",
                 "a carriage return without a line feed: lines must end in LF or CR LF");
    expect_error(CLASS1 "programs = A\rB\n", "bad.cfg:4:", "a carriage return without a line feed");
    expect_error("[class 1] cycle = 0.4 ms\ntolerance = 0.4 ms\n", "bad.cfg:1:",
                 "text after the section header: one '[section]' or 'name = value' per line");
    expect_error(CLASS1 "[class 2] tolerance = 0 ms\n", "bad.cfg:4:", "text after the section header");
    static const char nul[] = CLASS1 "programs = A\0B\n";
    memset(&perr, 0, sizeof perr);
    assert_int_equal(plc_config_parse_string(&cfg, nul, "bad.cfg", &perr), 0); /* a C string ends */
    assert_int_equal(plc_config_parse_string(&cfg, "[class 1]\r\ncycle = 0.4 ms\r\n"
                                             "tolerance = 0.4 ms\r\nprograms = A\r\n", "crlf.cfg",
                                             &perr), 0);
    assert_int_equal(cfg.cls[0].cycle_ns, 400000);
    assert_int_equal(cfg.cls[0].nprograms, 1);
    assert_int_equal(plc_config_parse_string(&cfg, "[class 1] # the fast one\ncycle = 0.4 ms\n"
                                             "tolerance = 0.4 ms\n", "c.cfg", &perr), 0);
    /* In a file the NUL is seen, wherever it is on the line. */
    const char *path = "/tmp/plc_test_config_hidden.cfg";
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fwrite(nul, 1, sizeof nul - 1, f);
    fclose(f);
    assert_int_equal(parse_path(path), -1);
    assert_non_null(strstr(err, "plc_test_config_hidden.cfg:4: a NUL byte in the line (not a text file?)"));
    remove(path);
}

/* The cost table a table names ([system] cost_table) is read by the same reader: a FIFO
 * there is refused at once (it used to block the start for ever; alarm makes a regression
 * fail, not hang), a CR-only line is refused naming the cost table's line. */
static void test_cost_table_hidden_inputs(void **state)
{
    (void)state;
    const char *table = "/tmp/plc_test_cost_owner.cfg", *costs = "/tmp/plc_test_costs.cfg";
    FILE *f = fopen(table, "w");
    assert_non_null(f);
    fputs("[system]\ncost_table = plc_test_costs.cfg\n" CLASS1 "programs = A\n", f);
    fclose(f);
    remove(costs);
    assert_int_equal(mkfifo(costs, 0600), 0);
    alarm(10);
    int rc = parse_path(table);
    alarm(0);
    remove(costs);
    assert_int_equal(rc, -1);
    if (!strstr(err, "cost_table /tmp/plc_test_costs.cfg: not a regular file (a FIFO)"))
        fail_msg("%s", err);
    f = fopen(costs, "w");
    assert_non_null(f);
    fputs("[instructions]\rA = 100\r", f);
    fclose(f);
    rc = parse_path(table);
    remove(costs);
    assert_int_equal(rc, -1);
    if (!strstr(err, "plc_test_costs.cfg:1: a carriage return without a line feed"))
        fail_msg("%s", err);
    f = fopen(costs, "w");
    assert_non_null(f);
    fputs("[instructions] A = 100\n", f);
    fclose(f);
    rc = parse_path(table);
    remove(costs);
    remove(table);
    assert_int_equal(rc, -1);
    if (!strstr(err, "plc_test_costs.cfg:1: text after the section header"))
        fail_msg("%s", err);
}

static void test_durations_and_faults(void **state)
{
    (void)state;
    int64_t ns;
    assert_int_equal(plc_parse_duration("62.4 ms", &ns), 0);
    assert_int_equal(ns, 62400000);
    assert_int_equal(plc_parse_duration("1s", &ns), 0);
    assert_int_equal(ns, 1000000000);
    assert_int_equal(plc_parse_duration("250ns", &ns), 0);
    assert_int_equal(ns, 250);
    assert_int_equal(plc_parse_duration("-1 ms", &ns), -1);
    assert_int_equal(plc_parse_duration("3 min", &ns), -1);
    char b[32];
    assert_string_equal(plc_format_duration(400000, b, sizeof b), "0.4 ms");
    assert_string_equal(plc_format_duration(62400000, b, sizeof b), "62.4 ms");
    load_app_table(&cfg);
    assert_int_equal(plc_config_add_fault(&cfg, "Main1:500:1000..1002", err, sizeof err), 0);
    assert_int_equal(cfg.fault[0].extra_ns, 500000);
    assert_int_equal(cfg.fault[0].first, 1000);
    assert_int_equal(cfg.fault[0].last, 1002);
    assert_int_equal(plc_config_add_fault(&cfg, "Nope:500:3", err, sizeof err), -1);
    assert_non_null(strstr(err, "'Nope' is in no task class"));
    assert_int_equal(plc_config_add_fault(&cfg, "Main1:500", err, sizeof err), -1);
    assert_non_null(strstr(err, "--fault 'Main1:500': expected PROGRAM:EXTRA_US:K..L"));
    assert_int_equal(plc_config_add_fault(&cfg, "Main1:1e300:1", err, sizeof err), -1);
    assert_non_null(strstr(err, "extra time above the limit of 10000000 s"));
    assert_int_equal(plc_config_add_fault(&cfg, "Main1:5:3..-1", err, sizeof err), -1);
    assert_non_null(strstr(err, "with 1 <= K <= L"));
    assert_int_equal(plc_config_add_fault(&cfg, "Main1:-5:3", err, sizeof err), -1);
    assert_non_null(strstr(err, "with 1 <= K <= L"));
    assert_int_equal(plc_config_add_fault(&cfg, "A_name_longer_than_thirty_one_chars:5:3", err,
                                          sizeof err), -1);
    assert_non_null(strstr(err, "program name too long"));
    while (cfg.nfaults < PLC_MAX_FAULTS)
        assert_int_equal(plc_config_add_fault(&cfg, "Main1:5:3", err, sizeof err), 0);
    assert_int_equal(plc_config_add_fault(&cfg, "Main1:5:3", err, sizeof err), -1);
    assert_non_null(strstr(err, "at most 16 faults"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_app_table_is_figure_8_1),
        cmocka_unit_test(test_parse_good),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_more_errors),
        cmocka_unit_test(test_file_errors),
        cmocka_unit_test(test_not_a_regular_file),
        cmocka_unit_test(test_structured_errors),
        cmocka_unit_test(test_unknown_program_refused_at_start),
        cmocka_unit_test(test_durations_and_faults),
        cmocka_unit_test(test_hidden_inputs),
        cmocka_unit_test(test_cost_table_hidden_inputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
