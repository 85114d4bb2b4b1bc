/* soak_run.c -- one soak run: the task table's application on the twin, the emulated
 * X20CP1486 timeline, and at every bus instant (plc_runtime_set_between: deterministic, on the
 * emulator's thread) the invariants (soak_check.h) and then the operator: one command at a
 * time through Main1's handshake, parameter sets as transactions, faults injected (drive
 * encoder faults in the twin, cycle-time violations through the table's [fault] entries, armed
 * one cycle ahead), service mode reset as an operator would (plc_client_service_reset). */
#include "drive/drive_frame_types.h"
#include "tests/soak/soak.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "plc_runtime/plc_app.h"
#include "plc_runtime/plc_client.h"
#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_runtime.h"
#include "twin/twin.h"
#include "tasks/app_params.h"
#include "tasks/main/error_interface.h"
#include "tasks/main/state_machine.h"
#include "tasks/model_interface.h"
#include "tests/soak/soak_check.h"
#include "tests/soak/soak_gen.h"
#include "tests/soak/soak_heap.h"
#include "tests/support/fk_bound.h"

#ifndef SOAK_DEFAULT_CONFIG
#define SOAK_DEFAULT_CONFIG "tasks/tasks.cfg"
#endif

#define T_BUS_NS 400000LL
#define T_BUS 4e-4                     /* s */
#define PER_S 2500                     /* bus instants per second */
#define WARMUP_S 10.0                  /* s: the heap's reference after this */
#define FAULT_MEAN_S 20.0              /* s of motion between injected faults (mean) */
#define OVERRUN_C1_NS 900000           /* ns: > class #1's budget (0.4 + 0.4 ms) on its own */
#define OVERRUN_C3_NS 7000000          /* ns: > class #3's budget (3.2 + 3.2 ms) on its own */
#define ENCODER_MAX_CYCLES 25          /* bus cycles a resolver fault lasts, at most */
#define HOME_POSE_RAD 2e-5             /* rad arm: "in the home pose" for a resolver fault
                                        * (4.6 resolver counts, 65536 a motor turn, gear 22,
                                        * ~7e-6 m at the TCP); the restart restores the count
                                        * wherever the arm stands, this keeps the faults where
                                        * the stop ramps have ended (docs/history.md, the soak, item 9) */

/* Bounds in bus instants (tests/soak/README.md derives each). */
#define ANSWER_BOUND 1                 /* the class-#1 cycle released at the write answers it,
                                        * its reply is read at the next instant */
#define ANSWER_BOUND_PARAM ((uint64_t)(APP_PARAM_CHECK_TIMEOUT_S * PER_S) + 1)
#define ANSWER_BOUND_FF ((uint64_t)(MAIN1_FF_WRITE_TIMEOUT_S * PER_S) + 2) /* FF_SOURCE: the
                                        * drives confirm or the timeout refuses, read next */
#define ANSWER_BOUND_RESET ((uint64_t)(MAIN1_RESET_WAIT_S * PER_S) + 2) /* RESET while an
                                        * axis stops: answered once they stand, or refused */
#define MOTORS_ON_BOUND (1 * PER_S)    /* MOTORS_ON accepted -> motors_on (8.3 order, 1 s) */
#define RESET_BOUND 2                  /* RESET accepted -> STATE_ERROR left */
#define STOP_BOUND (1 * PER_S)         /* STOP accepted -> STATE_WAIT: the longest ramp
                                        * 15 v / (8 acc) = 0.94 s of a line jog */
#define DETECT_BOUND 26                /* a fault injected -> ErrorHandling latched a stop, in
                                        * instants class #1 runs: a resolver fault's round trip
                                        * is 4 bus cycles (twin.h); a class-#3 overrun is seen at
                                        * its deadline, <= 3.2 + 6.4 ms = 24 instants after it was
                                        * armed; the safe stop is listed in the first class-#1
                                        * cycle after the service-mode reset */
#define RECOVER_BOUND (3 * PER_S)      /* a fault injected -> motors on, no error: the
                                        * operator's delays (<= 0.2 + 0.05 + 0.5 + 0.5 s) and
                                        * the 8.3 restart (<= 1 s) */

typedef struct Pending {
    uint32_t counter;                  /* 0: none */
    uint64_t since;                    /* instant it was written */
    SoakAction act;
    int state_at_send;
} Pending;

typedef struct Soak {
    SoakOptions o;
    SoakStats *st;
    SoakCheck chk;
    SoakRng rng;
    PlcRuntime *rt;
    Twin *tw;
    int pv_cmd, pv_prq, pv_reply, pv_status, pv_estatus, pv_param, pv_dst[DRIVE_AXES];
    uint32_t counter, prq_counter;
    Pending pend;
    RobotParameter base;               /* the true robot: what valid sets vary */
    ModelParamSet param_before;
    uint64_t instant;                  /* bus instants seen */
    uint64_t idle_until;
    /* faults */
    int fault_c1[PLC_MAX_CLASS_PROGRAMS], nfault_c1, fault_c3; /* cfg.fault indices (-1) */
    int armed;                         /* a [fault] entry armed, -1: none */
    int next_kind;                     /* SOAK_FAULT_* of the next fault */
    uint64_t next_fault;
    int fault_open;                    /* injected, not yet recovered */
    uint64_t fault_at, fault_age;      /* fault_age: instants with class #1 running since */
    int fault_detected;
    uint32_t stops_at_fault;
    int enc_axis;                      /* -1: none */
    uint64_t enc_clear;
    /* service mode */
    uint64_t service_seen, service_reset_at;
    /* the operator's reactions */
    uint64_t react_at;                 /* a reaction (RESET, MOTORS_ON) waits until here */
    int reacting;
    uint64_t reset_accepted, motors_on_accepted, stop_accepted;
    /* the state machine */
    int jog_back;                      /* this line jog brings the robot back inside */
    double dbg_from, dbg_to;           /* s: the plant and status every instant (stderr) */
    int state, motion;                 /* motion: 0 none, 1 move, 2 line, 3 circle */
    uint64_t state_since, line_stop_at, move_end;
    uint64_t state_bound[7];
    uint32_t stops_seen;
    int stop_reaction;                 /* a stop of the drives runs (quick stop / MC_Stop) */
    double stop_allow_m;               /* the TCP allowance while it runs */
    int ramp_seen;                     /* the bus master's common ramp runs (service mode) */
    int ws_watch, ws_expect;           /* an accepted path in its check; the operator's verdict */
    const char *ws_what;
    long long heap_ref;
    int heap_started;
    double next_progress;
} Soak;

