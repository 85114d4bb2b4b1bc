/* bench_plant.c -- the plant's cost per 50 us step (`make bench`, target bench-plant):
 * host time of plant_step over scenarios the twin runs (holding with brakes, holding on
 * the currents, a move of all axes, a slow reversal through stick-slip), with the solver's
 * steps and right-hand sides per step. Printed, not asserted: the twin's budget is
 * 400 us per bus cycle for 8 steps, i.e. 50 us per step at most, and 40 us the target.
 * `bench_plant SCENARIO STEPS` runs one (for callgrind --toggle-collect=plant_step). */
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <stdio.h>
#include <time.h>
#include "twin/robot_plant.h"
#include "robot/dynamics.h"

#define DT 50e-6
#define PI 3.14159265358979323846

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The currents that hold the robot at theta (exact static torques / k_t). */
static void holding_current(const PlantParams *pp, const double th[4], double cur[4])
{
    double z[4] = {0, 0, 0, 0}, tau[4];
    int i;
    dyn_inverse_dynamics(&pp->robot, th, z, z, 0, tau);
    for (i = 0; i < 4; i++)
        cur[i] = tau[i] / pp->torque_constant[i];
}

typedef enum { HOLD_BRAKES, HOLD_CURRENT, MOVE, REVERSAL } Scenario;

static void run(const char *name, Scenario sc, long n)
{
    PlantParams pp;
    RobotPlant *pl;
    PlantStats st;
    double th0[4] = {0.2, 0.3, 0.1, 0.0}, hold[4], cur[4], t0, t1, worst = 0.0;
    int brakes[4] = {0, 0, 0, 0}, i, axis;
    long k, bad = 0;
    plant_params_default(&pp);
    holding_current(&pp, th0, hold);
    pl = plant_create(&pp, th0, NULL);
    if (!pl) {
        printf("%-28s plant_create failed\n", name);
        return;
    }
    for (i = 0; i < 4; i++)
        brakes[i] = sc == HOLD_BRAKES;
    t0 = now_s();
    for (k = 0; k < n; k++) {
        double t = k * DT, s0 = now_s(), s1;
        for (i = 0; i < 4; i++) {
            cur[i] = sc == HOLD_BRAKES ? 0.0 : hold[i];
            if (sc == MOVE) /* +-0.3 N m (axis 4: 0.03) at 2 Hz about the holding torque */
                cur[i] += (i < 3 ? 0.3 : 0.03) * sin(2.0 * PI * 2.0 * t + i) / pp.torque_constant[i];
            if (sc == REVERSAL && i == 0) /* 1.5 x Coulomb at 0.5 Hz on axis 1 */
                cur[i] += 1.5 * pp.robot.FrictionCoulomb * sin(2.0 * PI * 0.5 * t) /
                          pp.torque_constant[i];
        }
        if (plant_step(pl, cur, brakes, DT, &axis) != PLANT_OK)
            bad++;
        s1 = now_s() - s0;
        if (s1 > worst)
            worst = s1;
    }
    t1 = now_s();
    plant_stats(pl, &st);
    printf("%-24s %6.2f us/step  worst %7.1f us  solver steps %4.2f/step (max %ld)  %5.2f rhs/step"
           "  stick %ld slip %ld  not-ok %ld\n",
           name, 1e6 * (t1 - t0) / (double)n, 1e6 * worst, (double)st.solver_steps / (double)n,
           st.max_solver_steps, (double)st.rhs_evals / (double)n, st.stick_events,
           st.slip_events, bad);
    plant_destroy(pl);
}

int main(int argc, char **argv)
{
    static const char *const names[] = {"hold-brakes", "hold-current", "move", "reversal"};
    static const char *const labels[] = {"hold, brakes closed", "hold on the currents",
                                         "move, 4 axes, 2 Hz", "slow reversal, axis 1"};
    int s;
    if (argc == 3) {
        for (s = 0; s < 4; s++)
            if (strcmp(argv[1], names[s]) == 0) {
                run(labels[s], (Scenario)s, atol(argv[2]));
                return 0;
            }
        fprintf(stderr, "bench_plant: unknown scenario %s\n", argv[1]);
        return 2;
    }
    if (argc == 2 && strcmp(argv[1], "--list") == 0) {
        for (s = 0; s < 4; s++)
            printf("%s\n", names[s]);
        return 0;
    }
    printf("bench_plant: plant_step of %g us, host time (budget 50 us/step, target < 40)\n",
           DT * 1e6);
    for (s = 0; s < 4; s++)
        run(labels[s], (Scenario)s, s == REVERSAL ? 40000 : 20000);
    return 0;
}
