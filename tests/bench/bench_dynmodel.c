/* bench_dynmodel.c -- the dynamic models' benchmark cases for callgrind (issue 3): one
 * DynModel1 cycle, one DynModel2 cycle with exactly 3 projection iterations (and with the
 * default CONTOL), the exact model, and the same cycle done by SUNDIALS IDA on the same DAE
 * (one ida_reference_advance over one 0.4 ms cycle of a warmed-up integrator, at the
 * reference tolerance, at rtol 1e-6, and with its step capped at the cycle). All on one smooth joint motion whose inputs cost
 * next to nothing (sines), so IDA is not charged for a path generator.
 * usage: bench_dynmodel --list | CASE [CALLS]; tests/bench/bench_dynmodel.sh runs them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "robot/dynamics.h"
#include "robot/dynmodel.h"
#include "tests/support/ida_reference.h"

#define BENCH_H 0.4e-3 /* s, task class #1 */
#define BENCH_WARMUP 200

static volatile double sink; /* keeps the results alive */

/* Every axis a sine of its own frequency, arms around 0.3 rad (reachable, shaft in range). */
static int joint(void *ctx, double t, double th[4], double dth[4], double ddth[4])
{
    int i;
    (void)ctx;
    for (i = 0; i < 4; i++) {
        double w = 3.0 + i, a = i < 3 ? 0.3 : 1.0, s = sin(w * t), c = cos(w * t);
        th[i] = (i < 3 ? 0.3 : 0.0) + a * s;
        dth[i] = a * w * c;
        ddth[i] = -a * w * w * s;
    }
    return 0;
}

static void start(const RobotParameter *P, DynModelState *s)
{
    double th[4], dth[4], ddth[4];
    joint(NULL, 0.0, th, dth, ddth);
    if (dynmodel_initial(P, s, th, dth, ddth, NULL) != DYNMODEL_OK) {
        fprintf(stderr, "bench_dynmodel: Initial failed\n");
        exit(1);
    }
}

/* The inputs of cycle k (computed outside the collected function). */
typedef struct Inputs {
    double th[4], dth[4], ddth[4];
} Inputs;

static Inputs *make_inputs(long n)
{
    Inputs *in = malloc((size_t)n * sizeof(*in));
    long k;
    if (!in)
        exit(1);
    for (k = 0; k < n; k++)
        joint(NULL, k * BENCH_H, in[k].th, in[k].dth, in[k].ddth);
    return in;
}

static void run_model(const RobotParameter *P, int model, int three_iterations, long n)
{
    DynModelConfig c;
    DynModelState s;
    DynModelOutput o;
    Inputs *in = make_inputs(n);
    long k;
    dynmodel_config_default(&c, BENCH_H);
    if (three_iterations)
        c.contol = 1e-300; /* never reached: every cycle does CONITER = 3 iterations */
    start(P, &s);
    for (k = 0; k < n; k++) {
        DynModelStatus r;
        if (three_iterations)
            s.p[0] += 1e-3; /* a 1 mm disturbance: Newton needs all three iterations */
        r = model == 1
            ? dynmodel1_cycle(P, &c, &s, in[k].th, in[k].dth, in[k].ddth, &o)
            : dynmodel2_cycle(P, &c, &s, in[k].th, in[k].dth, in[k].ddth, &o);
        if (r != DYNMODEL_OK && r != DYNMODEL_NOT_CONVERGED) {
            fprintf(stderr, "bench_dynmodel: %s at cycle %ld\n", dynmodel_status_str(r), k);
            exit(1);
        }
        if (three_iterations && o.iterations != 3) {
            fprintf(stderr, "bench_dynmodel: %d iterations, expected 3\n", o.iterations);
            exit(1);
        }
        sink = o.tau[0];
    }
    free(in);
}

static void run_model1(const RobotParameter *P, long n) { run_model(P, 1, 0, n); }
static void run_model2_3(const RobotParameter *P, long n) { run_model(P, 2, 1, n); }
static void run_model2(const RobotParameter *P, long n) { run_model(P, 2, 0, n); }

