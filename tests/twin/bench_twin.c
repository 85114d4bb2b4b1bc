/* bench_twin.c -- the twin's cost per bus cycle (`make bench`, target bench-twin): host time
 * of twin_bus_cycle (four drives x 8 current samples + 8 plant steps of 50 us) over scenarios
 * the PLC will run: four axes holding home (they stick), holding without Coulomb friction (the
 * drives carry the weight), and all four axes following a sine (the plant integrates every
 * step). Printed against the 400 us bus cycle, not asserted (a figure of this host).
 * `bench_twin SCENARIO CYCLES` runs one scenario only (for callgrind
 * --toggle-collect=twin_bus_cycle: instructions per bus cycle). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "twin/twin.h"

#define TWO_PI 6.283185307179586
enum { HOLD, HOLD_NO_COULOMB, SINE, NSCEN };
static const char *const SCEN_NAME[NSCEN] = {"hold", "hold-no-coulomb", "sine"};

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e6 + 1e-3 * (double)ts.tv_nsec;
}

/* Runs `cycles` bus cycles of scenario s; mean and max host us per bus cycle. */
static int run(int s, long cycles, double *mean_us, double *max_us)
{
    static Twin tw;
    DriveParamSet dp;
    PlantParams pp;
    ParseError err;
    char text[PARSE_ERROR_TEXT_MAX];
    const double home[4] = {0, 0, 0, 0};
    if (drive_params_load("twin/acopos.params", &dp, &err) != 0) {
        fprintf(stderr, "bench_twin: %s\n", parse_error_text(&err, text, sizeof text));
        return -1;
    }
    plant_params_default(&pp);
    for (int i = 0; i < DRIVE_AXES; i++)
        pp.torque_constant[i] = dp.axis[i].torque_constant;
    if (s == HOLD_NO_COULOMB)
        pp.robot.FrictionCoulomb = 0;
    if (twin_init(&tw, &dp, &pp, home, &err) != 0) {
        fprintf(stderr, "bench_twin: %s\n", parse_error_text(&err, text, sizeof text));
        return -1;
    }
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus st[DRIVE_AXES];
    memset(cmd, 0, sizeof cmd);
    twin_bus_cycle(&tw, cmd, st);
    double s0[DRIVE_AXES];
    for (int i = 0; i < DRIVE_AXES; i++) {
        s0[i] = st[i].s_act;
        cmd[i].s_set = s0[i];
        cmd[i].control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE;
    }
    double sum = 0, worst = 0;
    for (long c = 0; c < cycles; c++) {
        if (s == SINE && c > 200) /* after the brakes opened: 1 rad motor side at 1 Hz */
            for (int i = 0; i < DRIVE_AXES; i++)
                cmd[i].s_set = s0[i] + 1.0 * sin(TWO_PI * (double)(c - 200) * 400e-6);
        double t0 = now_us();
        twin_bus_cycle(&tw, cmd, st);
        double dt = now_us() - t0;
        sum += dt;
        if (dt > worst)
            worst = dt;
    }
    for (int i = 0; i < DRIVE_AXES; i++)
        if (st[i].status & DRIVE_ST_FAULT)
            fprintf(stderr, "bench_twin: %s: axis %d faulted (error %d)\n", SCEN_NAME[s], i + 1,
                    st[i].error_id);
    twin_free(&tw);
    *mean_us = sum / (double)cycles;
    *max_us = worst;
    return 0;
}

int main(int argc, char **argv)
{
    long cycles = argc > 2 ? atol(argv[2]) : 25000; /* 10 s of bus cycles */
    int first = 0, last = NSCEN - 1;
    if (argc > 1) {
        for (first = 0; first < NSCEN && strcmp(argv[1], SCEN_NAME[first]) != 0; first++)
            ;
        if (first == NSCEN || cycles <= 0) {
            fprintf(stderr, "usage: bench_twin [hold|hold-no-coulomb|sine [CYCLES]]\n");
            return 1;
        }
        last = first;
    }
    printf("twin: host time per bus cycle (4 drives x 8 samples + 8 plant steps), budget 400 us\n");
    for (int s = first; s <= last; s++) {
        double mean, max;
        if (run(s, cycles, &mean, &max) != 0)
            return 1;
        printf("  %-16s %7ld cycles  mean %8.2f us  max %8.2f us  = %5.1f %% / %5.1f %% of 400 us\n",
               SCEN_NAME[s], cycles, mean, max, mean / 4.0, max / 4.0);
    }
    return 0;
}
