/* lcm_recorder.c -- the [service lcm] recorder: every class-#1 cycle from the runtime's
 * per-cycle ring (plc_client_record_*) as one plc_lcm.cycle_t, the events seen in them as
 * event_t, each ring overflow as a gap_t, written to an LCM event log (or a provider URL). */
#include "services/lcm/lcm_recorder.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include "plc_runtime/plc_service.h"
#include "tasks/main/main1_interface.h"
/* lcm-gen's output for plc_lcm.lcm, generated into the build ($(BUILD)/gen/lcm on the
 * include path): outside the source tree, so included like a library's header. */
#include <plc_lcm_cycle_t.h>
#include <plc_lcm_event_t.h>
#include <plc_lcm_gap_t.h>

#define AXES 4
#define PATH_MAX_LEN 512
#define FORCES_MAX 32              /* plc_client_forced: the runtime forces at most 32 parts */
#define MSG_MAX 4096               /* bytes: the largest encoded message (event text included) */
#define TEXT_MAX 80                /* Main1's STRING[79] */

/* One record's values, in the order of the names of record_names(). */
typedef struct Sample {
    int32_t axis_state[AXES];
    double s_act[AXES], v_act[AXES], torque_act[AXES], lag_error[AXES], s_set[AXES];
    double torque_feed[AXES], torque_load[AXES], gear_ratio[AXES];
    int32_t main_state, ff, model;
    uint8_t main_error;
    double p_set[3], p_act[3], pos_error, theta[AXES], dtheta[AXES], torque_ff[AXES];
    char message[TEXT_MAX];
    int32_t message_code;
    uint64_t dm1_seq, dm2_seq;
    double dm1_tau[AXES], dm2_tau[AXES];
    uint8_t dm1_valid, dm2_valid;
    uint32_t cmd_counter, cmd_client, cmd_request;
    int32_t cmd_code;
    uint32_t ack_counter, reply_client, reply_request;
    uint8_t accepted;
    char reason[TEXT_MAX];
    int32_t reply_code;
    uint32_t param_generation;
} Sample;

#define NVARS (9 * AXES + 13 + 10 + 9)
typedef struct Recorder {
    char path[PATH_MAX_LEN];       /* file= (the event log), or "" with url */
    char url[PATH_MAX_LEN];        /* url= (an LCM provider: memq://, udpm://...), or "" */
    int capacity;                  /* records in the ring */
    int64_t stall_at_ns, stall_for_ns; /* a stalled consumer on purpose (tests): no read then */
    lcm_eventlog_t *log;
    lcm_t *lcm;
    int rec;                       /* the ring's handle */
    const char *names[NVARS];
    char name_buf[NVARS][64];
    void *outs[NVARS];
    Sample cur, last;
    int have_last;
    int64_t seq_cycle, seq_event, seq_gap, eventnum;
    uint64_t violations, gaps_told;
    int nforced;
    char forced_text[1024];
    int failed;                    /* a write failed: said once */
    int violation_pending;         /* a violation not yet flagged on a cycle message */
    LcmRecorderStats stats;
} Recorder;

static Recorder R;

static int parse_int(const char *v, long long lo, long long hi, long long *out)
{
    char *end;
    errno = 0;
    long long n = strtoll(v, &end, 10);
    if (end == v || *end || errno || n < lo || n > hi)
        return -1;
    *out = n;
    return 0;
}

static int parse_seconds(const char *v, int64_t *ns)
{
    char *end;
    double s = strtod(v, &end);
    if (end == v || *end || !(s >= 0) || s > 1e6)
        return -1;
    *ns = (int64_t)(s * 1e9 + 0.5);
    return 0;
}

