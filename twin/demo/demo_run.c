/* demo_run.c -- one `plc demo` run: the task table's application on the emulated X20CP1486
 * timeline with the twin as its I/O driver (the real one, "twin", as `plc run` runs it), a
 * scripted operator, a runtime service that commands Main1 through its handshake
 * (main1_client.h), and an observer that measures each motion against the twin's plant (the
 * only place truth is read), the emulator's between hook. Both run at every bus instant: the
 * observer first, then the operator. */
#include "twin/demo/demo.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* With --speed under callgrind (--collect-atstart=no) only the motion windows are counted:
 * the bench's instructions per bus cycle during the moves (make bench-closed-loop). Without
 * --speed nothing is toggled, so other callgrind measurements of the demo (make bench-costs
 * toggles collection per program) are left alone. A client request is a few instructions
 * and a no-op outside valgrind. */
#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define DEMO_TOGGLE_COLLECT() CALLGRIND_TOGGLE_COLLECT
#endif
#endif
#ifndef DEMO_TOGGLE_COLLECT
#define DEMO_TOGGLE_COLLECT() ((void)0)
#endif

#include "plc_runtime/plc_client.h"
#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_iodriver.h"
#include "plc_runtime/plc_runtime.h"
#include "plc_runtime/plc_service.h"
#include "services/command/main1_client.h"
#include "twin/twin.h"
#include "robot/dynamics.h"
#include "robot/kinematics.h"
#include "robot/path_workspace.h"
#include "tasks/main/main1_interface.h"
#include "tasks/model_interface.h"

#ifndef DEMO_DEFAULT_CONFIG
#define DEMO_DEFAULT_CONFIG "tasks/tasks.cfg"
#endif

#define DEMO_DRIVER "twin"           /* the table's I/O driver, the one `plc run` runs */
#define DEMO_OPERATOR "demo_operator" /* the operator's service */
#define DEMO_RECORDER "lcm"           /* --record: the LCM recorder (services/lcm/) */
#define T_BUS 4e-4                   /* s */
#define T_BUS_NS 400000LL            /* the same in ns: the bus instants are its multiples */
#define SETTLE_CYCLES 250            /* 0.1 s at rest after a motion before "reached" */
#define REACH_TOL_M 1e-4             /* as tests/main1/test_main1_twin.c: resolver + settling */
#define SWITCHSPEED 0.5              /* m/s or rad/s: 7.2's switch between the models */

const char *const demo_moves[] = {"thesis-80", "thesis-100", "thesis-160", "thesis-circle", "tour",
                                  NULL};

/* --- the operator's script: a list of steps, one active at a time ----------------------- */

enum { K_CMD, K_MOTORS, K_IDLE, K_SETTLE, K_BEGIN, K_END };

typedef struct Step {
    int kind;
    MainCommand cmd;        /* K_CMD */
    int n;                  /* K_SETTLE: cycles; K_IDLE, K_MOTORS, K_CMD: timeout in cycles */
    int seg;                /* K_BEGIN / K_END: the segment */
} Step;

#define STEPS_MAX 64

/* What the operator tells the observer, in order: a measured motion begins, Main1 is back in
 * STATE_WAIT, the motion's figures are closed (with Main1's status then). Posted at one bus
 * instant, taken by the observer at the next one: after the bus cycle between them, whose
 * world (the plant one bus cycle on) the closing figures are of. */
enum { MARK_BEGIN, MARK_MAIN1_DONE, MARK_END };
typedef struct Mark {
    int kind;
    int seg;
    MainStatus st;          /* MARK_END: Main1's status when the operator closed the motion */
} Mark;
#define MARKS_MAX 4         /* a bus instant posts at most two (a step and the bookkeeping after it) */

