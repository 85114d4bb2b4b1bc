/* demo_run.c -- one `plc demo` run: the task table's application on the emulated X20CP1486
 * timeline with the twin as its bus, an HMI that commands Main1 through its handshake
 * (Main1.command / .reply / .status, plc_client.h transactions) once per bus cycle, and an
 * observer that measures each motion against the twin's plant (the only place truth is read). */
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

#include "drive/drive_frame_types.h"
#include "plc_runtime/plc_client.h"
#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_runtime.h"
#include "twin/twin.h"
#include "robot/dynamics.h"
#include "robot/kinematics.h"
#include "robot/path_workspace.h"
#include "tasks/main/main1_interface.h"
#include "tasks/model_interface.h"

#ifndef DEMO_DEFAULT_DRIVE_PARAMS
#define DEMO_DEFAULT_DRIVE_PARAMS "twin/acopos.params"
#endif
#ifndef DEMO_DEFAULT_CONFIG
#define DEMO_DEFAULT_CONFIG "tasks/tasks.cfg"
#endif

#define DEMO_DRIVER "demo_twin"      /* the twin with the HMI and the observer attached */
#define T_BUS 4e-4                   /* s */
#define SETTLE_CYCLES 250            /* 0.1 s at rest after a motion before "reached" */
#define REACH_TOL_M 1e-4             /* as tests/main1/test_main1_twin.c: resolver + settling */
#define SWITCHSPEED 0.5              /* m/s or rad/s: 7.2's switch between the models */

const char *const demo_moves[] = {"thesis-80", "thesis-100", "thesis-160", "thesis-circle", "tour",
                                  NULL};

/* --- the HMI's script: a list of steps, one active at a time --------------------------- */

enum { K_CMD, K_MOTORS, K_IDLE, K_SETTLE, K_BEGIN, K_END };

typedef struct Step {
    int kind;
    MainCommand cmd;        /* K_CMD */
    int n;                  /* K_SETTLE: cycles; K_IDLE, K_MOTORS, K_CMD: timeout in cycles */
    int seg;                /* K_BEGIN / K_END: the segment */
} Step;

#define STEPS_MAX 64

typedef struct Demo {
    Twin tw;
    PlcRuntime *rt;
    int pv_cmd, pv_reply, pv_status;
    uint32_t counter;
    Step step[STEPS_MAX];
    int nstep, cur, k;       /* the step running and the cycles it has run */
    int done;
    volatile sig_atomic_t stop; /* the emulator polls it (coarsely) once the script is done */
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
    const char *drive_path, *plant_path;
    double wall0, cpu0;      /* host wall and CPU time at the segment's begin [s] */
    int toggle_windows;      /* --speed: callgrind collects the motion windows only */
} Demo;

static Demo D;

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

static void fail(const char *fmt, const char *a, const char *b)
{
    if (!D.res->error[0])
        snprintf(D.res->error, sizeof D.res->error, fmt, a, b);
    D.done = 1;
    D.stop = 1;
}

static void add(int kind, MainCommand c, int n, int seg)
{
    if (D.nstep < STEPS_MAX)
        D.step[D.nstep++] = (Step){kind, c, n, seg};
}

static void add_cmd(MainCommand c) { add(K_CMD, c, 25, 0); }

/* A measured motion: its figures are segment seg. */
static void add_motion(const char *name, int ff, MainCommand c, const double target[3])
{
    int seg = D.res->nseg++;
    DemoFigures *f = &D.res->seg[seg];
    snprintf(f->move, sizeof f->move, "%s", name);
    f->ff = ff;
    memcpy(D.target[seg], target, sizeof D.target[seg]);
    add_cmd((MainCommand){.code = CMD_FF_SOURCE, .ff = ff, .switchspeed = SWITCHSPEED});
    add(K_BEGIN, c, 0, seg);
    add_cmd(c);
    add(K_IDLE, c, 5000, seg);     /* 2 s: every reference motion is far shorter */
    add(K_SETTLE, c, SETTLE_CYCLES, seg);
    add(K_END, c, 0, seg);
}

static void add_home(void)
{
    add_cmd((MainCommand){.code = CMD_HOME, .acc = 80.0});
    add(K_IDLE, (MainCommand){0}, 5000, -1);
    add(K_SETTLE, (MainCommand){0}, SETTLE_CYCLES, -1);
}