static Soak S;

static uint64_t secs(double s)
{
    return (uint64_t)ceil(s * PER_S);
}

/* --- the state machine's legitimate durations (from the generator's own ranges) --------- */

static void state_bounds(void)
{
    /* the longest path the operator commands: a target 0.2 m beyond the cylinder's far side
     * (soak_gen.c point_out), < 1.3 m, at the lowest acceleration */
    double tf_max = soak_move_tf(1.3, SOAK_ACC_MIN);
    uint64_t pts = (uint64_t)ceil(tf_max / T_BUS) + 3;
    S.state_bound[STATE_WAIT] = UINT64_MAX;
    /* points a cycle: the budget's units over a point's (the point test and its safe stop) */
    uint64_t unit = 1 + PATH_WS_STOP_UNITS, per = (MAIN_WS_BUDGET + unit - 1) / unit;
    S.state_bound[STATE_CHECK_WORKSPACE] = (pts + per - 1) / per + 2;
    S.state_bound[STATE_MOVING] = secs(tf_max) + 2;
    S.state_bound[STATE_STOPPING] = secs(tf_max) + 2;
    /* one cycle; two when a speed change is taken in the cycle that leaves it (the command
     * is taken after the step, tasks/README.md), one command at a time */
    S.state_bound[STATE_REF_CHANGE] = 2;
    /* a line jog crosses the cylinder's diagonal (0.954 m) at the lowest speed, with a start
     * and a stop ramp of at most 15 v_max / (8 acc_min) each (the quintic's) */
    double diag = hypot(2 * S.base.WorkspaceRadius, S.base.WorkspaceYMax - S.base.WorkspaceYMin);
    S.state_bound[STATE_JOGGING] =
        secs(diag / SOAK_JOG_V_MIN + 2 * 15.0 * SOAK_JOG_V_MAX / (8.0 * SOAK_JOG_ACC_MIN)) + 2;
    S.state_bound[STATE_ERROR] = UINT64_MAX;   /* the operator's reset decides: RESET_BOUND */
}

/* --- the handshake ----------------------------------------------------------------------- */

static int send(const SoakAction *a)
{
    PlcTx tx;
    MainCommand c = a->cmd;
    if (a->kind == ACT_PARAM)
        c = (MainCommand){.code = CMD_PARAM_SET};
    c.counter = ++S.counter;
    if (plc_client_begin(S.rt, &tx) != PLC_OK)
        return -1;
    int ok = 1;
    if (a->kind == ACT_PARAM) {   /* the set, then the command, in one transaction */
        AppParamRequest rq = {.counter = ++S.prq_counter, .P = a->P};
        ok &= plc_client_tx_write(&tx, S.pv_prq, &app_param_request_type, &rq) == PLC_OK;
    }
    ok &= plc_client_tx_write(&tx, S.pv_cmd, &main_command_type, &c) == PLC_OK;
    if (!ok) {
        plc_client_abort(&tx);
        return -1;
    }
    if (plc_client_commit(&tx) != PLC_OK)
        return -1;
    int code = c.code >= 0 && c.code < SOAK_CODES ? c.code : 0;
    S.st->sent[code]++;
    S.st->commands++;
    S.st->meant_invalid += a->must_refuse || (a->kind == ACT_PARAM && !a->param_valid);
    S.st->ws_meant += a->ws_invalid != 0;
    S.pend = (Pending){c.counter, S.instant, *a, S.state};
    if (S.o.trace)
        fprintf(stderr, "%10.4f s  %-28s code %2d  target (%.4f %.4f %.4f) dir (%.3f %.3f %.3f) "
                "centre (%.4f %.4f) speed %.4g acc %.4g ff %d\n", (double)S.instant * T_BUS,
                a->what, c.code, c.target[0], c.target[1], c.target[2], c.dir[0], c.dir[1],
                c.dir[2], c.centre[0], c.centre[2], c.speed, c.acc, c.ff);
    return 0;
}