typedef struct Demo {
    Twin *tw;                /* the twin driver's instance (twin_driver_instance) */
    PlcRuntime *rt;
    Main1Client main1;       /* Main1.command is the operator's */
    int pv_reply, pv_status;
    Step step[STEPS_MAX];
    int nstep, cur, k;       /* the step running and the cycles it has run */
    int done;
    volatile sig_atomic_t stop; /* the emulator polls it (coarsely) once the script is done */
    Mark mark[MARKS_MAX];
    int nmark;
    DemoResult *res;
    double target[DEMO_SEGMENTS_MAX][3];
    int measuring;           /* segment being measured, or -1 */
    int in_motion;           /* the segment's set positions still change at the drives */
    int main1_done;          /* Main1 is back in STATE_WAIT (the drives may still follow) */
    int started;             /* the segment's set positions have begun to change: the motion,
                                after Main1's workspace check (its cycles at rest not counted) */
    long motion_cycles;
    double sum_e2;           /* sum of squared TCP errors of the segment */
    double sum_ff2[DEMO_AXES];
    long nff;
    double need[DEMO_AXES];  /* the torque the plant needs at the command the drives take now */
    int need_ok;
    double s_hist[3][DEMO_AXES]; /* the set positions of the last three commands taken */
    long ncmd;
    uint64_t bus_cycles;     /* the twin's bus cycles the observer has seen */
    double snap_s[DEMO_AXES], snap_w[DEMO_AXES], snap_tau[DEMO_AXES]; /* the plant at the last
                                bus instant (motor side: rad, rad/s, N m), while measuring */
    double wall0, cpu0;      /* host wall and CPU time at the segment's begin [s] */
    int toggle_windows;      /* --speed: callgrind collects the motion windows only */
} Demo;

static Demo D;               /* the run's (one per process, as the twin driver's instance) */

static double gear(const RobotParameter *P, int i)
{
    return i < 3 ? P->GearRatio : P->GearRatioAxis4;
}

/* Host time [s], wall or this process's CPU: only for the --speed figures, never for the
 * emulated timeline. */
static double host_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void fail(Demo *d, const char *fmt, const char *a, const char *b)
{
    if (!d->res->error[0])
        snprintf(d->res->error, sizeof d->res->error, fmt, a, b);
    d->done = 1;
    d->stop = 1;
}

static void add(Demo *d, int kind, MainCommand c, int n, int seg)
{
    if (d->nstep < STEPS_MAX)
        d->step[d->nstep++] = (Step){kind, c, n, seg};
}

static void add_cmd(Demo *d, MainCommand c) { add(d, K_CMD, c, 25, 0); }

/* A measured motion: its figures are segment seg. */
static void add_motion(Demo *d, const char *name, int ff, MainCommand c, const double target[3])
{
    int seg = d->res->nseg++;
    DemoFigures *f = &d->res->seg[seg];
    snprintf(f->move, sizeof f->move, "%s", name);
    f->ff = ff;
    memcpy(d->target[seg], target, sizeof d->target[seg]);
    add_cmd(d, (MainCommand){.code = CMD_FF_SOURCE, .ff = ff, .switchspeed = SWITCHSPEED});
    add(d, K_BEGIN, c, 0, seg);
    add_cmd(d, c);
    add(d, K_IDLE, c, 5000, seg);     /* 2 s: every reference motion is far shorter */
    add(d, K_SETTLE, c, SETTLE_CYCLES, seg);
    add(d, K_END, c, 0, seg);
}

static void add_home(Demo *d)
{
    add_cmd(d, (MainCommand){.code = CMD_HOME, .acc = 80.0});
    add(d, K_IDLE, (MainCommand){0}, 5000, -1);
    add(d, K_SETTLE, (MainCommand){0}, SETTLE_CYCLES, -1);
}