/* MODEL.md's reference moves (tests/support/reference.h has the same numbers). */
static void add_reference(const char *m, int ff)
{
    static const double t1[3] = {-0.1, -0.75, 0.3}, t2[3] = {0.3, -0.8, 0.0};
    static const double c0[3] = {0.0, -0.7, 0.2};   /* the circle's start: phi = 0, r = 0.2 */
    if (strcmp(m, "thesis-80") == 0)
        add_motion(m, ff < 0 ? MODEL_FF_DM : ff,
                   (MainCommand){.code = CMD_MOVE, .target = {t1[0], t1[1], t1[2]}, .acc = 80.0}, t1);
    else if (strcmp(m, "thesis-100") == 0)
        add_motion(m, ff < 0 ? MODEL_FF_EXACT : ff,
                   (MainCommand){.code = CMD_MOVE, .target = {t1[0], t1[1], t1[2]}, .acc = 100.0}, t1);
    else if (strcmp(m, "thesis-160") == 0)
        add_motion(m, ff < 0 ? MODEL_FF_PARAM : ff,
                   (MainCommand){.code = CMD_MOVE, .target = {t2[0], t2[1], t2[2]}, .acc = 160.0}, t2);
    else {   /* thesis-circle: to the circle's start, then one turn about (0, -0.7, 0) */
        add_cmd((MainCommand){.code = CMD_MOVE, .target = {c0[0], c0[1], c0[2]}, .acc = 80.0});
        add(K_IDLE, (MainCommand){0}, 5000, -1);
        add(K_SETTLE, (MainCommand){0}, SETTLE_CYCLES, -1);
        add_motion(m, ff < 0 ? MODEL_FF_DM : ff,
                   (MainCommand){.code = CMD_JOG_CIRCLE, .centre = {0.0, 0.0, 0.0}, .speed = 16.0,
                                 .acc = 800.0, .profile = 0}, c0);
    }
}

static void build_script(const DemoOptions *o)
{
    add(K_SETTLE, (MainCommand){0}, 10, -1);          /* the drives report READY first */
    add_cmd((MainCommand){.code = CMD_MOTORS_ON});    /* 8.3: axis 1 first, then 2-4 */
    add(K_MOTORS, (MainCommand){0}, 2500, -1);
    add_home();
    if (strcmp(o->move, "tour") != 0) {
        add_reference(o->move, o->ff);
        return;
    }
    static const char *const tour[] = {"thesis-80", "thesis-100", "thesis-100", "thesis-160",
                                       "thesis-circle"};
    static const int tour_ff[] = {MODEL_FF_DM, MODEL_FF_EXACT, MODEL_FF_NONE, MODEL_FF_PARAM,
                                  MODEL_FF_DM};
    for (int i = 0; i < 5; i++) {
        add_reference(tour[i], o->ff >= 0 ? o->ff : tour_ff[i]);
        add_home();
    }
}

static double norm3(const double a[3], const double b[3])
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* The plate from motor angles (motor side). 0, or -1 when FK has no answer. */
static int tcp(const double s_m[DEMO_AXES], double p[3])
{
    const RobotParameter *P = &D.tw.pp.robot;
    double th[3];
    for (int i = 0; i < 3; i++)
        th[i] = s_m[i] / gear(P, i);
    return kin_forward(P, th, p, NULL) == KIN_OK ? 0 : -1;
}

/* --- the observer: at bus instant t_n, before the twin simulates [t_n, t_n+1) ------------ */