static void answered(const MainReply *rp, const MainStatus *ms, const ModelParamSet *param,
                     int64_t t)
{
    Pending *p = &S.pend;
    int code = p->act.kind == ACT_PARAM ? CMD_PARAM_SET : p->act.cmd.code;
    int ci = code >= 0 && code < SOAK_CODES ? code : 0;
    uint64_t dt = S.instant - p->since;
    S.st->answered++;
    if (S.o.trace)
        fprintf(stderr, "%10.4f s    -> %s %s\n", (double)S.instant * T_BUS,
                rp->accepted ? "accepted" : "refused:", rp->reason);
    if (rp->accepted)
        S.st->accepted[ci]++;
    else
        S.st->refused[ci]++;
    if (code == CMD_PARAM_SET) {
        if (dt > S.st->max_answer_cycles_param)
            S.st->max_answer_cycles_param = dt;
    } else if (dt > S.st->max_answer_cycles) {
        S.st->max_answer_cycles = dt;
    }
    int must_refuse = p->act.must_refuse || (p->act.kind == ACT_PARAM && !p->act.param_valid);
    if (must_refuse && rp->accepted)
        soak_violation(S.st, t, "%s (code %d) accepted; it must be refused", p->act.what, code);
    else if (must_refuse)
        S.st->invalid_refused++;
    if (p->act.kind == ACT_PARAM) {
        int same = param->generation == S.param_before.generation &&
                   memcmp(&param->P, &S.param_before.P, sizeof param->P) == 0;
        if (rp->accepted) {
            S.st->params_applied++;
            if (param->generation != S.param_before.generation + 1 ||
                memcmp(&param->P, &p->act.P, sizeof param->P) != 0)
                soak_violation(S.st, t, "%s accepted but Main1.param is not the set sent "
                               "(generation %u, was %u)", p->act.what, param->generation,
                               S.param_before.generation);
        } else {
            S.st->params_refused++;
            if (!same)
                soak_violation(S.st, t, "%s refused (%s) but Main1.param changed", p->act.what,
                               rp->reason);
            /* a fault the soak injected stopped the robot (STATE_ERROR) while the set waited
             * for ParamCheck: "parameter set: the robot left the rest" is then the answer the
             * application owes (seed 3, fault mean 3 s: a resolver fault one instant before
             * the set, 54.1988 s) */
            if (p->act.param_valid && p->state_at_send == STATE_WAIT &&
                !(S.fault_open && ms->error))
                soak_violation(S.st, t, "%s is valid, sent at rest, and was refused: %s",
                               p->act.what, rp->reason);
        }
    }
    if (rp->accepted) {
        if (code == CMD_RESET)
            S.reset_accepted = S.instant;
        if (code == CMD_MOTORS_ON)
            S.motors_on_accepted = S.instant;
        if (code == CMD_STOP && ms->state != STATE_WAIT) {
            S.stop_accepted = S.instant;
            S.st->stops_commanded++;
        }
        if (code == CMD_MOVE || code == CMD_HOME || code == CMD_JOG_CIRCLE) {
            S.ws_watch = 1;   /* check_states compares the check's verdict with ws_invalid */
            S.ws_expect = p->act.ws_invalid;
            S.ws_what = p->act.what;
        }
        if (code == CMD_MOVE || code == CMD_HOME)
            S.motion = 1;
        if (code == CMD_JOG_LINE) {
            S.motion = 2;   /* the operator stops it within 0.1 .. 3 s, unless it stops itself */
            S.jog_back = strcmp(p->act.what, "jog back into the workspace") == 0;
            double stop_s = soak_uniform(&S.rng, 0.1, 3.0);
            S.line_stop_at = S.instant + (S.jog_back ? secs(0.2) : secs(stop_s));
        }
        if (code == CMD_JOG_CIRCLE)
            S.motion = 3;
    }
    p->counter = 0;
}

/* --- faults ------------------------------------------------------------------------------ */

static void disarm(void)
{
    if (S.armed >= 0) {
        S.rt->cfg.fault[S.armed].first = S.rt->cfg.fault[S.armed].last = 0;
        S.armed = -1;
    }
}

/* Arms fault entry f on its class's next release at or after t (cycles are numbered on the
 * grid: the release at n T is cycle n + 1, also after a service-mode reset). */
static void arm(int f, int64_t t)
{
    int c = S.rt->cfg.program[S.rt->cfg.fault[f].program].class_index;
    int64_t T = S.rt->cfg.cls[c].cycle_ns;
    uint64_t n = (uint64_t)((t + T - 1) / T);
    S.rt->cfg.fault[f].first = S.rt->cfg.fault[f].last = n + 1;
    S.armed = f;
}

static void inject(int64_t t)
{
    if (S.next_kind == SOAK_FAULT_OVERRUN) {
        arm(S.fault_c1[(int)(soak_u01(&S.rng) * S.nfault_c1)], t);
        S.st->faults[SOAK_FAULT_OVERRUN]++;
    } else if (S.next_kind == SOAK_FAULT_OVERRUN_C3) {
        arm(S.fault_c3, t);
        S.st->faults[SOAK_FAULT_OVERRUN_C3]++;
    } else {
        S.enc_axis = (int)(soak_u01(&S.rng) * DRIVE_AXES);
        S.enc_clear = S.instant + 1 + (uint64_t)(soak_u01(&S.rng) * ENCODER_MAX_CYCLES);
        twin_set_encoder_fault(S.tw, S.enc_axis, 1);
        S.st->faults[SOAK_FAULT_ENCODER]++;
    }
    S.fault_open = 1;
    S.fault_at = S.instant;
    S.fault_age = 0;
    S.fault_detected = 0;
    S.stops_at_fault = S.stops_seen;
    if (S.o.trace)
        fprintf(stderr, "%10.4f s  fault: %s\n", (double)S.instant * T_BUS,
                S.enc_axis >= 0 ? "encoder" : S.armed == S.fault_c3 ? "class-#3 overrun"
                                                                    : "class-#1 overrun");
}

/* The next fault: when (exponential, mean FAULT_MEAN_S) and which. Overruns are injected
 * while the robot moves; a resolver fault at rest in the home pose (robot_at_home): it loses
 * the drive's reference, which the restart restores (restore position, acopos_drive.h) only
 * if the motor turned less than a quarter turn unseen; during a move it turns more, and only
 * an operator's hand could bring the robot home (docs/history.md, the soak, item 9: relaxed to Main1's
 * at_home the runs showed two further findings, so the rule stays). */