/* MODEL.md's reference moves (tests/support/reference.h has the same numbers). */
static void add_reference(Demo *d, const char *m, int ff)
{
    static const double t1[3] = {-0.1, -0.75, 0.3}, t2[3] = {0.3, -0.8, 0.0};
    static const double c0[3] = {0.0, -0.7, 0.2};   /* the circle's start: phi = 0, r = 0.2 */
    if (strcmp(m, "thesis-80") == 0)
        add_motion(d, m, ff < 0 ? MODEL_FF_DM : ff,
                   (MainCommand){.code = CMD_MOVE, .target = {t1[0], t1[1], t1[2]}, .acc = 80.0}, t1);
    else if (strcmp(m, "thesis-100") == 0)
        add_motion(d, m, ff < 0 ? MODEL_FF_EXACT : ff,
                   (MainCommand){.code = CMD_MOVE, .target = {t1[0], t1[1], t1[2]}, .acc = 100.0}, t1);
    else if (strcmp(m, "thesis-160") == 0)
        add_motion(d, m, ff < 0 ? MODEL_FF_PARAM : ff,
                   (MainCommand){.code = CMD_MOVE, .target = {t2[0], t2[1], t2[2]}, .acc = 160.0}, t2);
    else {   /* thesis-circle: to the circle's start, then one turn about (0, -0.7, 0) */
        add_cmd(d, (MainCommand){.code = CMD_MOVE, .target = {c0[0], c0[1], c0[2]}, .acc = 80.0});
        add(d, K_IDLE, (MainCommand){0}, 5000, -1);
        add(d, K_SETTLE, (MainCommand){0}, SETTLE_CYCLES, -1);
        add_motion(d, m, ff < 0 ? MODEL_FF_DM : ff,
                   (MainCommand){.code = CMD_JOG_CIRCLE, .centre = {0.0, 0.0, 0.0}, .speed = 16.0,
                                 .acc = 800.0, .profile = 0}, c0);
    }
}

static void build_script(Demo *d, const DemoOptions *o)
{
    add(d, K_SETTLE, (MainCommand){0}, 10, -1);          /* the drives report READY first */
    add_cmd(d, (MainCommand){.code = CMD_MOTORS_ON});    /* 8.3: axis 1 first, then 2-4 */
    add(d, K_MOTORS, (MainCommand){0}, 2500, -1);
    add_home(d);
    if (strcmp(o->move, "tour") != 0) {
        add_reference(d, o->move, o->ff);
        return;
    }
    static const char *const tour[] = {"thesis-80", "thesis-100", "thesis-100", "thesis-160",
                                       "thesis-circle"};
    static const int tour_ff[] = {MODEL_FF_DM, MODEL_FF_EXACT, MODEL_FF_NONE, MODEL_FF_PARAM,
                                  MODEL_FF_DM};
    for (int i = 0; i < 5; i++) {
        add_reference(d, tour[i], o->ff >= 0 ? o->ff : tour_ff[i]);
        add_home(d);
    }
}

static double norm3(const double a[3], const double b[3])
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* The plate from motor angles (motor side). 0, or -1 when FK has no answer. */
static int tcp(const Demo *d, const double s_m[DEMO_AXES], double p[3])
{
    const RobotParameter *P = &d->tw->pp.robot;
    double th[3];
    for (int i = 0; i < 3; i++)
        th[i] = s_m[i] / gear(P, i);
    return kin_forward(P, th, p, NULL) == KIN_OK ? 0 : -1;
}

/* --- the observer: bus instant t_n, once the twin has simulated [t_n, t_n+1) ------------- */

/* Bus instant t_n, seen at t_{n+1}: the plant as it was at t_n (the snapshot), the commands
 * the bus took at t_n (the twin's cmd_bus now) and the ones its drives' position loops took at
 * t_n, sent at t_{n-1} (the twin's cmd_drive now). */