static void observe(const DriveCommand cmd[DRIVE_AXES])
{
    const RobotParameter *P = &D.tw.pp.robot;
    /* the commands taken by the bus */
    memmove(D.s_hist[0], D.s_hist[1], 2 * sizeof D.s_hist[0]);
    for (int i = 0; i < DEMO_AXES; i++) {
        D.s_hist[2][i] = cmd[i].s_set;
    }
    D.ncmd++;
    D.need_ok = 0;
    if (D.measuring < 0)
        return;
    DemoFigures *f = &D.res->seg[D.measuring];
    double s_m[DEMO_AXES], w_m[DEMO_AXES], tau[DEMO_AXES], s_set[DEMO_AXES], p_act[3], p_set[3];
    plant_motor_state(D.tw.plant, s_m, w_m);
    plant_motor_torque(D.tw.plant, tau);
    for (int i = 0; i < DEMO_AXES; i++) {
        s_set[i] = D.tw.cmd_bus[i].s_set;   /* what the position loops take at t_n */
        f->peak_torque_nm[i] = fmax(f->peak_torque_nm[i], fabs(tau[i]));
        f->peak_speed_rad_s[i] = fmax(f->peak_speed_rad_s[i], fabs(w_m[i]));
    }
    int still = 1;
    for (int i = 0; i < DEMO_AXES; i++)
        still &= D.s_hist[2][i] == D.s_hist[1][i];
    if (D.in_motion && D.main1_done && still) {
        D.in_motion = 0;   /* the delayed set positions (12.2) have reached the drives */
        f->wall_s = host_s() - D.wall0;
        f->cpu_s = cpu_s() - D.cpu0;
        if (D.toggle_windows)
            DEMO_TOGGLE_COLLECT();
    }
    if (!D.in_motion)
        return;            /* the rest after the motion: only the peaks above */
    if (!D.started && still)
        return;            /* the workspace check before it: at rest, not the motion's window */
    D.started = 1;
    D.motion_cycles++;
    int arm;
    if (tcp(s_m, p_act) != 0 || path_ws_point(P, p_act, 1, &arm) != KIN_OK)
        f->in_workspace = 0;
    if (tcp(s_m, p_act) == 0 && tcp(s_set, p_set) == 0) {
        double e = norm3(p_act, p_set);
        f->max_pos_error_m = fmax(f->max_pos_error_m, e);
        D.sum_e2 += e * e;
        f->samples++;
    }
    /* The torque the plant needs at the command before the newest, the one the drives take
     * in this bus cycle (central differences of the set positions, arm side), its own model
     * with friction; observe_feed compares it with the feed-forward the drives make of it. */
    if (D.ncmd >= 3) {
        double th[4], dth[4], ddth[4];
        for (int i = 0; i < DEMO_AXES; i++) {
            double r = gear(P, i);
            th[i] = D.s_hist[1][i] / r;
            dth[i] = (D.s_hist[2][i] - D.s_hist[0][i]) / (2 * T_BUS * r);
            ddth[i] = (D.s_hist[2][i] - 2 * D.s_hist[1][i] + D.s_hist[0][i]) / (T_BUS * T_BUS * r);
        }
        D.need_ok = dyn_inverse_dynamics(P, th, dth, ddth, 1, D.need) == DYN_OK;
    }
}

/* After the bus cycle: the feed-forward torque each drive used for that command (Fig. 6.4's
 * torque_feed: the torque_load it carried, plus the drive's own parameter terms when they are
 * set) against the torque needed. */
static void observe_feed(void)
{
    if (!D.need_ok || D.measuring < 0)
        return;
    for (int i = 0; i < DEMO_AXES; i++) {
        double d = D.tw.st_now[i].torque_feed - D.need[i];
        D.sum_ff2[i] += d * d;
    }
    D.nff++;
}

static void begin_segment(int seg)
{
    DemoFigures *f = &D.res->seg[seg];
    f->in_workspace = 1;
    D.measuring = seg;
    D.in_motion = 1;
    D.started = 0;
    D.main1_done = 0;
    D.motion_cycles = 0;
    D.sum_e2 = 0;
    memset(D.sum_ff2, 0, sizeof D.sum_ff2);
    D.nff = 0;
    D.wall0 = host_s();
    D.cpu0 = cpu_s();
    if (D.toggle_windows)
        DEMO_TOGGLE_COLLECT();
}

static void end_segment(int seg, const MainStatus *st)
{
    DemoFigures *f = &D.res->seg[seg];
    double s_m[DEMO_AXES], w_m[DEMO_AXES], p[3];
    plant_motor_state(D.tw.plant, s_m, w_m);
    f->final_error_m = tcp(s_m, p) == 0 ? norm3(p, D.target[seg]) : INFINITY;
    f->reached = st->state == STATE_WAIT && !st->error && f->final_error_m < REACH_TOL_M;
    f->duration_s = (double)D.motion_cycles * T_BUS;
    f->rms_pos_error_m = f->samples ? sqrt(D.sum_e2 / (double)f->samples) : 0.0;
    for (int i = 0; i < DEMO_AXES; i++)
        f->rms_ff_error_nm[i] = D.nff ? sqrt(D.sum_ff2[i] / (double)D.nff) : 0.0;
    D.measuring = -1;
}

/* --- the HMI: one step of the script per bus cycle ------------------------------------- */

static int send(const MainCommand *c)
{
    PlcTx tx;
    MainCommand m = *c;
    m.counter = ++D.counter;
    if (plc_client_begin(D.rt, &tx) != PLC_OK)
        return -1;
    if (plc_client_tx_write(&tx, D.pv_cmd, &main_command_type, &m) != PLC_OK) {
        plc_client_abort(&tx);
        return -1;
    }
    return plc_client_commit(&tx) == PLC_OK ? 0 : -1;
}