static void schedule_fault(void)
{
    double mean = S.o.fault_mean_s > 0 ? S.o.fault_mean_s : FAULT_MEAN_S;
    S.next_fault = S.instant + secs(-mean * log(1.0 - soak_u01(&S.rng)));
    double u = soak_u01(&S.rng);
    S.next_kind = u < 0.45 && S.nfault_c1 > 0 ? SOAK_FAULT_OVERRUN
                  : u < 0.65 && S.fault_c3 >= 0 ? SOAK_FAULT_OVERRUN_C3 : SOAK_FAULT_ENCODER;
}

/* --- the invariants of the state machines ------------------------------------------------ */

static void check_states(const MainStatus *ms, const ErrorStatus *es, int64_t t)
{
    int s = ms->state;
    if (s < 0 || s > STATE_ERROR) {
        soak_violation(S.st, t, "Main1 in an unknown state %d", s);
        return;
    }
    if (s != S.state) {
        if ((s == STATE_MOVING || s == STATE_JOGGING) && S.state != STATE_MOVING &&
            S.state != STATE_JOGGING && S.state != STATE_REF_CHANGE)
            S.st->motions++;
        if (S.o.trace)
            fprintf(stderr, "%10.4f s    state %s -> %s %s\n", (double)S.instant * T_BUS,
                    main_state_name(S.state), main_state_name(s), ms->message);
        if (S.state == STATE_CHECK_WORKSPACE && S.ws_watch) {
            /* the check's verdict against the operator's own (soak_stop.h, point_out): a STOP
             * or a fault during the check decides nothing */
            int passed = s == STATE_MOVING || s == STATE_REF_CHANGE;
            int refused = s == STATE_WAIT && ms->refused;
            S.st->ws_refusals += refused;
            if (passed && S.ws_expect)
                soak_violation(S.st, t, "%s passed the workspace check; it must be refused",
                               S.ws_what);
            else if (refused && !S.ws_expect)
                soak_violation(S.st, t, "%s refused by the workspace check (%s); the operator "
                               "predicts it inside", S.ws_what, ms->message);
            S.ws_watch = 0;
        }
        S.state = s;
        S.state_since = S.instant;
    }
    uint64_t in = S.instant - S.state_since + 1;
    if (in > S.st->max_state_cycles[s])
        S.st->max_state_cycles[s] = in;
    if (in > S.state_bound[s])
        soak_violation(S.st, t, "Main1 %llu instants in %s (bound %llu)", (unsigned long long)in,
                       main_state_name(s), (unsigned long long)S.state_bound[s]);
    if (S.stop_accepted && s != STATE_WAIT && s != STATE_ERROR &&
        S.instant - S.stop_accepted > STOP_BOUND)
        soak_violation(S.st, t, "STOP accepted %llu instants ago, Main1 still in %s",
                       (unsigned long long)(S.instant - S.stop_accepted), main_state_name(s));
    if (s == STATE_WAIT || s == STATE_ERROR)
        S.stop_accepted = 0;
    if (S.reset_accepted && s == STATE_ERROR && !es->stop) {
        if (S.instant - S.reset_accepted > RESET_BOUND)
            soak_violation(S.st, t, "RESET accepted %llu instants ago, Main1 still in STATE_ERROR",
                           (unsigned long long)(S.instant - S.reset_accepted));
    }
    if (S.motors_on_accepted && !ms->motors_on && !ms->error &&
        S.instant - S.motors_on_accepted > MOTORS_ON_BOUND)
        soak_violation(S.st, t, "MOTORS_ON accepted %llu instants ago, motors not on: %s",
                       (unsigned long long)(S.instant - S.motors_on_accepted), ms->message);
    if (ms->motors_on || ms->error)
        S.motors_on_accepted = 0;
    /* every stop ErrorHandling latches has a cause the operator injected */
    if (es->stops != S.stops_seen) {
        S.st->error_stops += es->stops - S.stops_seen;
        S.stops_seen = es->stops;
        if (!S.fault_open) {
            S.st->unprompted_stops++;
            soak_violation(S.st, t, "ErrorHandling stopped the axes with no fault injected: "
                           "code %d, %s", es->code, es->text);
        }
    }
    /* every injected fault is detected (a stop latched) and recovered from; the times count
     * the instants class #1 runs (not the operator's wait in service mode) */
    if (S.fault_open) {
        S.fault_age++;
        if (es->stops != S.stops_at_fault)
            S.fault_detected = 1;
        else if (S.fault_age > DETECT_BOUND)
            soak_violation(S.st, t, "an injected fault was not detected in %llu instants "
                           "(no stop latched)", (unsigned long long)DETECT_BOUND);
        if (S.fault_detected && !es->stop && ms->motors_on && !ms->error && s == STATE_WAIT &&
            S.enc_axis < 0) {
            S.fault_open = 0;
            S.st->recovered++;
        } else if (S.fault_age > RECOVER_BOUND) {
            soak_violation(S.st, t, "not recovered %llu instants after an injected fault (state "
                           "%s, motors %d): %s", (unsigned long long)S.fault_age,
                           main_state_name(s), ms->motors_on, ms->message);
            S.fault_open = 0;
        }
    }
}

/* The drives' own stop: each drive's quick stop (service mode when the bus master cannot plan its
 * ramp), ErrorHandling's MC_Stop or a resolver fault ramps every axis on its own, so the TCP
 * leaves the path. The allowance: each arm's stopping angle at its ramp, v^2 / (2 a), times
 * the TCP's largest lever (l4 + l3), summed over the arms. */