static void observe(Demo *d)
{
    const RobotParameter *P = &d->tw->pp.robot;
    /* the commands taken by the bus */
    memmove(d->s_hist[0], d->s_hist[1], 2 * sizeof d->s_hist[0]);
    for (int i = 0; i < DEMO_AXES; i++) {
        d->s_hist[2][i] = d->tw->cmd_bus[i].s_set;
    }
    d->ncmd++;
    d->need_ok = 0;
    if (d->measuring < 0)
        return;
    DemoFigures *f = &d->res->seg[d->measuring];
    const double *s_m = d->snap_s, *w_m = d->snap_w, *tau = d->snap_tau;
    double s_set[DEMO_AXES], p_act[3], p_set[3];
    for (int i = 0; i < DEMO_AXES; i++) {
        s_set[i] = d->tw->cmd_drive[i].s_set;   /* what the position loops took at t_n */
        f->peak_torque_nm[i] = fmax(f->peak_torque_nm[i], fabs(tau[i]));
        f->peak_speed_rad_s[i] = fmax(f->peak_speed_rad_s[i], fabs(w_m[i]));
    }
    int still = 1;
    for (int i = 0; i < DEMO_AXES; i++)
        still &= d->s_hist[2][i] == d->s_hist[1][i];
    if (d->in_motion && d->main1_done && still) {
        d->in_motion = 0;   /* the delayed set positions (12.2) have reached the drives */
        f->wall_s = host_s() - d->wall0;
        f->cpu_s = cpu_s() - d->cpu0;
        if (d->toggle_windows)
            DEMO_TOGGLE_COLLECT();
    }
    if (!d->in_motion)
        return;            /* the rest after the motion: only the peaks above */
    if (!d->started && still)
        return;            /* the workspace check before it: at rest, not the motion's window */
    d->started = 1;
    d->motion_cycles++;
    int arm;
    if (tcp(d, s_m, p_act) != 0 || path_ws_point(P, p_act, 1, &arm) != KIN_OK)
        f->in_workspace = 0;
    if (tcp(d, s_m, p_act) == 0 && tcp(d, s_set, p_set) == 0) {
        double e = norm3(p_act, p_set);
        f->max_pos_error_m = fmax(f->max_pos_error_m, e);
        d->sum_e2 += e * e;
        f->samples++;
    }
    /* The torque the plant needs at the command before the newest, the one the drives take
     * in this bus cycle (central differences of the set positions, arm side), its own model
     * with friction; observe_feed compares it with the feed-forward the drives make of it. */
    if (d->ncmd >= 3) {
        double th[4], dth[4], ddth[4];
        for (int i = 0; i < DEMO_AXES; i++) {
            double r = gear(P, i);
            th[i] = d->s_hist[1][i] / r;
            dth[i] = (d->s_hist[2][i] - d->s_hist[0][i]) / (2 * T_BUS * r);
            ddth[i] = (d->s_hist[2][i] - 2 * d->s_hist[1][i] + d->s_hist[0][i]) / (T_BUS * T_BUS * r);
        }
        d->need_ok = dyn_inverse_dynamics(P, th, dth, ddth, 1, d->need) == DYN_OK;
    }
}

/* Bus cycle n, seen at t_{n+1}: the feed-forward torque each drive used for the command it
 * took (Fig. 6.4's torque_feed, in the status measured at the cycle's end: the torque_load it
 * carried, plus the drive's own parameter terms when they are set) against the torque
 * needed. */
static void observe_feed(Demo *d)
{
    if (!d->need_ok || d->measuring < 0)
        return;
    for (int i = 0; i < DEMO_AXES; i++) {
        double e = d->tw->st_now[i].torque_feed - d->need[i];
        d->sum_ff2[i] += e * e;
    }
    d->nff++;
}

static void begin_segment(Demo *d, int seg)
{
    DemoFigures *f = &d->res->seg[seg];
    f->in_workspace = 1;
    d->measuring = seg;
    d->in_motion = 1;
    d->started = 0;
    d->main1_done = 0;
    d->motion_cycles = 0;
    d->sum_e2 = 0;
    memset(d->sum_ff2, 0, sizeof d->sum_ff2);
    d->nff = 0;
    d->wall0 = host_s();
    d->cpu0 = cpu_s();
    if (d->toggle_windows)
        DEMO_TOGGLE_COLLECT();
}

static void end_segment(Demo *d, int seg, const MainStatus *st)
{
    DemoFigures *f = &d->res->seg[seg];
    double s_m[DEMO_AXES], w_m[DEMO_AXES], p[3];
    plant_motor_state(d->tw->plant, s_m, w_m);
    f->final_error_m = tcp(d, s_m, p) == 0 ? norm3(p, d->target[seg]) : INFINITY;
    f->reached = st->state == STATE_WAIT && !st->error && f->final_error_m < REACH_TOL_M;
    f->duration_s = (double)d->motion_cycles * T_BUS;
    f->rms_pos_error_m = f->samples ? sqrt(d->sum_e2 / (double)f->samples) : 0.0;
    for (int i = 0; i < DEMO_AXES; i++)
        f->rms_ff_error_nm[i] = d->nff ? sqrt(d->sum_ff2[i] / (double)d->nff) : 0.0;
    d->measuring = -1;
}