static void hmi(void)
{
    MainStatus st;
    MainReply rp;
    if (D.done || plc_client_read(D.rt, D.pv_status, &main_status_type, &st) != 0 ||
        plc_client_read(D.rt, D.pv_reply, &main_reply_type, &rp) != 0)
        return;
    if (D.cur >= D.nstep) {
        D.done = D.stop = 1;
        return;
    }
    Step *s = &D.step[D.cur];
    int next = 0, k = D.k++;
    char what[32];
    snprintf(what, sizeof what, "%d", s->cmd.code);
    switch (s->kind) {
    case K_CMD:
        if (k == 0 && send(&s->cmd) != 0)
            fail("command %s: the transaction failed%s", what, "");
        else if (k > 0 && rp.ack_counter == D.counter) {
            if (!rp.accepted)
                fail("command %s refused: %s", what, rp.reason);
            next = 1;
        } else if (k > s->n)
            fail("command %s not answered%s", what, "");
        break;
    case K_MOTORS:
        if (st.motors_on)
            next = 1;
        else if (k > s->n)
            fail("motors not on: %s%s", st.message, "");
        break;
    case K_IDLE:   /* a state lasts >= 1 cycle: WAIT after the command means done */
        if (st.error)
            fail("stopped by an error: %s%s", st.message, "");
        else if (st.state == STATE_WAIT && k >= 2) {
            D.main1_done = 1;
            next = 1;
        } else if (k > s->n)
            fail("motion not finished in time (in %s)%s", main_state_name(st.state), "");
        break;
    case K_SETTLE:
        next = k + 1 >= s->n;
        break;
    case K_BEGIN:
        begin_segment(s->seg);
        next = 1;
        break;
    case K_END:
        end_segment(s->seg, &st);
        next = 1;
        break;
    }
    if (next) {
        D.cur++;
        D.k = 0;
        if (D.cur < D.nstep && (D.step[D.cur].kind == K_BEGIN || D.step[D.cur].kind == K_END))
            hmi();   /* bookkeeping steps take no cycle */
    }
}

/* --- the I/O driver: the twin, observed, then the HMI ------------------------------------ */

static int demo_driver_init(PlcIoSetup *io, const char *const *options, void *user)
{
    (void)user;
    char text[PARSE_ERROR_TEXT_MAX];
    ParseError perr;
    DriveParamSet dp;
    PlantParams pp;
    static const double home[4] = {0, 0, 0, 0};
    for (int i = 0; options[i]; i++)
        if (strncmp(options[i], "drive_params=", 13) != 0 && strncmp(options[i], "plant=", 6) != 0) {
            plc_io_fail(io, "demo: [io] option '%.*s' not supported (drive_params, plant; the "
                        "demo starts at home)", (int)strcspn(options[i], "="), options[i]);
            return -1;
        }
    const char *dpath = plc_io_option(options, "drive_params");
    const char *ppath = D.plant_path ? D.plant_path : plc_io_option(options, "plant");
#ifdef DEMO_DEFAULT_PLANT /* the installed plc: the installed plant file (make install) */
    if (!ppath)
        ppath = DEMO_DEFAULT_PLANT;
#endif
    if (drive_params_load(dpath ? dpath : DEMO_DEFAULT_DRIVE_PARAMS, &dp, &perr) != 0) {
        plc_io_fail(io, "drive_params: %s", parse_error_text(&perr, text, sizeof text));
        return -1;
    }
    plant_params_default(&pp);
    if (ppath && plant_params_load(ppath, &pp, &perr) != 0) {
        plc_io_fail(io, "plant: %s", parse_error_text(&perr, text, sizeof text));
        return -1;
    }
    if (twin_init(&D.tw, &dp, &pp, home, &perr) != 0) {
        plc_io_fail(io, "plant: %s", parse_error_text(&perr, text, sizeof text));
        return -1;
    }
    for (int i = 0; i < DRIVE_AXES; i++) {
        D.tw.h_cmd[i] = plc_io_declare_output(io, drive_command_pv[i], &drive_command_type, NULL);
        D.tw.h_st[i] = plc_io_declare_input(io, drive_status_pv[i], &drive_status_type, NULL);
        if (D.tw.h_cmd[i] < 0 || D.tw.h_st[i] < 0) {
            plc_io_fail(io, "cannot declare %s / %s", drive_command_pv[i], drive_status_pv[i]);
            return -1;
        }
    }
    return 0;
}