/* The options: file, url, capacity, stall_at, stall_for (services/lcm/README.md). */
static int recorder_declare(PlcRuntime *rt, const char *const *options, char *why, size_t len,
                            void *user)
{
    (void)rt;
    (void)user;
    memset(&R, 0, sizeof R);
    R.capacity = LCM_RECORDER_CAPACITY;
    R.stall_at_ns = -1;
    snprintf(R.path, sizeof R.path, "%s", LCM_RECORDER_FILE);
    for (int i = 0; options && options[i]; i++) {
        const char *o = options[i], *eq = strchr(o, '=');
        const char *v = eq ? eq + 1 : "";
        size_t k = eq ? (size_t)(eq - o) : strlen(o);
        long long n;
        if (k == 4 && strncmp(o, "file", 4) == 0) {
            if (!*v || strlen(v) >= sizeof R.path) {
                snprintf(why, len, "file = '%.200s': a path of 1 to %zu characters", v,
                         sizeof R.path - 1);
                return -1;
            }
            snprintf(R.path, sizeof R.path, "%s", v);
        } else if (k == 3 && strncmp(o, "url", 3) == 0) {
            if (!*v || strlen(v) >= sizeof R.url || !strstr(v, "://")) {
                snprintf(why, len, "url = '%.200s': an LCM provider URL (memq://, "
                         "file://PATH?mode=w, udpm://...)", v);
                return -1;
            }
            snprintf(R.url, sizeof R.url, "%s", v);
        } else if (k == 8 && strncmp(o, "capacity", 8) == 0) {
            if (parse_int(v, 2, LCM_RECORDER_CAPACITY_MAX, &n) != 0) {
                snprintf(why, len, "capacity = '%.40s': records in the ring, 2 to %d", v,
                         LCM_RECORDER_CAPACITY_MAX);
                return -1;
            }
            R.capacity = (int)n;
        } else if (k == 8 && strncmp(o, "stall_at", 8) == 0) {
            if (parse_seconds(v, &R.stall_at_ns) != 0) {
                snprintf(why, len, "stall_at = '%.40s': seconds of runtime time >= 0", v);
                return -1;
            }
        } else if (k == 9 && strncmp(o, "stall_for", 9) == 0) {
            if (parse_seconds(v, &R.stall_for_ns) != 0) {
                snprintf(why, len, "stall_for = '%.40s': seconds >= 0", v);
                return -1;
            }
        } else {
            snprintf(why, len, "unknown option '%.60s' (file, url, capacity, stall_at, stall_for)", o);
            return -1;
        }
    }
    if (R.stall_for_ns > 0 && R.stall_at_ns < 0) {
        snprintf(why, len, "stall_for without stall_at");
        return -1;
    }
    return 0;
}

static int nv;
static void add(const char *fmt, int i, void *out)
{
    snprintf(R.name_buf[nv], sizeof R.name_buf[nv], fmt, i);
    R.names[nv] = R.name_buf[nv];
    R.outs[nv++] = out;
}

/* The variables (or parts) of one record, and where each lands in R.cur. */
static void record_names(void)
{
    Sample *s = &R.cur;
    nv = 0;
    for (int i = 0; i < AXES; i++) {
        add("Axis_0%d.state.state", i, &s->axis_state[i]);
        add("Axis_0%d.state.s_act", i, &s->s_act[i]);
        add("Axis_0%d.state.v_act", i, &s->v_act[i]);
        add("Axis_0%d.state.torque_act", i, &s->torque_act[i]);
        add("Axis_0%d.state.lag_error", i, &s->lag_error[i]);
        add("Axis_0%d.state.s_set", i, &s->s_set[i]);
        add("gAxis0%d.status.torque_feed", i + 1, &s->torque_feed[i]);
        add("gAxis0%d.command.torque_load", i + 1, &s->torque_load[i]);
        add("Axis_0%d.config.gear_ratio", i, &s->gear_ratio[i]);
    }
    add("Main1.status.state", 0, &s->main_state);
    add("Main1.status.ff", 0, &s->ff);
    add("Main1.status.model", 0, &s->model);
    add("Main1.status.error", 0, &s->main_error);
    add("Main1.status.p_set", 0, s->p_set);
    add("Main1.status.p_act", 0, s->p_act);
    add("Main1.status.pos_error", 0, &s->pos_error);
    add("Main1.status.theta", 0, s->theta);
    add("Main1.status.dtheta", 0, s->dtheta);
    add("Main1.status.torque_ff", 0, s->torque_ff);
    add("Main1.status.message", 0, s->message);
    add("Main1.status.message_code", 0, &s->message_code);
    add("Main1.param.generation", 0, &s->param_generation);
    add("NeWmoving.output.seq", 0, &s->dm1_seq);
    add("NeWmoving.output.tau", 0, s->dm1_tau);
    add("NeWmoving.output.valid", 0, &s->dm1_valid);
    add("NewDynamic.output.seq", 0, &s->dm2_seq);
    add("NewDynamic.output.tau", 0, s->dm2_tau);
    add("NewDynamic.output.valid", 0, &s->dm2_valid);
    add("Main1.command.counter", 0, &s->cmd_counter);
    add("Main1.command.code", 0, &s->cmd_code);
    add("Main1.command.client", 0, &s->cmd_client);
    add("Main1.command.request", 0, &s->cmd_request);
    add("Main1.reply.ack_counter", 0, &s->ack_counter);
    add("Main1.reply.accepted", 0, &s->accepted);
    add("Main1.reply.reason", 0, s->reason);
    add("Main1.reply.code", 0, &s->reply_code);
    add("Main1.reply.client", 0, &s->reply_client);
    add("Main1.reply.request", 0, &s->reply_request);
}