/* The observer at bus instant t_ns (a poll of plc_service.h's shape), reading the twin only:
 * it measures the instant before and its bus cycle (once the twin has run it), takes the
 * operator's marks of the instant before in their order, then keeps the plant as it is now
 * for the next poll. */
static void demo_observer_poll(PlcRuntime *rt, int64_t t_ns, void *user)
{
    (void)rt, (void)t_ns;
    Demo *d = user;
    if (plc_signal_stop && !d->done) /* SIGINT, SIGTERM, SIGHUP: ended as a run would be */
        fail(d, "stopped by a signal before the end of the sequence%s%s", "", "");
    if (d->tw->stats.bus_cycles != d->bus_cycles) {
        d->bus_cycles = d->tw->stats.bus_cycles;
        observe(d);
        observe_feed(d);
    }
    for (int i = 0; i < d->nmark; i++) {
        const Mark *m = &d->mark[i];
        if (m->kind == MARK_BEGIN)
            begin_segment(d, m->seg);
        else if (m->kind == MARK_MAIN1_DONE)
            d->main1_done = 1;
        else
            end_segment(d, m->seg, &m->st);
    }
    d->nmark = 0;
    if (d->measuring >= 0) {
        plant_motor_state(d->tw->plant, d->snap_s, d->snap_w);
        plant_motor_torque(d->tw->plant, d->snap_tau);
    }
}

/* --- the operator: one step of the script per bus instant -------------------------------- */

static void post(Demo *d, int kind, int seg, const MainStatus *st)
{
    if (d->nmark < MARKS_MAX)
        d->mark[d->nmark++] = (Mark){kind, seg, *st};
}

static void operator_step(Demo *d, int64_t t_ns)
{
    MainStatus st;
    MainReply rp;
    if (d->done || plc_client_read(d->rt, d->pv_status, &main_status_type, &st) != 0)
        return;
    if (d->cur >= d->nstep) {
        d->done = d->stop = 1;
        return;
    }
    Step *s = &d->step[d->cur];
    int next = 0, k = d->k++;
    char what[32];
    snprintf(what, sizeof what, "%d", s->cmd.code);
    int answer;
    switch (s->kind) {
    case K_CMD:   /* answered within its n bus instants */
        if (k == 0) {
            if (main1_client_post(&d->main1, &s->cmd, t_ns) != PLC_OK)
                fail(d, "command %s: the transaction failed%s", what, "");
        } else if ((answer = main1_client_poll(&d->main1, t_ns, (int64_t)s->n * T_BUS_NS,
                                               &rp)) == MAIN1_ANSWERED) {
            if (!rp.accepted)
                fail(d, "command %s refused: %s", what, rp.reason);
            next = 1;
        } else if (answer != MAIN1_WAITING) {
            fail(d, "command %s not answered%s", what, "");
        }
        break;
    case K_MOTORS:
        if (st.motors_on)
            next = 1;
        else if (k > s->n)
            fail(d, "motors not on: %s%s", st.message, "");
        break;
    case K_IDLE:   /* a state lasts >= 1 cycle: WAIT after the command means done */
        if (st.error)
            fail(d, "stopped by an error: %s%s", st.message, "");
        else if (st.state == STATE_WAIT && k >= 2) {
            post(d, MARK_MAIN1_DONE, s->seg, &st);
            next = 1;
        } else if (k > s->n)
            fail(d, "motion not finished in time (in %s)%s", main_state_name(st.state), "");
        break;
    case K_SETTLE:
        next = k + 1 >= s->n;
        break;
    case K_BEGIN:
        post(d, MARK_BEGIN, s->seg, &st);
        next = 1;
        break;
    case K_END:
        post(d, MARK_END, s->seg, &st);
        next = 1;
        break;
    }
    if (next) {
        d->cur++;
        d->k = 0;
        if (d->cur < d->nstep && (d->step[d->cur].kind == K_BEGIN || d->step[d->cur].kind == K_END))
            operator_step(d, t_ns);   /* bookkeeping steps take no cycle */
    }
}

/* --- the operator as a service (plc_service.h) ------------------------------------------- */

