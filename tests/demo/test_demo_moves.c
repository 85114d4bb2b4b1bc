/* test_demo_moves.c -- the 9.6 reference moves as `plc demo` runs them (the shipped task
 * table on the twin, emulated, commanded through Main1's handshake): each reaches its
 * target inside the workspace and under MotorTorqueMax, within the position-error bound
 * measured for it (docs/demo.md); the exact model at 100 m/s^2 at least 5x better
 * than no feed-forward; with a 0.25 kg payload the controller does not know the moves still
 * arrive; the run is deterministic; its bus is the twin's own I/O driver, as `plc run`'s;
 * bad input exits 1 naming what was wrong. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "tests/support/cli_run.h"

#define PAYLOAD "--plant twin/examples/plant-payload.params"

/* MODEL.md: MotorTorqueMax 8 N m (the drives clip there; the plant's torque is
 * k_t,true x current, so a clipped current shows as 8.0 exactly); MotorSpeedMax 628 rad/s. */
#define TORQUE_MAX_NM 8.0
#define SPEED_MAX_RADPS 628.0
/* "Reached": the actual TCP within 10 um of the target 0.1 s after the motion. One resolver
 * count (2 pi / 65536 rad motor, / 22) is 4.4e-6 rad at the arm, ~2e-6 m at the plate: the
 * bound allows the few counts the position loop's integrator settles within under gravity
 * and Coulomb friction; the measured final errors are 0.7-2e-6 m. */
#define FINAL_TOL_M 1e-5

static char plc[512];
static char out[1 << 15];

static int run(const char *args)
{
    char cmd[1024];
    assert_true(snprintf(cmd, sizeof cmd, "demo %s", args) < (int)sizeof cmd);
    return cli_run(plc, cmd, out, sizeof out);
}

/* The number after "key": (the first of an array), index i of an array. */
static double num(const char *key, int i)
{
    return cli_json_number(out, key, i);
}

static int flag(const char *key)
{
    char k[64];
    snprintf(k, sizeof k, "\"%s\": true", key);
    return strstr(out, k) != NULL;
}

/* The common claims of a reference move: exit 0, reached, inside the workspace, every axis
 * under the torque and speed limits, no overrun, max position error under bound_m. Returns
 * the max position error. */
static double check_move(const char *args, double bound_m)
{
    int rc = run(args);
    printf("plc demo %s\n%s", args, out);
    if (rc != 0)
        fail_msg("plc demo %s: exit %d\n%s", args, rc, out);
    assert_true(flag("reached"));
    assert_true(flag("in_workspace"));
    assert_true(num("final_error_m", 0) < FINAL_TOL_M);
    for (int i = 0; i < 4; i++) {
        assert_true(num("peak_torque_nm", i) <= TORQUE_MAX_NM);
        assert_true(num("peak_speed_rad_s", i) <= SPEED_MAX_RADPS);
    }
    assert_true(num("overruns", 0) == 0);
    double e = num("max_pos_error_m", 0);
    if (!(e <= bound_m))
        fail_msg("plc demo %s: max position error %g m over its bound %g m", args, e, bound_m);
    assert_true(num("rms_pos_error_m", 0) <= e);
    return e;
}

/* The bounds: each move's measured max position error (docs/demo.md) x 1.5, rounded up. The
 * run is deterministic, so the margin is not for noise: it lets a change that keeps the
 * behaviour (another libm or compiler, a retuning within one grid step of 9.5) pass, while
 * losing the feed-forward (3-18x the error, the table in README.md) fails. */
static void test_thesis_80_dm(void **state)
{
    (void)state;
    check_move("thesis-80 --ff dm", 3.7e-5);          /* measured 2.42e-5 m */
}

static void test_thesis_100_exact_and_none(void **state)
{
    (void)state;
    double ex = check_move("thesis-100 --ff exact", 6.5e-6);   /* measured 4.29e-6 m */
    double no = check_move("thesis-100 --ff none", 1.2e-4);    /* measured 7.53e-5 m */
    /* issue 9: with the exact model the max position error is at least 5x smaller */
    assert_true(5.0 * ex <= no);
    /* the feed-forward sent against the torque the plant needed: with the exact model of
     * the plant's own parameters only the differentiation of the set values differs (the
     * controller's analytic rates vs central differences, 0.4 ms): under 0.05 N m on axes
     * 1-3; without, the whole dynamic torque (peak ~3 N m) */
    run("thesis-100 --ff exact");
    for (int i = 0; i < 3; i++)
        assert_true(num("rms_ff_error_nm", i) < 0.05);
}