static double stop_allowance(const double dtheta[4])
{
    double sum = 0.0;
    for (int i = 0; i < 3; i++) {
        double a_arm = S.tw->dp.axis[i].quickstop_decel / S.base.GearRatio; /* rad/s^2 */
        sum += dtheta[i] * dtheta[i] / (2.0 * a_arm);
    }
    return SOAK_WS_TOL_M + sum * (S.base.l4 + S.base.l3);
}

/* The bus master's common ramp (twin/sync_stop.h), derived from its plan: the arm
 * angles run on the straight joint segment c(u) = FK(theta + u dtheta), u in [0, 1], from where
 * they are to at most the whole ramp's dtheta = v_arm T_s / 2 (the plan's set speeds). The
 * cylinder is convex, so the chord c(0) c(1) is outside it by at most its endpoints' excess, and
 * the curve is within max |c''| / 8 of its chord (x 1.2: between fk_segment_bow's 41 points);
 * plus the tracking error. Tighter than stop_allowance: its only first-order part is where the
 * ramp ends along the path's tangent (finding 8). */
static double ramp_allowance(const double theta[4])
{
    const RobotParameter *P = S.chk.plant;
    double seg[3], end[3], p0[3], p1[3];
    for (int i = 0; i < 3; i++) {
        seg[i] = S.tw->sync.v0[i] / S.base.GearRatio * S.tw->sync.t_s / 2.0;
        end[i] = theta[i] + seg[i];
    }
    double curv = fk_segment_bow(P, theta, seg, NULL, 40); /* max |c''| / 2 */
    if (curv < 0.0 || kin_forward(P, theta, p0, NULL) != KIN_OK ||
        kin_forward(P, end, p1, NULL) != KIN_OK)
        return stop_allowance((double[4]){0}); /* no FK on the segment: no bound from it */
    double chord = fmax(0.0, fmax(soak_ws_excess(P, p0), soak_ws_excess(P, p1)));
    return SOAK_WS_TOL_M + chord + 1.2 * curv / 4.0;
}

static void check_plant(const MainStatus *ms, const ErrorStatus *es, int64_t t)
{
    double th[4], dth[4], tau[4], p[3], s_m[4], w_m[4];
    plant_arm_state(S.tw->plant, th, dth);
    plant_motor_torque(S.tw->plant, tau);
    plant_motor_state(S.tw->plant, s_m, w_m);
    for (int i = 0; i < 4; i++)
        if (fabs(w_m[i]) > S.st->max_speed_rad_s)
            S.st->max_speed_rad_s = fabs(w_m[i]);
    if (S.dbg_to > 0 && (double)t * 1e-9 >= S.dbg_from && (double)t * 1e-9 <= S.dbg_to) {
        DriveStatus d[4];
        for (int i = 0; i < 4; i++)
            plc_client_read(S.rt, S.pv_dst[i], &drive_status_type, &d[i]);
        fprintf(stderr, "%.4f %s p_set %.4f %.4f %.4f v_set %.3f %.3f %.3f ", (double)t * 1e-9,
                main_state_name(ms->state), ms->p_set[0], ms->p_set[1], ms->p_set[2], ms->v_set[0],
                ms->v_set[1], ms->v_set[2]);
        fprintf(stderr, "%.4f th %.4f %.4f %.4f %.4f w_m %.2f %.2f %.2f %.2f tau %.3f %.3f %.3f %.3f "
                "st %x %x %x %x err %d %d %d %d\n", (double)t * 1e-9, th[0], th[1], th[2], th[3],
                w_m[0], w_m[1], w_m[2], w_m[3], tau[0], tau[1], tau[2], tau[3], d[0].status,
                d[1].status, d[2].status, d[3].status, d[0].error_id, d[1].error_id,
                d[2].error_id, d[3].error_id);
    }
    int stopping = plc_client_service_mode(S.rt) || es->stop || ms->error || S.enc_axis >= 0;
    if (stopping && !S.stop_reaction) {
        S.stop_allow_m = stop_allowance(dth);
        S.ramp_seen = 0;
    }
    if (stopping && !S.ramp_seen && plc_client_service_mode(S.rt) && S.tw->stop_phase == 1) {
        S.ramp_seen = 1; /* the master planned its ramp (the bus cycle after service mode came) */
        S.stop_allow_m = ramp_allowance(th);
    }
    S.stop_reaction = stopping;
    if (!stopping && S.stop_allow_m > 0.0) {   /* until the robot stands: |w| < 1 rad/s */
        int still = 1;
        for (int i = 0; i < 3; i++)
            still &= fabs(w_m[i]) < 1.0;
        if (still)
            S.stop_allow_m = 0.0;
    }
    double tol = S.stop_allow_m > 0.0 ? fmax(S.stop_allow_m, S.chk.ws_tol_m) : S.chk.ws_tol_m;
    double e = soak_check_plant(&S.chk, t, th, tau, tol, p);
    if (S.stop_allow_m > 0.0) {
        if (e > S.st->max_ws_excess_stop_m)
            S.st->max_ws_excess_stop_m = e;
    } else if (e > S.st->max_ws_excess_m) {
        S.st->max_ws_excess_m = e;
    }
}

/* --- the operator ---------------------------------------------------------------------- */

/* The robot itself at rest in the home pose, where a resolver fault is injected: Main1's
 * at_home (the axes standing within the home tolerance, 0.01 rad arm: finding 11; before, the
 * set pose, up to ~63 ms ahead of the arms, finding 9) and the plant's arms within
 * HOME_POSE_RAD of 0 and standing (|w| < 1 rad/s motor, check_plant's rule). The restart now
 * restores a lost count where the brake caught it (restore-position homing), and a RESET during
 * the other axes' stop ramps waits for them (finding 9's follow-up, tests/soak/README.md). */