/* Before every init: Main1.command is the operator's. */
static int operator_declare(PlcRuntime *rt, const char *const *options, char *why, size_t len,
                            void *user)
{
    Demo *d = user;
    (void)options;
    int rc = main1_client_declare(&d->main1, rt);
    if (rc != PLC_OK)
        snprintf(why, len, "cannot declare %s (status %d)", MAIN1_COMMAND_PV, rc);
    return rc != PLC_OK;
}

static int operator_start(PlcRuntime *rt, char *why, size_t len, void *user)
{
    (void)rt;
    if (main1_client_bind(&((Demo *)user)->main1) != PLC_OK) {
        snprintf(why, len, "the table runs no Main1 (no %s)", MAIN1_REPLY_PV);
        return -1;
    }
    return 0;
}

/* What an HMI does between the PLC's cycles, at bus instant t_ns: through plc_client.h only
 * (Main1's handshake), and the marks it leaves the observer. */
static void operator_poll(PlcRuntime *rt, int64_t t_ns, void *user)
{
    (void)rt;
    operator_step(user, t_ns);
}

/* The table's services are the operator alone: registered once per process. */
static int add_operator(PlcConfig *cfg, Demo *d, DemoResult *r)
{
    PlcService s = {DEMO_OPERATOR, operator_declare, operator_start, operator_poll, NULL, 0, d};
    if (!plc_service_find(DEMO_OPERATOR) && plc_service_register(&s) != PLC_OK) {
        snprintf(r->error, sizeof r->error, "cannot register the service %s", DEMO_OPERATOR);
        return -1;
    }
    memset(&cfg->service[0], 0, sizeof cfg->service[0]);
    snprintf(cfg->service[0].name, sizeof cfg->service[0].name, "%s", DEMO_OPERATOR);
    cfg->nservices = 1;
    return 0;
}

/* --record FILE: the recorder service beside the operator, its log at path. */
static int add_recorder(PlcConfig *cfg, const char *path, DemoResult *r)
{
    PlcServiceCfg *s = &cfg->service[cfg->nservices];
    if (!plc_service_find(DEMO_RECORDER)) {
        snprintf(r->error, sizeof r->error, "--record: this binary has no service '%s'", DEMO_RECORDER);
        return -1;
    }
    if (strlen(path) + 6 > sizeof s->option[0]) {
        snprintf(r->error, sizeof r->error, "--record: the path is longer than %zu characters",
                 sizeof s->option[0] - 6);
        return -1;
    }
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "%s", DEMO_RECORDER);
    snprintf(s->option[0], sizeof s->option[0], "file=%s", path);
    s->noptions = 1;
    cfg->nservices++;
    return 0;
}

/* The emulated time the script needs at most: its timeouts and settle times. */
static int64_t script_bound_ns(const Demo *d)
{
    int64_t n = 0;
    for (int i = 0; i < d->nstep; i++)
        n += d->step[i].n + 2;
    return n * (int64_t)(T_BUS * 1e9);
}

/* The table, with [io] driver = twin; --plant replaces the [io] plant option (or adds it).
 * The demo starts at home, where its script homes the axes: a theta0 option is refused. */
