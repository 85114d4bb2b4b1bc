/* motors.c -- the motor start and stop sequence of Main1 (motors.h). */
#include "tasks/main/motors.h"

#include <stdio.h>
#include <string.h>

void motors_on(Motors *m)
{
    if (m->phase == MOTORS_ON)
        return;
    m->phase = MOTORS_FIRST;
    m->t_step = 0.0;
    m->message[0] = '\0';
}

void motors_off(Motors *m)
{
    m->phase = MOTORS_OFF;
    m->t_step = 0.0;
}

void motors_restart(Motors *m)
{
    m->phase = MOTORS_RESTART;
    m->t_step = 0.0;
    m->settle = 0;
    m->message[0] = '\0';
}

static int axis_ready(const AxisState *s)
{
    return s->power_on && s->homed;
}

/* Power and home one axis: 1 when done. */
static int start_axis(AxisRequest *rq, const AxisState *s)
{
    rq->power = 1;
    rq->home = s->power_on && !s->homed;   /* high until homed: one rising edge */
    return axis_ready(s);
}

static void fail(Motors *m, int i, const AxisState *s)
{
    snprintf(m->message, sizeof m->message, "motor %d did not start: %.50s", (i + 1) % 10,
             s->error_text[0] ? s->error_text : "timeout");
    m->phase = MOTORS_FAILED;
}

int motors_step(Motors *m, AxisRequest *const req[AXIS_COUNT], const AxisState *const st[AXIS_COUNT],
                double T)
{
    int done = 1, cyclic_now = 0;
    m->t_step += T;
    switch (m->phase) {
    case MOTORS_OFF:
    case MOTORS_FAILED:
        for (int i = AXIS_COUNT - 1; i >= 0; i--) {   /* axis 1 (the brakes) last */
            int others_on = 0;
            for (int j = 1; j < AXIS_COUNT; j++)
                others_on |= st[j]->power_on;
            req[i]->cyclic = 0;
            req[i]->home = 0;
            req[i]->power = (i == 0 && others_on) ? req[i]->power : 0;
        }
        break;
    case MOTORS_RESTART:
        for (int i = 0; i < AXIS_COUNT; i++) {
            req[i]->cyclic = 0;
            req[i]->home = 0;
            req[i]->power = st[i]->power_on && !st[i]->error;
        }
        if (++m->settle >= MOTORS_RESTART_CYCLES) {
            m->phase = MOTORS_FIRST;
            m->t_step = 0.0;
        }
        break;
    case MOTORS_FIRST:
        if (!st[0]->bound)
            done = 1;
        else if (!(done = start_axis(req[0], st[0])) && (st[0]->error || m->t_step > MOTORS_STEP_TIMEOUT_S))
            fail(m, 0, st[0]);
        if (done) {
            m->phase = MOTORS_OTHERS;
            m->t_step = 0.0;
        }
        break;
    case MOTORS_OTHERS:
        for (int i = 1; i < AXIS_COUNT; i++) {
            if (!st[i]->bound)
                continue;
            if (!start_axis(req[i], st[i])) {
                done = 0;
                if (st[i]->error || m->t_step > MOTORS_STEP_TIMEOUT_S) {
                    fail(m, i, st[i]);
                    return 0;
                }
            }
        }
        if (done) {
            m->phase = MOTORS_CYCLIC;
            m->t_step = 0.0;
            cyclic_now = 1;
        }
        break;
    case MOTORS_CYCLIC:
    case MOTORS_ON:
        for (int i = 0; i < AXIS_COUNT; i++) {
            req[i]->home = 0;
            req[i]->cyclic = st[i]->bound ? 1 : 0;
            if (st[i]->bound && !st[i]->cyclic_active)
                done = 0;
        }
        if (m->phase == MOTORS_CYCLIC && done)
            m->phase = MOTORS_ON;
        else if (m->phase == MOTORS_CYCLIC && m->t_step > MOTORS_STEP_TIMEOUT_S) {
            for (int i = 0; i < AXIS_COUNT; i++)
                if (st[i]->bound && !st[i]->cyclic_active) {
                    fail(m, i, st[i]);
                    break;
                }
        }
        break;
    }
    return cyclic_now;
}