static int recorder_start(PlcRuntime *rt, char *why, size_t len, void *user)
{
    (void)user;
    char err[256];
    record_names();
    R.rec = plc_client_record_open(rt, R.names, nv, R.capacity, err, sizeof err);
    if (R.rec < 0) {
        snprintf(why, len, "the per-cycle record: %s", err);
        return -1;
    }
    if (R.url[0]) {
        R.lcm = lcm_create(R.url);
        if (!R.lcm) {
            snprintf(why, len, "url = '%.200s': LCM refused the provider", R.url);
            return -1;
        }
    } else {
        R.log = lcm_eventlog_create(R.path, "w");
        if (!R.log) {
            snprintf(why, len, "file = '%.200s': cannot write: %s", R.path, strerror(errno));
            return -1;
        }
    }
    return 0;
}

/* One encoded message on channel, stamped t_ns (the event log's timestamp is runtime
 * time in microseconds, so lcm-logplayer replays at the runtime's pace). */
static void put(const char *channel, const void *buf, int n, int64_t t_ns)
{
    int rc;
    if (R.lcm) {
        rc = lcm_publish(R.lcm, channel, buf, (unsigned)n);
    } else {
        lcm_eventlog_event_t ev;
        ev.eventnum = R.eventnum++;
        ev.timestamp = t_ns / 1000;
        ev.channellen = (int32_t)strlen(channel);
        ev.datalen = n;
        ev.channel = (char *)channel;
        ev.data = (void *)buf;
        rc = lcm_eventlog_write_event(R.log, &ev);
    }
    if (rc != 0 && !R.failed) {
        R.failed = 1;
        fprintf(stderr, "plc: service 'lcm': writing %s failed: later messages may be lost\n",
                channel);
    }
    R.stats.messages++;
    R.stats.bytes += (uint64_t)n;
}

static void put_event(const PlcCycleRecord *r, const char *kind, int code, int client,
                      int request, int accepted, const char *text)
{
    uint8_t buf[MSG_MAX];
    plc_lcm_event_t e;
    e.seq = R.seq_event++;
    e.cycle = (int64_t)r->cycle;
    e.t_ns = r->t_ns;
    e.kind = (char *)kind;
    e.code = code;
    e.client = client;
    e.request = request;
    e.accepted = (int8_t)(accepted != 0);
    e.text = (char *)text;
    int n = plc_lcm_event_t_encode(buf, 0, sizeof buf, &e);
    if (n > 0)
        put(PLC_LCM_EVENT_CHANNEL, buf, n, r->t_ns);
    R.stats.events++;
}

