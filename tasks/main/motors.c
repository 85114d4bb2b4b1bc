/* motors.c -- the motor start and stop sequence of Main1 (motors.h). */
#include "tasks/main/motors.h"

#include "tasks/motion/mc_error.h"

#include <stdio.h>
#include <string.h>

void motors_on(Motors *m)
{
    if (m->phase == MOTORS_ON)
        return;
    m->phase = MOTORS_FIRST;
    m->t_step = 0.0;
    m->homing = 0;
    m->message[0] = '\0';
}

void motors_axis_on(Motors *m, int i)
{
    if (m->phase != MOTORS_BY_AXIS) {
        m->phase = MOTORS_BY_AXIS;
        m->wanted = 0;
        m->homing = 0;
        m->message[0] = '\0';
    }
    m->wanted |= 1u << i;
    m->t_step = 0.0;   /* this axis' step */
}

static int axis_ready(const AxisState *s);

int motors_axis_order(const AxisState *const st[AXIS_COUNT], int i)
{
    return i == 0 || !st[0]->bound || axis_ready(st[0]);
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
    m->homing = 0;
    m->message[0] = '\0';
}

static int axis_ready(const AxisState *s)
{
    return s->power_on && s->homed;
}

/* Power and home axis i: 1 when done. */
static int start_axis(Motors *m, int i, AxisRequest *rq, const AxisState *s)
{
    rq->power = 1;
    rq->home = s->power_on && !s->homed;   /* high until homed: one rising edge */
    if (rq->home)
        m->homing |= 1u << i;
    return axis_ready(s);
}

static void fail(Motors *m, int i, const AxisState *s)
{
    if (s->error_id == MC_ERR_RESTORE_REFUSED)   /* the robot must be brought home (8.3) */
        snprintf(m->message, sizeof m->message, "axis %d lost its reference, not restorable: "
                 "bring the robot home by hand", (i + 1) % 10);
    else
        snprintf(m->message, sizeof m->message, "motor %d did not start: %.50s", (i + 1) % 10,
                 s->error_text[0] ? s->error_text : "timeout");
    m->phase = MOTORS_FAILED;
}

/* The start is complete: say which axes had their position restored after a lost reference
 * (the others homed in it were set directly, at home). */
static void report_restored(Motors *m, const AxisState *const st[AXIS_COUNT])
{
    size_t n = 0;
    for (int i = 0; i < AXIS_COUNT; i++) {
        if (!((m->homing >> i) & 1u) || !st[i]->restored)
            continue;
        if (n == 0)
            n = (size_t)snprintf(m->message, sizeof m->message, "position restored after a lost "
                                 "reference: axis");
        if (n < sizeof m->message)
            n += (size_t)snprintf(m->message + n, sizeof m->message - n, " %d", i + 1);
    }
}

/* Power and home the bound axes of mask: 1 all of them ready, 0 not yet, -1 one failed (its
 * message set, MOTORS_FAILED). */
static int start_axes(Motors *m, unsigned mask, AxisRequest *const req[AXIS_COUNT],
                      const AxisState *const st[AXIS_COUNT])
{
    int done = 1;
    for (int i = 0; i < AXIS_COUNT; i++) {
        if (!((mask >> i) & 1u) || !st[i]->bound || start_axis(m, i, req[i], st[i]))
            continue;
        done = 0;
        if (st[i]->error || m->t_step > MOTORS_STEP_TIMEOUT_S) {
            fail(m, i, st[i]);
            return -1;
        }
    }
    return done;
}

/* Every axis powered and homed: the cyclic set values next (from the actual positions). */
static void to_cyclic(Motors *m, const AxisState *const st[AXIS_COUNT])
{
    m->phase = MOTORS_CYCLIC;
    m->t_step = 0.0;
    report_restored(m, st);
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
        /* Off only the axes that lost power (MC_Power wants a new edge). An axis still on
         * keeps it, whatever it shows: a block's refusal (1005 "stopping", 1008, ...) is
         * no lost axis, and an ErrorStop with the drive on comes back through MC_Reset to
         * Standstill. Axis 1 off would close the brakes of axes 2-3 (1105: soak seed 3). */
        for (int i = 0; i < AXIS_COUNT; i++) {
            req[i]->cyclic = 0;
            req[i]->home = 0;
            req[i]->power = st[i]->power_on;
        }
        if (++m->settle >= MOTORS_RESTART_CYCLES) {
            m->phase = MOTORS_FIRST;
            m->t_step = 0.0;
        }
        break;
    case MOTORS_FIRST:
        if (!st[0]->bound)
            done = 1;
        else if (!(done = start_axis(m, 0, req[0], st[0])) && (st[0]->error || m->t_step > MOTORS_STEP_TIMEOUT_S))
            fail(m, 0, st[0]);
        if (done) {
            m->phase = MOTORS_OTHERS;
            m->t_step = 0.0;
        }
        break;
    case MOTORS_OTHERS:
        done = start_axes(m, 0xeu, req, st);   /* axes 2-4 */
        if (done < 0)
            return 0;
        if (done) {
            to_cyclic(m, st);
            cyclic_now = 1;
        }
        break;
    case MOTORS_BY_AXIS:
        for (int i = 0; i < AXIS_COUNT; i++) {
            req[i]->cyclic = 0;
            if (!((m->wanted >> i) & 1u)) {   /* not switched on (yet) */
                req[i]->home = 0;
                req[i]->power = 0;
                done &= !st[i]->bound;
            }
        }
        int started = start_axes(m, m->wanted, req, st);
        if (started < 0)
            return 0;
        if (done && started) {
            to_cyclic(m, st);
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