static int robot_at_home(const MainStatus *ms)
{
    double th[4], dth[4], s_m[4], w_m[4];
    if (!ms->at_home)
        return 0;
    plant_arm_state(S.tw->plant, th, dth);
    plant_motor_state(S.tw->plant, s_m, w_m);
    for (int i = 0; i < 3; i++)
        if (fabs(th[i]) > HOME_POSE_RAD || fabs(w_m[i]) >= 1.0)
            return 0;
    return 1;
}

static int drives_off(void)
{
    for (int i = 0; i < 3; i++) {
        DriveStatus d;
        if (plc_client_read(S.rt, S.pv_dst[i], &drive_status_type, &d) != PLC_OK ||
            (d.status & DRIVE_ST_ENABLED))
            return 0;
    }
    return 1;
}

static void service(int64_t t)
{
    (void)t;
    if (!S.service_seen) {
        S.service_seen = S.instant;
        S.service_reset_at = 0;
    }
    /* the operator waits for the drives' quick stop to end (<= 0.5 s), then 10 .. 100 ms */
    if (!S.service_reset_at && (drives_off() || S.instant - S.service_seen > secs(0.5)))
        S.service_reset_at = S.instant + secs(soak_uniform(&S.rng, 0.01, 0.1));
    if (S.service_reset_at && S.instant >= S.service_reset_at) {
        if (plc_client_service_reset(S.rt) == PLC_OK)
            S.st->service_resets++;
        S.service_seen = 0;
        disarm();
    }
}

/* Waits a reaction time, then sends a (RESET, MOTORS_ON). */
static void react(SoakAction a, double lo_s, double hi_s)
{
    if (!S.reacting) {
        S.reacting = 1;
        S.react_at = S.instant + secs(soak_uniform(&S.rng, lo_s, hi_s));
        return;
    }
    if (S.instant >= S.react_at) {
        S.reacting = 0;
        send(&a);
    }
}

static void operate(const MainStatus *ms, int64_t t)
{
    if (S.instant < S.idle_until)
        return;
    if (ms->error || ms->refused) {
        if (S.enc_axis < 0 && S.instant - S.reset_accepted > secs(0.2))
            react((SoakAction){.kind = ACT_COMMAND, .what = "reset",
                               .cmd = {.code = CMD_RESET}}, 0.005, 0.05);
        return;
    }
    if (!ms->motors_on) {
        /* after a reset the application restarts the axes itself; else the operator */
        if (ms->state == STATE_WAIT && !S.motors_on_accepted &&
            S.instant - S.reset_accepted > secs(0.5))
            react((SoakAction){.kind = ACT_COMMAND, .what = "motors on",
                               .cmd = {.code = CMD_MOTORS_ON}}, 0.0, 0.5);
        return;
    }
    S.reacting = 0;
    if (ms->state == STATE_WAIT) {
        if (S.instant >= S.next_fault && !S.fault_open && S.next_kind == SOAK_FAULT_ENCODER &&
            robot_at_home(ms)) {
            inject(t);
            schedule_fault();
            return;
        }
        if (S.motion) {   /* a motion ended: a dwell of 0 .. 20 ms */
            S.motion = 0;
            S.idle_until = S.instant + secs(soak_uniform(&S.rng, 0.0, 0.02));
            return;
        }
        S.param_before = (ModelParamSet){0};
        plc_client_read(S.rt, S.pv_param, &model_type_param_set, &S.param_before);
        RobotParameter ws = S.param_before.P;   /* the workspace in force */
        if (S.param_before.generation == 0)
            robot_param_default(&ws);
        SoakStopRule stop = {S.tw->dp.axis[0].quickstop_decel, T_BUS};
        SoakAction a = soak_gen_at_rest(&S.rng, ms->p_set, &ws, &S.base, &stop);
        /* Main1's border stop ends inside (tests/soak/README.md, finding 4, fixed); should a
         * set pose still be outside, every move from it would be refused: the operator jogs
         * back in, 2 cm towards the cylinder's axis, stopped after 0.2 s (counted: 0 is
         * expected, the TCP invariant flags the excursion itself) */
        if (soak_ws_excess(&ws, ms->p_set) > 1e-9) {
            double c[3] = {0.0, 0.5 * (ws.WorkspaceYMin + ws.WorkspaceYMax), 0.0};
            a = (SoakAction){.kind = ACT_COMMAND, .what = "jog back into the workspace",
                             .cmd = {.code = CMD_JOG_LINE, .dir = {c[0] - ms->p_set[0],
                                     c[1] - ms->p_set[1], c[2] - ms->p_set[2]},
                                     .speed = 0.1, .acc = 5.0}};
            send(&a);
            S.st->jogs_back++;
            return;
        }
        if (a.kind == ACT_IDLE) {
            S.idle_until = S.instant + a.idle_cycles;
            return;
        }
        send(&a);
        return;
    }
    /* in motion */
    if (S.instant >= S.next_fault && !S.fault_open && S.armed < 0 &&
        S.next_kind != SOAK_FAULT_ENCODER) {
        inject(t);
        schedule_fault();
        return;
    }
    if (S.motion == 2 && S.line_stop_at && S.instant >= S.line_stop_at) {
        S.line_stop_at = 0;
        send(&(SoakAction){.kind = ACT_COMMAND, .what = "stop line jog", .cmd = {.code = CMD_STOP}});
        return;
    }
    int refuse_safe = (ms->state == STATE_MOVING && S.motion == 1 && !S.stop_accepted &&
                       S.move_end > S.instant + secs(0.01)) ||
                      (ms->state == STATE_JOGGING && S.motion == 3 && ms->phi_done < 3.14159265358979 &&
                       !S.stop_accepted);
    SoakAction a = soak_gen_in_motion(&S.rng, ms->state, S.motion == 3, refuse_safe);
    /* The operator's own rules: no new speed once it said STOP (7.2: a speed change while
     * jogging, also during the stop ramp, resumes the jog), none on a jog back */
    if (a.kind == ACT_COMMAND && a.cmd.code == CMD_JOG_SPEED && (S.stop_accepted || S.jog_back))
        return;
    if (a.kind == ACT_COMMAND)
        send(&a);
}