static void run_exact(const RobotParameter *P, long n)
{
    Inputs *in = make_inputs(n);
    double tau[4];
    long k;
    for (k = 0; k < n; k++)
        if (dyn_inverse_dynamics(P, in[k].th, in[k].dth, in[k].ddth, 0, tau) == DYN_OK)
            sink = tau[0];
    free(in);
}

/* The collected part of the IDA cases: n cycles of a warmed-up integrator (extern so that
 * the compiler keeps it a function callgrind can toggle on). */
void bench_ida_cycles(IdaReference *r, long k0, long n);
static long ida_max_residuals; /* most residual evaluations one cycle needed */

void bench_ida_cycles(IdaReference *r, long k0, long n)
{
    DynModelOutput o;
    long k;
    for (k = k0; k < k0 + n; k++) {
        long before = ida_reference_residual_calls(r);
        if (ida_reference_advance(r, (k + 1) * BENCH_H, &o, NULL, NULL) != 0) {
            fprintf(stderr, "bench_dynmodel: IDA failed at cycle %ld\n", k);
            exit(1);
        }
        if (ida_reference_residual_calls(r) - before > ida_max_residuals)
            ida_max_residuals = ida_reference_residual_calls(r) - before;
        sink = o.tau[0];
    }
}

static void run_ida(const RobotParameter *P, long n, double rtol, double atol,
                    double hmax)
{
    IdaReferenceConfig c;
    DynModelState s;
    IdaReference *r;
    DynModelOutput o;
    long k;
    ida_reference_config_default(&c);
    c.rtol = rtol;
    c.atol_p = atol;
    c.hmax = hmax;
    start(P, &s);
    r = ida_reference_create(P, joint, NULL, 0.0, s.p, s.dp, &c);
    if (!r)
        exit(1);
    for (k = 0; k < BENCH_WARMUP; k++) /* warm-up, outside the collected function */
        if (ida_reference_advance(r, (k + 1) * BENCH_H, &o, NULL, NULL) != 0)
            exit(1);
    bench_ida_cycles(r, BENCH_WARMUP, n);
    fprintf(stderr, "bench_dynmodel: IDA %ld steps, %ld residuals over %ld cycles, at most "
            "%ld residuals in one measured cycle\n", ida_reference_steps(r),
            ida_reference_residual_calls(r), BENCH_WARMUP + n, ida_max_residuals);
    ida_reference_destroy(r);
}

static void run_ida_tight(const RobotParameter *P, long n)
{
    IdaReferenceConfig c;
    ida_reference_config_default(&c);
    run_ida(P, n, c.rtol, c.atol_p, 0.0);
}

static void run_ida_loose(const RobotParameter *P, long n) { run_ida(P, n, 1e-6, 1e-8, 0.0); }

/* At least one BDF step per cycle, as a fixed-rate integrator would take. */
static void run_ida_step(const RobotParameter *P, long n)
{
    IdaReferenceConfig c;
    ida_reference_config_default(&c);
    run_ida(P, n, c.rtol, c.atol_p, BENCH_H);
}

typedef struct BenchCase {
    const char *name;     /* command-line name */
    const char *function; /* what callgrind collects */
    void (*run)(const RobotParameter *P, long n);
} BenchCase;

static const BenchCase cases[] = {
    {"exact", "dyn_inverse_dynamics", run_exact},
    {"dynmodel1", "dynmodel1_cycle", run_model1},
    {"dynmodel2-3iter", "dynmodel2_cycle", run_model2_3},
    {"dynmodel2", "dynmodel2_cycle", run_model2},
    {"ida-tight", "bench_ida_cycles", run_ida_tight},
    {"ida-1e-6", "bench_ida_cycles", run_ida_loose},
    {"ida-hmax", "bench_ida_cycles", run_ida_step},
};

int main(int argc, char **argv)
{
    RobotParameter P;
    size_t i;
    long n = argc > 2 ? atol(argv[2]) : 1000;
    if (argc < 2 || strcmp(argv[1], "--list") == 0) {
        for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++)
            printf("%s %s\n", cases[i].name, cases[i].function);
        return argc < 2;
    }
    robot_param_default(&P);
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++)
        if (strcmp(argv[1], cases[i].name) == 0) {
            cases[i].run(&P, n);
            return 0;
        }
    fprintf(stderr, "bench_dynmodel: unknown case '%s'\n", argv[1]);
    return 1;
}