static void test_thesis_160_param(void **state)
{
    (void)state;
    check_move("thesis-160 --ff param", 8.2e-5);      /* measured 5.41e-5 m (none: 1.44e-4) */
}

static void test_thesis_circle(void **state)
{
    (void)state;
    check_move("thesis-circle --ff dm", 1.5e-4);      /* measured 9.44e-5 m */
    check_move("thesis-circle --ff exact", 2.3e-5);   /* measured 1.48e-5 m */
}

/* A 0.25 kg payload (MassLoad 0.35 against the controller's 0.10) and a gear inertia the
 * controller's set lacks: the moves still reach their targets; the errors grow (README). */
static void test_payload_unknown(void **state)
{
    (void)state;
    check_move("thesis-80 --ff dm " PAYLOAD, 4.6e-5);       /* measured 3.03e-5 m */
    double ex = check_move("thesis-100 --ff exact " PAYLOAD, 2.6e-5); /* measured 1.70e-5 m */
    double no = check_move("thesis-100 --ff none " PAYLOAD, 1.4e-4);  /* measured 8.79e-5 m */
    assert_true(ex < no);   /* a model of the wrong mass still helps (5.2x measured) */
    check_move("thesis-160 --ff param " PAYLOAD, 1.2e-4);   /* measured 7.52e-5 m */
    check_move("thesis-circle --ff dm " PAYLOAD, 1.7e-4);   /* measured 1.11e-4 m */
}

/* Emulated: the same bytes twice. */
static void test_deterministic(void **state)
{
    (void)state;
    static char first[sizeof out];
    assert_int_equal(run("thesis-80 --ff exact"), 0);
    memcpy(first, out, sizeof first);
    assert_int_equal(run("thesis-80 --ff exact"), 0);
    assert_string_equal(first, out);
}

/* The demo runs the table's I/O driver itself, "twin" (the bus master `plc run` runs, with its
 * service-mode safe stop), not a copy of it: the profile names the driver of the run. */
static void test_runs_the_twin_driver(void **state)
{
    (void)state;
    assert_int_equal(run("thesis-80 --profile"), 0);
    if (!strstr(out, "I/O driver twin: "))
        fail_msg("plc demo thesis-80 --profile: no line of the I/O driver twin:\n%s", out);
}

static void expect_refused(const char *args, const char *text)
{
    assert_int_equal(run(args), 1);
    if (!strstr(out, text))
        fail_msg("plc demo %s: output lacks '%s':\n%s", args, text, out);
}

static void test_bad_input(void **state)
{
    (void)state;
    expect_refused("thesis-90", "unknown move 'thesis-90'");
    expect_refused("thesis-80 --ff model", "--ff: unknown source 'model'");
    expect_refused("thesis-80 --emulate x86", "--emulate: unknown target 'x86'");
    expect_refused("thesis-80 --plant /nonexistent/plant.params", "/nonexistent/plant.params");
    expect_refused("thesis-80 --config /nonexistent/tasks.cfg", "/nonexistent/tasks.cfg");
    expect_refused("thesis-80 --ff", "--ff needs a value");
    expect_refused("", "usage: plc demo MOVE");
    /* the script homes the axes where it starts: a table that starts the plant elsewhere */
    char table[] = "/tmp/test_demo_theta0_XXXXXX", args[128];
    int fd = mkstemp(table);
    assert_true(fd >= 0);
    static const char text[] = "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = Main1\n"
                               "[io]\ndriver = twin\ntheta0 = 0.1, 0, 0, 0\n";
    assert_int_equal(write(fd, text, sizeof text - 1), (int)(sizeof text - 1));
    close(fd);
    snprintf(args, sizeof args, "thesis-80 --config %s", table);
    expect_refused(args, "[io] theta0: the demo starts at home");
    unlink(table);
    static char longpath[400];
    memset(longpath, 'p', sizeof longpath - 1);
    longpath[0] = '/';
    static char longargs[512];
    snprintf(longargs, sizeof longargs, "thesis-80 --plant %s", longpath);
    expect_refused(longargs, "--plant: the path is longer than");
    assert_int_equal(run("--help"), 0);
    assert_non_null(strstr(out, "emulated X20CP1486"));
}

static int setup(void **state)
{
    (void)state;
    return cli_binary("plc", plc, sizeof plc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thesis_80_dm),
        cmocka_unit_test(test_thesis_100_exact_and_none),
        cmocka_unit_test(test_thesis_160_param),
        cmocka_unit_test(test_thesis_circle),
        cmocka_unit_test(test_payload_unknown),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_runs_the_twin_driver),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