/* --- one bus instant ------------------------------------------------------------------- */

static void between(PlcRuntime *rt, int64_t t, void *user)
{
    (void)user;
    S.instant++;
    if (t == 0)
        return;   /* class #1 has not run yet */
    MainStatus ms;
    MainReply rp;
    ErrorStatus es;
    ModelParamSet param;
    if (plc_client_read(rt, S.pv_status, &main_status_type, &ms) != PLC_OK ||
        plc_client_read(rt, S.pv_reply, &main_reply_type, &rp) != PLC_OK ||
        plc_client_read(rt, S.pv_estatus, &error_status_type, &es) != PLC_OK ||
        plc_client_read(rt, S.pv_param, &model_type_param_set, &param) != PLC_OK) {
        soak_violation(S.st, t, "a process variable of Main1 / ErrorHandling cannot be read");
        return;
    }
    SoakStats *st = S.st;
    st->instants++;
    st->moving_instants += ms.state != STATE_WAIT && ms.state != STATE_ERROR;
    soak_check_finite(&S.chk, t);
    check_plant(&ms, &es, t);
    int svc = plc_client_service_mode(rt);
    if (!svc)
        check_states(&ms, &es, t);
    if (S.enc_axis >= 0 && S.instant >= S.enc_clear) {
        twin_set_encoder_fault(S.tw, S.enc_axis, 0);
        S.enc_axis = -1;
    }
    if (S.armed >= 0 && plc_client_violations(rt) > st->violations_runtime)
        disarm();   /* it fired */
    st->violations_runtime = plc_client_violations(rt);
    if (ms.state == STATE_MOVING && S.pend.counter == 0 && S.state_since == S.instant)
        S.move_end = S.instant + secs(S.pend.act.tf) + 1;
    if (S.pend.counter) {
        if (rp.ack_counter == S.pend.counter) {
            answered(&rp, &ms, &param, t);
        } else if (!svc) {
            uint64_t bound = S.pend.act.kind == ACT_PARAM ? ANSWER_BOUND_PARAM
                             : S.pend.act.cmd.code == CMD_FF_SOURCE ? ANSWER_BOUND_FF
                             : S.pend.act.cmd.code == CMD_RESET ? ANSWER_BOUND_RESET
                                                                : ANSWER_BOUND;
            if (S.instant - S.pend.since > bound) {
                soak_violation(st, t, "%s (counter %u) not answered in %llu instants",
                               S.pend.act.what, S.pend.counter, (unsigned long long)bound);
                S.pend.counter = 0;
            }
        }
    }
    if (svc) {   /* class #1 does not run: the bounds count only the instants it does */
        S.pend.since += S.pend.counter != 0;
        S.state_since++;
        S.stop_accepted += S.stop_accepted != 0;
        S.reset_accepted += S.reset_accepted != 0;
        S.motors_on_accepted += S.motors_on_accepted != 0;
    }
    if (svc)
        service(t);
    else if (!S.pend.counter)
        operate(&ms, t);
    /* the heap: its reference after the warm-up, then every allocation counted */
    if (!S.heap_started && t >= (int64_t)(WARMUP_S * 1e9)) {
        S.heap_started = 1;
        S.heap_ref = soak_heap_allocs();
        st->heap_bytes_warmup = soak_heap_bytes();
    }
    if (S.o.verbose && (double)t * 1e-9 >= S.next_progress) {
        S.next_progress += 60.0;
        fprintf(stderr, "soak: %.0f s virtual, %llu commands, %llu faults, %llu violations\n",
                (double)t * 1e-9, (unsigned long long)st->commands,
                (unsigned long long)(st->faults[0] + st->faults[1] + st->faults[2]),
                (unsigned long long)st->violations);
    }
}

/* --- set-up ---------------------------------------------------------------------------- */

static int add_faults(PlcConfig *cfg, SoakStats *st)
{
    S.nfault_c1 = 0;
    S.fault_c3 = -1;
    for (int c = 0; c < 3; c += 2) {   /* class #1 and #3 */
        for (int k = 0; k < cfg->cls[c].nprograms; k++) {
            if (cfg->nfaults >= PLC_MAX_FAULTS) {
                snprintf(st->error, sizeof st->error, "more than %d fault entries", PLC_MAX_FAULTS);
                return -1;
            }
            int f = cfg->nfaults++;
            cfg->fault[f] = (PlcFault){cfg->cls[c].program[k], c == 0 ? OVERRUN_C1_NS : OVERRUN_C3_NS,
                                       0, 0, 0};
            if (c == 0)
                S.fault_c1[S.nfault_c1++] = f;
            else if (S.fault_c3 < 0)
                S.fault_c3 = f;
        }
    }
    return 0;
}