static void put_gap(uint64_t first, uint64_t count, int64_t t_ns)
{
    uint8_t buf[256];
    plc_lcm_gap_t g = {R.seq_gap++, (int64_t)first, (int64_t)count, t_ns};
    int n = plc_lcm_gap_t_encode(buf, 0, sizeof buf, &g);
    if (n > 0)
        put(PLC_LCM_GAP_CHANNEL, buf, n, t_ns);
    R.stats.gaps++;
    R.stats.lost += count;
    R.gaps_told += count;
}

/* What changed since the last record: a command, its answer, an error, a parameter set. */
static void events_of(const PlcCycleRecord *r)
{
    const Sample *s = &R.cur, *l = &R.last;
    char text[TEXT_MAX + 1];
    if (!R.have_last)
        return;
    if (s->cmd_counter != l->cmd_counter)
        put_event(r, "command", s->cmd_code, (int)s->cmd_client, (int)s->cmd_request, 0, "");
    if (s->ack_counter != l->ack_counter) {
        snprintf(text, sizeof text, "%.*s", TEXT_MAX - 1, s->reason);
        put_event(r, "answer", s->reply_code, (int)s->reply_client, (int)s->reply_request,
                  s->accepted, text);
    }
    if ((s->main_error && !l->main_error) || (s->message_code != l->message_code && s->message_code != 0)
        || memcmp(s->message, l->message, TEXT_MAX) != 0) {
        if (s->message[0] || s->main_error) {
            snprintf(text, sizeof text, "%.*s", TEXT_MAX - 1, s->message);
            put_event(r, "error", s->message_code, 0, 0, 0, text);
        }
    }
    if (s->param_generation != l->param_generation)
        put_event(r, "param", (int)s->param_generation, 0, 0, 0, "");
}

/* The forces in force, as one text; an event when it changed. */
static void forces_of(PlcRuntime *rt, const PlcCycleRecord *r)
{
    PlcForceInfo f[FORCES_MAX];
    char text[sizeof R.forced_text];
    int n = plc_client_forced(rt, f, FORCES_MAX);
    if (n < 0)
        return;
    text[0] = '\0';
    size_t used = 0;
    for (int i = 0; i < n && used + 1 < sizeof text; i++) {
        int w = snprintf(text + used, sizeof text - used, "%s%s=%s by %s", i ? "; " : "",
                         f[i].path, f[i].value, f[i].who);
        if (w < 0)
            break;
        used += (size_t)w < sizeof text - used ? (size_t)w : sizeof text - used - 1;
    }
    if (n != R.nforced || strcmp(text, R.forced_text) != 0) {
        put_event(r, "force", n, 0, 0, 0, text);
        R.nforced = n;
        snprintf(R.forced_text, sizeof R.forced_text, "%s", text);
    }
}

static void put_cycle(PlcRuntime *rt, const PlcCycleRecord *r, int violation)
{
    uint8_t buf[MSG_MAX];
    const Sample *s = &R.cur;
    plc_lcm_cycle_t c;
    memset(&c, 0, sizeof c);
    c.seq = R.seq_cycle++;
    c.cycle = (int64_t)r->cycle;
    c.t_ns = r->t_ns;
    c.gap_before = (int64_t)r->gap_before;
    for (int i = 0; i < AXES; i++) {
        c.s_set[i] = s->s_set[i];
        c.s_act[i] = s->s_act[i];
        c.v_act[i] = s->v_act[i];
        c.torque_ff[i] = s->torque_load[i];
        c.torque_feed[i] = s->torque_feed[i];
        c.torque_drive[i] = s->torque_act[i];
        c.lag_error[i] = s->lag_error[i];
        c.axis_state[i] = s->axis_state[i];
        c.gear_ratio[i] = s->gear_ratio[i];
        c.theta_set[i] = s->theta[i];
        c.dtheta_set[i] = s->dtheta[i];
        c.tau_dm1[i] = s->dm1_tau[i];
        c.tau_dm2[i] = s->dm2_tau[i];
        c.tau_exact[i] = s->model == MODEL_EXACT ? s->torque_ff[i] : 0.0;
    }
    c.dm1_new = (int8_t)(!R.have_last || s->dm1_seq != R.last.dm1_seq);
    c.dm1_valid = (int8_t)(s->dm1_valid != 0);
    c.dm2_new = (int8_t)(!R.have_last || s->dm2_seq != R.last.dm2_seq);
    c.dm2_valid = (int8_t)(s->dm2_valid != 0);
    c.exact_valid = (int8_t)(s->model == MODEL_EXACT);
    for (int k = 0; k < 3; k++) {
        c.p_set[k] = s->p_set[k];
        c.p_act[k] = s->p_act[k];
    }
    c.pos_error = s->pos_error;
    c.main_state = s->main_state;
    c.ff_source = s->ff;
    c.model = s->model;
    c.violation = (int8_t)(violation != 0);
    c.violations = (int64_t)R.violations;
    (void)rt;
    int n = plc_lcm_cycle_t_encode(buf, 0, sizeof buf, &c);
    if (n > 0)
        put(PLC_LCM_CYCLE_CHANNEL, buf, n, r->t_ns);
    R.stats.cycles++;
}

