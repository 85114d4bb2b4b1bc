/* bench_app_rt.c -- the whole application in real time with the twin (`make bench`, target
 * bench-app-rt, after cyclictest in plc_runtime/bench/bench_app.sh): the table's programs
 * (tasks/tasks.cfg: Figure 8.1) under plc_rt_run, the twin on the non-real-time CPU, and a
 * client thread commanding as an HMI would: motors on, the exact feed-forward, then the 9.6
 * move at 100 m/s^2 and back home, again and again until the time is up (an error: RESET and
 * motors on, counted). Reaction log, so that a host stall is counted and the run goes on.
 * Prints the motions and their final errors; writes the runtime's profile (class #1's start
 * latency histogram, the violations, the twin's bus) as JSON for the script.
 * `bench_app_rt SECONDS PROFILE.json [TABLE]`. Figures of this host, not asserted. */
#define _GNU_SOURCE
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "plc_runtime/plc_app.h"
#include "plc_runtime/plc_client.h"
#include "plc_runtime/plc_iodriver.h"
#include "plc_runtime/plc_profile.h"
#include "plc_runtime/plc_rt.h"
#include "twin/twin.h"
#include "tasks/main/main1_interface.h"
#include "tasks/model_interface.h"
#include "services/command/main1_client.h"

#define REACH_TOL_M 1e-4 /* as tests/main1/test_main1_twin.c: resolver + settling */
static const double TARGET[3] = {-0.1, -0.75, 0.3}; /* MODEL.md / thesis 9.6.1's target */

typedef struct Client {
    PlcRuntime *rt;
    Main1Client main1;
    int pv_status;
    volatile int stop;            /* the run's end (main) */
    int motions, reached, errors, refused;
    double max_final_error_m;     /* |p_set - p_act| after settling, over the reached ones */
    char first_error[MAIN1_TEXT_MAX + 64], first_refusal[MAIN1_TEXT_MAX + 1];
} Client;

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static int stopping(Client *c) { return __atomic_load_n(&c->stop, __ATOMIC_ACQUIRE); }

static MainStatus status(Client *c)
{
    MainStatus s;
    memset(&s, 0, sizeof s);
    plc_client_read(c->rt, c->pv_status, &main_status_type, &s);
    return s;
}

/* Sends a command and waits (at most 1 s) for its answer: 1 accepted, 0 not. */
static int command(Client *c, MainCommand m)
{
    MainReply r;
    return !stopping(c) && main1_client_send(&c->main1, &m, 1000000000LL, &r) == MAIN1_ANSWERED &&
           r.accepted;
}

static int motors_on(Client *c)
{
    if (!command(c, (MainCommand){.code = CMD_MOTORS_ON}))
        return 0;
    for (int k = 0; k < 5000 && !stopping(c); k++) {
        MainStatus s = status(c);
        if (s.motors_on && !s.error)
            return 1;
        sleep_ms(1);
    }
    return 0;
}

/* An error (a drive's lag error after a host stall, say) or a refusal: noted, reset, motors
 * on again. */
static void recover(Client *c, const MainStatus *s)
{
    if (s->error && !c->errors++)
        snprintf(c->first_error, sizeof c->first_error, "%s", s->message);
    command(c, (MainCommand){.code = CMD_RESET});
    sleep_ms(20);
    if (!status(c).motors_on)
        motors_on(c);
    command(c, (MainCommand){.code = CMD_FF_SOURCE, .ff = MODEL_FF_EXACT, .switchspeed = 0.5});
}

/* One motion to its end and 50 ms of settling; counted. */
static void motion(Client *c, MainCommand m)
{
    if (!command(c, m)) {
        /* Refused (an axis error or motors off after one, say): reset and power on again. */
        MainReply r;
        memset(&r, 0, sizeof r);
        plc_client_read(c->rt, c->main1.pv_reply, &main_reply_type, &r);
        if (!c->refused++)
            snprintf(c->first_refusal, sizeof c->first_refusal, "%s", r.reason);
        MainStatus s = status(c);
        recover(c, &s);
        sleep_ms(10);
        return;
    }
    c->motions++;
    int moved = 0;
    for (int k = 0; k < 3000 && !stopping(c); k++) {
        MainStatus s = status(c);
        if (s.error) {
            recover(c, &s);
            return;
        }
        moved |= s.state != STATE_WAIT;
        if (moved && s.state == STATE_WAIT)
            break;
        sleep_ms(1);
    }
    sleep_ms(50);
    MainStatus s = status(c);
    if (s.state == STATE_WAIT && !s.error && s.pos_error < REACH_TOL_M) {
        c->reached++;
        c->max_final_error_m = fmax(c->max_final_error_m, s.pos_error);
    }
}

