/* bench_models.c -- calls one model N times over a sampled trajectory so that
 * `valgrind --tool=callgrind --toggle-collect=FUNCTION` counts the instructions of FUNCTION
 * alone (bench.sh divides by N). One row per model in `cases`; add rows for new models. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "robot/dynamics.h"

#define BENCH_STATES 64

typedef struct BenchState {
    double theta[4], dtheta[4], ddtheta[4];
    double c[4], s[4], p[3], pd[3], pdd[3]; /* the same state as Main1 has it */
} BenchState;

typedef struct BenchCase {
    const char *name;     /* command-line name */
    const char *function; /* what callgrind collects */
    void (*run)(const RobotParameter *P, const BenchState *s, long n);
} BenchCase;

static volatile double sink; /* keeps the calls from being optimised away */

/* p, pd, pdd of the state by the hand-written lift (0 where it fails: that call fails too). */
static void plate_state(BenchState *x)
{
    static RobotParameter P;
    DynLift L;
    int i;
    robot_param_default(&P);
    if (dyn_lift(&P, x->theta, x->dtheta, x->ddtheta, &L) != DYN_OK)
        return;
    for (i = 0; i < 3; i++) {
        x->p[i] = L.q[4 + i];
        x->pd[i] = L.qd[4 + i];
        x->pdd[i] = L.qdd[4 + i];
    }
}

/* A smooth motion through the workspace: every axis a sine of its own frequency. */
static void make_states(BenchState *s)
{
    int k, i;
    for (k = 0; k < BENCH_STATES; k++) {
        double t = 0.01 * k;
        for (i = 0; i < 4; i++) {
            double w = 3.0 + i, a = i < 3 ? 0.4 : 1.0;
            s[k].theta[i] = (i < 3 ? 0.3 : 0.0) + a * sin(w * t);
            s[k].dtheta[i] = a * w * cos(w * t);
            s[k].ddtheta[i] = -a * w * w * sin(w * t);
            s[k].c[i] = cos(s[k].theta[i]);
            s[k].s[i] = sin(s[k].theta[i]);
        }
        plate_state(&s[k]);
    }
}

static void run_exact(const RobotParameter *P, const BenchState *s, long n)
{
    long k;
    double tau[4];
    for (k = 0; k < n; k++) {
        const BenchState *x = &s[k % BENCH_STATES];
        if (dyn_inverse_dynamics(P, x->theta, x->dtheta, x->ddtheta, 0, tau) == DYN_OK)
            sink = tau[0];
    }
}

static void run_exact_friction(const RobotParameter *P, const BenchState *s, long n)
{
    long k;
    double tau[4];
    for (k = 0; k < n; k++) {
        const BenchState *x = &s[k % BENCH_STATES];
        if (dyn_inverse_dynamics(P, x->theta, x->dtheta, x->ddtheta, 1, tau) == DYN_OK)
            sink = tau[0];
    }
}

static void run_exact_at_f(const RobotParameter *P, const BenchState *s, long n, int friction)
{
    long k;
    double tau[4];
    for (k = 0; k < n; k++) {
        const BenchState *x = &s[k % BENCH_STATES];
        if (dyn_inverse_dynamics_at(P, x->c, x->s, x->dtheta, x->ddtheta, x->p, x->pd, x->pdd,
                                    friction, tau) == DYN_OK)
            sink = tau[0];
    }
}

static void run_exact_at(const RobotParameter *P, const BenchState *s, long n)
{
    run_exact_at_f(P, s, n, 0);
}

static void run_exact_at_friction(const RobotParameter *P, const BenchState *s, long n)
{
    run_exact_at_f(P, s, n, 1);
}

static void run_theta_model(const RobotParameter *P, const BenchState *s, long n)
{
    long k;
    double M[16], b[4];
    for (k = 0; k < n; k++) {
        const BenchState *x = &s[k % BENCH_STATES];
        if (dyn_theta_model(P, x->theta, x->dtheta, M, b) == DYN_OK)
            sink = b[0];
    }
}

static const BenchCase cases[] = {
    {"exact", "dyn_inverse_dynamics", run_exact},
    {"exact-friction", "dyn_inverse_dynamics", run_exact_friction},
    {"exact-at", "dyn_inverse_dynamics_at", run_exact_at},
    {"exact-at-friction", "dyn_inverse_dynamics_at", run_exact_at_friction},
    /* the two generated kernels alone (the wrappers' checks, friction excluded) */
    {"exact-kernel", "delta_exact_inverse", run_exact},
    {"exact-at-kernel", "delta_exact_inverse_at", run_exact_at},
    {"theta-model", "dyn_theta_model", run_theta_model},
};

int main(int argc, char **argv)
{
    static BenchState states[BENCH_STATES];
    RobotParameter P;
    size_t i;
    long n = argc > 2 ? atol(argv[2]) : 1000;
    if (argc < 2 || strcmp(argv[1], "--list") == 0) {
        for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++)
            printf("%s %s\n", cases[i].name, cases[i].function);
        return argc < 2;
    }
    robot_param_default(&P);
    make_states(states);
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++)
        if (strcmp(argv[1], cases[i].name) == 0) {
            cases[i].run(&P, states, n);
            return 0;
        }
    fprintf(stderr, "bench_models: unknown case '%s'\n", argv[1]);
    return 1;
}