/* Everything the ring holds (at most its capacity: bounded), oldest first. */
static void drain(PlcRuntime *rt)
{
    PlcCycleRecord r;
    uint64_t v = plc_client_violations(rt);
    int violation = v != R.violations;
    R.violation_pending |= violation;   /* flagged on the next cycle written */
    if (violation) {
        PlcCycleRecord at = {R.stats.last_cycle, R.stats.last_t_ns, 0};
        put_event(&at, "violation", (int)(v - R.violations), 0, 0, 0, "cycle-time violation");
    }
    R.violations = v;
    int k;
    for (k = 0; k < R.capacity + 1; k++) {
        if (plc_client_record_read(rt, R.rec, &r, R.outs) != 1)
            break;
        if (r.gap_before > 0)
            put_gap(r.cycle - r.gap_before, r.gap_before, r.t_ns);
        events_of(&r);
        if (k == 0)
            forces_of(rt, &r);
        put_cycle(rt, &r, R.violation_pending);
        R.violation_pending = 0;
        R.last = R.cur;
        R.have_last = 1;
        R.stats.last_cycle = r.cycle;
        R.stats.last_t_ns = r.t_ns;
    }
    if ((uint64_t)k > R.stats.most_waiting)
        R.stats.most_waiting = (uint64_t)k;
}

static void recorder_poll(PlcRuntime *rt, int64_t t_ns, void *user)
{
    (void)user;
    if (R.stall_at_ns >= 0 && t_ns >= R.stall_at_ns && t_ns < R.stall_at_ns + R.stall_for_ns)
        return;   /* the consumer stalled on purpose: the ring fills and overflows */
    drain(rt);
}

static void recorder_stop(PlcRuntime *rt, void *user)
{
    (void)user;
    drain(rt);
    uint64_t lost = plc_client_record_lost(rt, R.rec);
    if (lost > R.gaps_told)   /* dropped after the last record read: no later record tells */
        put_gap(R.stats.last_cycle + 1, lost - R.gaps_told, R.stats.last_t_ns);
    fprintf(stderr, "plc: service 'lcm': %llu cycles, %llu events, %llu gaps (%llu cycles lost), "
            "%llu bytes to %s; at most %llu records waiting at a poll (a ring of %d)\n",
            (unsigned long long)R.stats.cycles, (unsigned long long)R.stats.events,
            (unsigned long long)R.stats.gaps, (unsigned long long)R.stats.lost,
            (unsigned long long)R.stats.bytes, R.url[0] ? R.url : R.path,
            (unsigned long long)R.stats.most_waiting, R.capacity);
    if (R.log)
        lcm_eventlog_destroy(R.log);
    if (R.lcm)
        lcm_destroy(R.lcm);
    R.log = NULL;
    R.lcm = NULL;
}

void lcm_recorder_stats(LcmRecorderStats *out)
{
    *out = R.stats;
}

int lcm_recorder_register(void)
{
    PlcService s = {LCM_RECORDER_SERVICE, recorder_declare, recorder_start, recorder_poll,
                    recorder_stop, 0, NULL};
    return plc_service_register(&s) == PLC_OK ? 0 : -1;
}