static int setup_config(const DemoOptions *o, PlcConfig *cfg, DemoResult *r)
{
    ParseError perr;
    char text[PARSE_ERROR_TEXT_MAX];
    if (plc_config_parse_file(cfg, o->config ? o->config : DEMO_DEFAULT_CONFIG, &perr) != 0) {
        snprintf(r->error, sizeof r->error, "%s", parse_error_text(&perr, text, sizeof text));
        return -1;
    }
    PlcIoCfg *io = &cfg->io;
    if (!io->defined || strcmp(io->driver, DEMO_DRIVER) != 0) {
        snprintf(r->error, sizeof r->error, "%.700s: the demo needs [io] driver = twin", cfg->source);
        return -1;
    }
    cfg->nservices = 0; /* the demo's operator (add_operator), not the table's console */
    int plant = -1;
    for (int i = 0; i < io->noptions; i++) {
        if (strncmp(io->option[i], "theta0=", 7) == 0) {
            snprintf(r->error, sizeof r->error, "%.700s:%d: [io] theta0: the demo starts at home "
                     "(its script homes the axes there); remove the option", cfg->source, io->line);
            return -1;
        }
        if (strncmp(io->option[i], "plant=", 6) == 0)
            plant = i;
    }
    if (o->plant) {
        if (plant < 0 && io->noptions >= PLC_IO_OPTIONS_MAX) {
            snprintf(r->error, sizeof r->error, "%.700s: [io] has %d options, the most it may: no "
                     "room for --plant", cfg->source, PLC_IO_OPTIONS_MAX);
            return -1;
        }
        if (strlen(o->plant) + 7 > sizeof io->option[0]) {
            snprintf(r->error, sizeof r->error, "--plant: the path is longer than %zu characters",
                     sizeof io->option[0] - 7);
            return -1;
        }
        if (plant < 0)
            plant = io->noptions++;
        snprintf(io->option[plant], sizeof io->option[plant], "plant=%s", o->plant);
    }
    return 0;
}

int demo_run(const DemoOptions *o, DemoResult *r)
{
    static PlcConfig cfg;
    char err[PLC_ERR_MAX + 128];
    Demo *d = &D;
    memset(r, 0, sizeof *r);
    int known = 0;
    for (int i = 0; demo_moves[i]; i++)
        known |= o->move && strcmp(o->move, demo_moves[i]) == 0;
    if (!known) {
        snprintf(r->error, sizeof r->error, "unknown move '%s'", o->move ? o->move : "");
        return -1;
    }
    if (setup_config(o, &cfg, r) != 0)
        return -1;
    memset(d, 0, sizeof *d);
    d->res = r;
    d->measuring = -1;
    d->toggle_windows = o->speed;
    build_script(d, o);
    if (add_operator(&cfg, d, r) != 0)
        return -1;
    if (o->record && add_recorder(&cfg, o->record, r) != 0)
        return -1;
    /* The binary registers the twin (twin_app.c); a program that links the demo without it
     * registers it here. */
    if (!plc_io_find_driver(DEMO_DRIVER) && twin_register() != PLC_OK) {
        snprintf(r->error, sizeof r->error, "cannot register the I/O driver %s", DEMO_DRIVER);
        return -1;
    }
    d->rt = plc_runtime_create(&cfg, 1, err, sizeof err);
    if (!d->rt) {
        snprintf(r->error, sizeof r->error, "%s", err);
        return -1;
    }
    d->rt->log_file = NULL;   /* stdout is the JSON; program logs are not the demo's output */
    if (plc_runtime_init(d->rt, err, sizeof err) != 0) {
        snprintf(r->error, sizeof r->error, "%s", err);
        plc_runtime_destroy(d->rt);
        return -1;
    }
    d->tw = twin_driver_instance();
    d->pv_reply = plc_client_find(d->rt, MAIN1_REPLY_PV);
    d->pv_status = plc_client_find(d->rt, MAIN1_STATUS_PV);
    if (!d->tw) {
        snprintf(r->error, sizeof r->error, "the I/O driver %s has no instance", DEMO_DRIVER);
        d->done = 1;
    } else if (d->pv_reply < 0 || d->pv_status < 0) {
        snprintf(r->error, sizeof r->error, "the table runs no Main1 (no %s)", MAIN1_STATUS_PV);
        d->done = 1;
    }
    PlcRunLimits lim = {0, script_bound_ns(d), &d->stop};
    double w0 = host_s();
    if (!d->done) {
        plc_runtime_set_between(d->rt, demo_observer_poll, d);
        plc_emulate_run(d->rt, &lim, NULL);
    }
    r->wall_s = host_s() - w0;
    if (!d->done && !r->error[0])
        snprintf(r->error, sizeof r->error, "the run ended before the sequence (service mode: %d)",
                 d->rt->service_mode);
    r->overruns = d->rt->violations;
    r->emulated_s = (double)d->rt->elapsed_ns * 1e-9;
    if (o->profile)
        plc_profile_print(stdout, d->rt);
    plc_runtime_exit(d->rt);
    plc_runtime_destroy(d->rt);
    return 0;
}