static void *client_main(void *arg)
{
    Client *c = arg;
    sleep_ms(50);
    if (!motors_on(c) ||
        !command(c, (MainCommand){.code = CMD_FF_SOURCE, .ff = MODEL_FF_EXACT, .switchspeed = 0.5})) {
        snprintf(c->first_error, sizeof c->first_error, "motors on / feed-forward refused: %s",
                 status(c).message);
        return NULL;
    }
    sleep_ms(100);
    while (!stopping(c)) {
        motion(c, (MainCommand){.code = CMD_MOVE, .target = {TARGET[0], TARGET[1], TARGET[2]},
                                .acc = 100.0});
        if (!stopping(c))
            motion(c, (MainCommand){.code = CMD_HOME, .acc = 100.0});
    }
    return NULL;
}

int main(int argc, char **argv)
{
    static PlcConfig cfg;
    static Client c;
    double secs = argc > 1 ? atof(argv[1]) : 0;
    const char *json = argc > 2 ? argv[2] : NULL, *table = argc > 3 ? argv[3] : "tasks/tasks.cfg";
    if (secs <= 0 || !json) {
        fprintf(stderr, "usage: bench_app_rt SECONDS PROFILE.json [TABLE]\n");
        return 1;
    }
    char err[PLC_ERR_MAX + 128], text[PARSE_ERROR_TEXT_MAX];
    ParseError perr;
    if (plc_config_parse_file(&cfg, table, &perr) != 0) {
        fprintf(stderr, "bench_app_rt: %s\n", parse_error_text(&perr, text, sizeof text));
        return 1;
    }
    cfg.reaction = PLC_REACT_LOG; /* a host stall is counted, the run goes on */
    cfg.nservices = 0;            /* the bench is the operator: not the table's console */
    if (plc_io_app_register() != 0 || plc_app_register() != 0) {
        fprintf(stderr, "bench_app_rt: cannot register the application or the twin\n");
        return 1;
    }
    PlcRuntime *rt = plc_runtime_create(&cfg, 0, err, sizeof err);
    if (!rt) {
        fprintf(stderr, "bench_app_rt: %s\n", err);
        return 1;
    }
    rt->quiet = 1;
    c.rt = rt;
    int declared = main1_client_declare(&c.main1, rt);
    if (declared != PLC_OK || plc_runtime_init(rt, err, sizeof err) != 0) {
        fprintf(stderr, "bench_app_rt: %s\n", declared != PLC_OK ? "cannot declare Main1.command" : err);
        return 1;
    }
    c.pv_status = plc_client_find(rt, MAIN1_STATUS_PV);
    if (main1_client_bind(&c.main1) != PLC_OK || c.pv_status < 0) {
        fprintf(stderr, "bench_app_rt: %s runs no Main1\n", table);
        return 1;
    }
    FILE *log = tmpfile(); /* the violations' lines: counted in the profile, not printed */
    rt->log_file = log;
    pthread_t th;
    if (pthread_create(&th, NULL, client_main, &c) != 0)
        return 1;
    PlcRunLimits lim = {0, (int64_t)(secs * 1e9), NULL};
    PlcRtReport rep;
    int rc = plc_rt_run(rt, &lim, NULL, &rep);
    __atomic_store_n(&c.stop, 1, __ATOMIC_RELEASE);
    pthread_join(th, NULL);
    if (rc != 0)
        return 1;
    printf("application in real time, %.0f s (%s, memory %s): %d motions commanded (the 9.6 "
           "move at 100 m/s^2 with the exact feed-forward and back home), %d reached within "
           "%.0e m (max final error %.2e m), %d refused, %d errors recovered\n",
           secs, rep.realtime ? "SCHED_FIFO" : "ordinary threads",
           rep.locked ? "locked" : "not locked", c.motions, c.reached, REACH_TOL_M,
           c.max_final_error_m, c.refused, c.errors);
    if (c.first_error[0])
        printf("  first error: %s\n", c.first_error);
    if (c.first_refusal[0])
        printf("  first refusal: %s\n", c.first_refusal);
    int wrote = plc_profile_write_json(json, rt);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    if (log)
        fclose(log);
    return wrote == 0 ? 0 : 1;
}