static void demo_driver_cycle(PlcIoBus *bus, int64_t t_ns, void *user)
{
    (void)t_ns, (void)user;
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus st[DRIVE_AXES];
    for (int i = 0; i < DRIVE_AXES; i++)
        memcpy(&cmd[i], plc_io_output(bus, D.tw.h_cmd[i]), sizeof cmd[i]);
    observe(cmd);
    twin_bus_cycle(&D.tw, cmd, st);
    observe_feed();
    for (int i = 0; i < DRIVE_AXES; i++)
        memcpy(plc_io_input(bus, D.tw.h_st[i]), &st[i], sizeof st[i]);
    hmi();
}

static void demo_driver_exit(void *user)
{
    (void)user;
    twin_free(&D.tw);
}

/* The emulated time the script needs at most: its timeouts and settle times. */
static int64_t script_bound_ns(void)
{
    int64_t n = 0;
    for (int i = 0; i < D.nstep; i++)
        n += D.step[i].n + 2;
    return n * (int64_t)(T_BUS * 1e9);
}

static int setup_config(const DemoOptions *o, PlcConfig *cfg, DemoResult *r)
{
    ParseError perr;
    char text[PARSE_ERROR_TEXT_MAX];
    if (plc_config_parse_file(cfg, o->config ? o->config : DEMO_DEFAULT_CONFIG, &perr) != 0) {
        snprintf(r->error, sizeof r->error, "%s", parse_error_text(&perr, text, sizeof text));
        return -1;
    }
    if (!cfg->io.defined || strcmp(cfg->io.driver, "twin") != 0) {
        snprintf(r->error, sizeof r->error, "%.700s: the demo needs [io] driver = twin", cfg->source);
        return -1;
    }
    snprintf(cfg->io.driver, sizeof cfg->io.driver, "%s", DEMO_DRIVER);
    return 0;
}

int demo_run(const DemoOptions *o, DemoResult *r)
{
    static PlcConfig cfg;
    char err[PLC_ERR_MAX + 128];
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
    memset(&D, 0, sizeof D);
    D.res = r;
    D.measuring = -1;
    D.plant_path = o->plant;
    D.toggle_windows = o->speed;
    build_script(o);
    if (!plc_io_find_driver(DEMO_DRIVER)) {
        PlcIoDriver d = {DEMO_DRIVER, demo_driver_init, demo_driver_cycle, demo_driver_exit, NULL};
        if (plc_io_register_driver(&d) != PLC_OK) {
            snprintf(r->error, sizeof r->error, "cannot register the I/O driver %s", DEMO_DRIVER);
            return -1;
        }
    }
    D.rt = plc_runtime_create(&cfg, 1, err, sizeof err);
    if (!D.rt) {
        snprintf(r->error, sizeof r->error, "%s", err);
        return -1;
    }
    D.rt->log_file = NULL;   /* stdout is the JSON; program logs are not the demo's output */
    D.pv_cmd = plc_client_declare(D.rt, MAIN1_COMMAND_PV, &main_command_type, "", 0, NULL);
    if (D.pv_cmd < 0 || plc_runtime_init(D.rt, err, sizeof err) != 0) {
        snprintf(r->error, sizeof r->error, "%s", D.pv_cmd < 0 ? "cannot declare Main1.command" : err);
        plc_runtime_destroy(D.rt);
        return -1;
    }
    D.pv_reply = plc_client_find(D.rt, MAIN1_REPLY_PV);
    D.pv_status = plc_client_find(D.rt, MAIN1_STATUS_PV);
    if (D.pv_reply < 0 || D.pv_status < 0) {
        snprintf(r->error, sizeof r->error, "the table runs no Main1 (no %s)", MAIN1_STATUS_PV);
        D.done = 1;
    }
    PlcRunLimits lim = {0, script_bound_ns(), &D.stop};
    double w0 = host_s();
    if (!D.done)
        plc_emulate_run(D.rt, &lim, NULL);
    r->wall_s = host_s() - w0;
    if (!D.done && !r->error[0])
        snprintf(r->error, sizeof r->error, "the run ended before the sequence (service mode: %d)",
                 D.rt->service_mode);
    r->overruns = D.rt->violations;
    r->emulated_s = (double)D.rt->elapsed_ns * 1e-9;
    if (o->profile)
        plc_profile_print(stdout, D.rt);
    plc_runtime_exit(D.rt);
    plc_runtime_destroy(D.rt);
    return 0;
}