static int setup(const SoakOptions *o, PlcConfig *cfg, SoakStats *st)
{
    ParseError perr;
    char text[PARSE_ERROR_TEXT_MAX], err[PLC_ERR_MAX + 128];
    plc_registry_clear();
    plc_io_registry_clear();
    if (plc_app_register() != 0 || twin_register() != PLC_OK) {
        snprintf(st->error, sizeof st->error, "cannot register the application or the twin");
        return -1;
    }
    if (plc_config_parse_file(cfg, o->config ? o->config : SOAK_DEFAULT_CONFIG, &perr) != 0) {
        snprintf(st->error, sizeof st->error, "%.900s", parse_error_text(&perr, text, sizeof text));
        return -1;
    }
    cfg->nservices = 0; /* the soak is the operator: not the table's command console */
    if (!cfg->io.defined || strcmp(cfg->io.driver, "twin") != 0 || cfg->reaction != PLC_REACT_SERVICE) {
        snprintf(st->error, sizeof st->error, "%.300s: the soak needs [io] driver = twin and "
                 "reaction = service", cfg->source);
        return -1;
    }
    if (cfg->nfaults > 0) {
        snprintf(st->error, sizeof st->error, "%.300s: the soak injects its own faults: remove "
                 "[fault]", cfg->source);
        return -1;
    }
    if (add_faults(cfg, st) != 0)
        return -1;
    S.rt = plc_runtime_create(cfg, 1, err, sizeof err);
    if (!S.rt) {
        snprintf(st->error, sizeof st->error, "%.900s", err);
        return -1;
    }
    S.rt->log_file = NULL;   /* the refusals' warnings are counted, not printed */
    S.rt->quiet = 1;
    S.pv_cmd = plc_client_declare(S.rt, MAIN1_COMMAND_PV, &main_command_type, "", 0, NULL);
    S.pv_prq = plc_client_declare(S.rt, APP_PARAM_REQUEST_PV, &app_param_request_type, "", 0, NULL);
    if (S.pv_cmd < 0 || S.pv_prq < 0 || plc_runtime_init(S.rt, err, sizeof err) != 0) {
        snprintf(st->error, sizeof st->error, "%s", S.pv_cmd < 0 || S.pv_prq < 0
                 ? "cannot declare Main1.command / Main1.param_request" : err);
        return -1;
    }
    S.pv_reply = plc_client_find(S.rt, MAIN1_REPLY_PV);
    S.pv_status = plc_client_find(S.rt, MAIN1_STATUS_PV);
    S.pv_estatus = plc_client_find(S.rt, ERROR_STATUS_PV);
    S.pv_param = plc_client_find(S.rt, MODEL_PV_PARAM);
    int ok = S.pv_reply >= 0 && S.pv_status >= 0 && S.pv_estatus >= 0 && S.pv_param >= 0;
    for (int i = 0; i < DRIVE_AXES; i++) {
        S.pv_dst[i] = plc_client_find(S.rt, drive_status_pv[i]);
        ok &= S.pv_dst[i] >= 0;
    }
    S.tw = twin_driver_instance();
    if (!ok || !S.tw) {
        snprintf(st->error, sizeof st->error, "the table runs no Main1 / ErrorHandling / twin");
        return -1;
    }
    S.base = S.tw->pp.robot;
    return 0;
}

int soak_run(const SoakOptions *o, SoakStats *st)
{
    static PlcConfig cfg;
    memset(&S, 0, sizeof S);
    memset(st, 0, sizeof *st);
    S.o = *o;
    S.st = st;
    st->seed = o->seed;
    S.rng.s = o->seed;
    S.armed = -1;
    S.enc_axis = -1;
    S.state = STATE_WAIT;
    /* SOAK_DEBUG_FROM / SOAK_DEBUG_TO (s): the status and the plant at every instant between */
    if (getenv("SOAK_DEBUG_FROM") && getenv("SOAK_DEBUG_TO")) {
        S.dbg_from = atof(getenv("SOAK_DEBUG_FROM"));
        S.dbg_to = atof(getenv("SOAK_DEBUG_TO"));
    }
    if (setup(o, &cfg, st) != 0) {
        if (S.rt) {
            plc_runtime_exit(S.rt);
            plc_runtime_destroy(S.rt);
        }
        return -1;
    }
    state_bounds();
    double Tmax = S.base.MotorTorqueMax;
    S.chk = (SoakCheck){st, S.rt, &S.tw->pp.robot,
                        o->torque_limit_nm > 0 ? o->torque_limit_nm : Tmax + SOAK_TORQUE_TOL_NM,
                        o->ws_tolerance_m != 0 ? o->ws_tolerance_m : SOAK_WS_TOL_M, 0};
    schedule_fault();
    S.next_progress = 60.0;
    st->heap_counted = soak_heap_counting();
    plc_runtime_set_between(S.rt, between, NULL);
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    PlcRunLimits lim = {0, (int64_t)(o->virtual_s * 1e9), NULL};
    plc_emulate_run(S.rt, &lim, NULL);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    st->in_flight = S.pend.counter != 0;
    st->heap_allocs_after_warmup = S.heap_started ? soak_heap_allocs() - S.heap_ref : 0;
    st->heap_bytes_end = soak_heap_bytes();
    st->wall_s = (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
    st->virtual_s = (double)S.rt->elapsed_ns * 1e-9;
    st->violations_runtime = plc_client_violations(S.rt);
    if (S.heap_started && st->heap_counted && st->heap_allocs_after_warmup != 0)
        soak_violation(st, S.rt->elapsed_ns, "%lld heap allocations after the warm-up",
                       st->heap_allocs_after_warmup);
    if (S.heap_started && st->heap_bytes_end > st->heap_bytes_warmup)
        soak_violation(st, S.rt->elapsed_ns, "heap grew from %lld to %lld bytes after the warm-up",
                       st->heap_bytes_warmup, st->heap_bytes_end);
    plc_runtime_exit(S.rt);
    plc_runtime_destroy(S.rt);
    plc_registry_clear();
    plc_io_registry_clear();
    return 0;
}
