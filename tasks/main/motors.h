/* motors.h -- Main1's motor start and stop through the axis layer (thesis 8.3; the rules
 * themselves are the axis layer's): axis 1 first (its brake signal releases axes 1-3), homed,
 * then axes 2-4, each homed, then the cyclic set values on; off in the reverse order. A step
 * that does not complete in MOTORS_STEP_TIMEOUT_S fails with the axis' own message. */
#ifndef MOTORS_H
#define MOTORS_H

#include "tasks/axis_interface.h"
#include "tasks/main/main1_interface.h"

#define MOTORS_STEP_TIMEOUT_S 1.0   /* s: power (brake 0.5 s at most) or home, per step */

typedef enum MotorsPhase {
    MOTORS_OFF = 0,
    MOTORS_FIRST,     /* axis 1: power, then home */
    MOTORS_OTHERS,    /* axes 2-4: power, then home */
    MOTORS_CYCLIC,    /* cyclic set values on, from the actual positions */
    MOTORS_ON,
    MOTORS_FAILED,    /* a step failed: off until the next command */
    MOTORS_RESTART,   /* after a reset: cyclic off, unpowered axes off (new edges), then FIRST */
    MOTORS_BY_AXIS    /* the Start motors page: the axes in `wanted` powered and homed, then
                       * CYCLIC once every bound axis is */
} MotorsPhase;

typedef struct Motors {
    MotorsPhase phase;
    double t_step;          /* s in the current step */
    int settle;             /* cycles the home edge is held */
    unsigned homing;        /* bit i: axis i was homed in this start (its restored flag is new) */
    unsigned wanted;        /* MOTORS_BY_AXIS: bit i, axis i switched on */
    char message[MAIN1_TEXT_MAX];
} Motors;

/* The requests' power/home/cyclic levels for this cycle from the phase and the axis
 * states; advances the phase. T: cycle time [s]. Returns 1 on the cycle the phase becomes
 * MOTORS_CYCLIC (the caller then takes the actual positions as set values). */
int motors_step(Motors *m, AxisRequest *const req[AXIS_COUNT], const AxisState *const st[AXIS_COUNT],
                double T);
void motors_on(Motors *m);
/* Axis i (0..3) on by itself (8.3's page): MOTORS_BY_AXIS. The caller checks the order
 * (motors_axis_order). */
void motors_axis_on(Motors *m, int i);
/* 1 if axis i may be switched on now: axis 1 first (its brake signal releases axes 1-3),
 * axes 2-4 once axis 1 is powered and homed. */
int motors_axis_order(const AxisState *const st[AXIS_COUNT], int i);
void motors_off(Motors *m);
/* After MC_Reset (Main1 takes a RESET only once no axis is stopping): MOTORS_RESTART_CYCLES
 * with the cyclic move off and the axes that lost power switched off (PLCopen wants new
 * Enable edges; an axis still powered stays on whatever refusal it shows), then the start
 * sequence again (an axis still powered and homed passes its step at once). */
#define MOTORS_RESTART_CYCLES 8
void motors_restart(Motors *m);

#endif
