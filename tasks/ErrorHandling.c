/* ErrorHandling.c -- ErrorHandling (ErrorHandling.h): every cycle, after the axis programs,
 * it records axis errors (entering ErrorStop), lag errors over ERROR_LAG_LIMIT_MOTOR, a
 * dynamic model's divergence (Main1 falls back to the exact model), the failures raised with
 * plc_fail and the runtime's safe stop; an error that needs the axes stopped latches
 * ErrorHandling.status.stop until Main1 answers a reset. An event is queued with its numbers
 * when it is detected and listed (its text built) a cycle later, PUBLISH_PER_CYCLE a cycle, so
 * the cycle of an error builds at most the latched stop's text. Bounded work, no allocation. */
#include "tasks/ErrorHandling.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tasks/axis_interface.h"
#include "tasks/error_text.h"
#include "tasks/main/error_interface.h"
#include "tasks/main/main1_interface.h"
#include "tasks/model_interface.h"
#include "tasks/motion/mc_axis.h"

#define FAILURES_PER_CYCLE 4
/* What one cycle can detect at most: 4 axes x (ErrorStop, lag) + 2 models + 4 failures + the
 * safe stop = 15; the queue holds them all, so nothing is lost when they come together. */
#define PENDING_MAX 16
/* Entries listed per cycle (the list shifted, the entry's text built): one, so that a burst of
 * events spreads over cycles instead of adding up in one (tasks/README.md, Measured costs). */
#define PUBLISH_PER_CYCLE 1

typedef enum { EV_AXIS_STOP, EV_LAG, EV_TEXT } EventKind;

/* An event as detected: the numbers only, its text built when it is listed. */
typedef struct Pending {
    EventKind kind;
    int axis;                       /* 0..3: EV_AXIS_STOP, EV_LAG */
    int32_t code;
    uint8_t stops;
    int64_t t_ns;
    double lag;                     /* rad, motor side: EV_LAG */
    const char *csource, *ctext;    /* a constant source / text, else the copies below */
    char source[ERROR_SOURCE_MAX];
    char text[ERROR_TEXT_MAX];      /* EV_AXIS_STOP: the axis's error_text; EV_TEXT: the text */
} Pending;

typedef struct ErrorHandling {
    const AxisState *ax[AXIS_COUNT];
    const MainStatus *main;
    const ModelOutput *dm[2];
    ErrorStatus *status;
    ErrorList *list;
    int32_t axis_state_old[AXIS_COUNT];
    int lag_over[AXIS_COUNT];
    int diverged_old[2];
    uint64_t failure_seq;      /* the newest failure already listed */
    uint32_t reset_seen;
    volatile int safe_stop;    /* set by the hook (supervisor thread), read here */
    int safe_stop_listed;
    int models_looked_up;
    Pending pending[PENDING_MAX];  /* detected, not yet listed: oldest at head */
    int head, npending;
} ErrorHandling;

static ErrorHandling eh;

static const char *const axis_src[AXIS_COUNT] = {"Axis_00", "Axis_01", "Axis_02", "Axis_03"};

static void copy(char *dst, size_t n, const char *src)
{
    size_t k = 0;   /* bounded, NUL-terminated; not snprintf (~700 instructions a call) */
    for (; src[k] && k + 1 < n; k++)
        dst[k] = src[k];
    dst[k] = '\0';
}

/* The entry's text, the same bytes as before the queue: "axis %d ErrorStop: %.60s",
 * "axis %d lag error %.3f rad over %.3f rad", or the text itself. */
static void format(const Pending *p, char *dst, size_t n)
{
    TextBuf t;
    text_init(&t, dst, n);
    if (p->kind == EV_TEXT) {
        text_str(&t, p->ctext ? p->ctext : p->text, n);
        return;
    }
    text_str(&t, "axis ", 5);
    text_int(&t, (p->axis + 1) % 10);
    if (p->kind == EV_AXIS_STOP) {
        text_str(&t, " ErrorStop: ", 12);
        text_str(&t, p->text, 60);
        return;
    }
    text_str(&t, " lag error ", 11);
    text_fixed3(&t, p->lag);
    text_str(&t, " rad over ", 10);
    text_fixed3(&t, ERROR_LAG_LIMIT_MOTOR);
    text_str(&t, " rad", 4);
}

/* The oldest detected event into the list, newest first. */
static void publish_one(void)
{
    Pending *p = &eh.pending[eh.head];
    ErrorList *l = eh.list;
    memmove(&l->entry[1], &l->entry[0], sizeof l->entry[0] * (ERROR_LIST_MAX - 1));
    ErrorEntry *e = &l->entry[0];
    l->count++;
    e->seq = l->count;
    e->t_ns = p->t_ns;
    copy(e->source, sizeof e->source, p->csource ? p->csource : p->source);
    e->code = p->code;
    e->stops = p->stops;
    format(p, e->text, sizeof e->text);
    eh.head = (eh.head + 1) % PENDING_MAX;
    eh.npending--;
}

/* Detected: queued with its numbers; a stop latches now (Main1 obeys it in the next cycle,
 * with this text), the entry is listed by publish_one in a later cycle. */
static Pending *record(PlcContext *ctx, EventKind kind, int32_t code, int stops)
{
    if (eh.npending == PENDING_MAX)
        publish_one();   /* full (not within one cycle's events): make room, keep the order */
    Pending *p = &eh.pending[(eh.head + eh.npending) % PENDING_MAX];
    eh.npending++;
    p->kind = kind;
    p->code = code;
    p->stops = (uint8_t)(stops != 0);
    p->t_ns = plc_cycle_start_ns(ctx);
    p->csource = p->ctext = NULL;
    return p;
}

static void latch(const Pending *p)
{
    if (p->stops && !eh.status->stop) {
        eh.status->stop = 1;
        eh.status->stops++;
        eh.status->code = p->code;
        format(p, eh.status->text, sizeof eh.status->text);
    }
}

static void record_text(PlcContext *ctx, const char *source, int32_t code, int stops,
                        const char *ctext)
{
    Pending *p = record(ctx, EV_TEXT, code, stops);
    p->csource = source;
    p->ctext = ctext;
    latch(p);
}

static void safe_stop_hook(void *user)
{
    ErrorHandling *p = user;
    p->safe_stop = 1;
}

static int view(PlcContext *ctx, const char *name, const PlcType *t, const void **ptr)
{
    int h = plc_pv_find(ctx, name);
    return h < 0 ? h : plc_pv_view(ctx, h, t, ptr);
}

static int eh_init(PlcContext *ctx, void *user)
{
    ErrorHandling *p = user;
    memset(p, 0, sizeof *p);
    char name[PLC_PV_NAME_MAX];
    for (int i = 0; i < AXIS_COUNT; i++) {
        const void *v;
        snprintf(name, sizeof name, "Axis_0%d.state", i);
        if (view(ctx, name, &axis_state_type, &v) != 0) {
            plc_log(ctx, PLC_LOG_ERROR, "ErrorHandling: %s missing: AxisConfig must run first", name);
            return -1;
        }
        p->ax[i] = v;
        p->axis_state_old[i] = MC_STATE_DISABLED;
    }
    const void *v;
    if (view(ctx, MAIN1_STATUS_PV, &main_status_type, &v) != 0) {
        plc_log(ctx, PLC_LOG_ERROR, "ErrorHandling: %s missing: Main1 must run first", MAIN1_STATUS_PV);
        return -1;
    }
    p->main = v;
    /* The dynamic models are optional (a layout without them); declared by classes #3, #5,
     * whose inits run after class #1's: found on the first cycle. */
    void *w;
    int hs = plc_pv_declare_typed(ctx, ERROR_STATUS_PV, &error_status_type, "", 0, NULL);
    int hl = plc_pv_declare_typed(ctx, ERROR_LIST_PV, &error_list_type, "", 0, NULL);
    if (hs < 0 || hl < 0 || plc_pv_edit(ctx, hs, &error_status_type, &w) != 0)
        return -1;
    p->status = w;
    if (plc_pv_edit(ctx, hl, &error_list_type, &w) != 0)
        return -1;
    p->list = w;
    /* One text built here, in init: the first calls of libm's floor / fma and libc's strnlen
     * resolve their lazy bindings (~700 instructions), which would else land in the cycle
     * of the first error. */
    Pending warm = {.kind = EV_LAG, .lag = 1.0};
    char text[ERROR_TEXT_MAX];
    format(&warm, text, sizeof text);
    return plc_register_safe_stop(ctx, safe_stop_hook, p) == 0 ? 0 : -1;
}

/* The numbers only: the texts are built when the entries are listed (publish_one). */
static void check_axes(PlcContext *ctx)
{
    for (int i = 0; i < AXIS_COUNT; i++) {
        const AxisState *s = eh.ax[i];
        if (s->state == MC_STATE_ERRORSTOP && eh.axis_state_old[i] != MC_STATE_ERRORSTOP) {
            Pending *p = record(ctx, EV_AXIS_STOP, s->error_id, 1);
            p->axis = i;
            p->csource = axis_src[i];
            memcpy(p->text, s->error_text, 61);   /* what "%.60s" shows of it */
            p->text[60] = '\0';
            latch(p);
        }
        eh.axis_state_old[i] = s->state;
        int over = s->power_on && fabs(s->lag_error) > ERROR_LAG_LIMIT_MOTOR;
        if (over && !eh.lag_over[i]) {
            Pending *p = record(ctx, EV_LAG, ERR_CODE_LAG, 1);
            p->axis = i;
            p->csource = axis_src[i];
            p->lag = s->lag_error;
            latch(p);
        }
        eh.lag_over[i] = over;
    }
}

/* The models' outputs, declared by inits that run after class #1's: looked up once, on the
 * first cycle (every init has run by then; a layout without a model keeps NULL). */
static void find_models(PlcContext *ctx)
{
    static const char *const names[2] = {MODEL_PV_DM1, MODEL_PV_DM2};
    for (int k = 0; k < 2; k++) {
        const void *v;
        if (view(ctx, names[k], &model_type_output, &v) == 0)
            eh.dm[k] = v;
    }
    eh.models_looked_up = 1;
}

static void check_models(PlcContext *ctx)
{
    static const char *const src[2] = {"NeWmoving", "NewDynamic"};
    for (int k = 0; k < 2; k++) {
        if (!eh.dm[k])
            continue;
        int d = eh.dm[k]->diverged;
        if (d && !eh.diverged_old[k])
            record_text(ctx, src[k], ERR_CODE_DIVERGED, 0,
                        k == 0 ? "dynamic model 1 diverged: feed-forward from the exact model"
                               : "dynamic model 2 diverged: feed-forward from the exact model");
        eh.diverged_old[k] = d;
    }
}

/* Failures of every class, oldest new one first; an ERROR or FATAL stops the axes. The
 * newest alone first: nothing new (nearly every cycle) costs one copy, not four. */
static void check_failures(PlcContext *ctx)
{
    PlcFailure f[FAILURES_PER_CYCLE];
    if (plc_failures_latest(ctx, f, 1) < 1 || f[0].seq <= eh.failure_seq)
        return;
    int n = plc_failures_latest(ctx, f, FAILURES_PER_CYCLE);
    for (int k = n - 1; k >= 0; k--) {
        if (f[k].seq <= eh.failure_seq)
            continue;
        eh.failure_seq = f[k].seq;
        if (strcmp(f[k].program, "ErrorHandling") == 0)
            continue;
        Pending *p = record(ctx, EV_TEXT, f[k].status, f[k].severity != PLC_FAIL_WARNING);
        copy(p->source, sizeof p->source, f[k].program);
        copy(p->text, sizeof p->text, f[k].msg);
        latch(p);
    }
}

static void eh_cyclic(PlcContext *ctx, void *user)
{
    (void)user;
    if (eh.main->reset_count != eh.reset_seen) {   /* Main1 answered a reset */
        eh.reset_seen = eh.main->reset_count;
        eh.status->stop = 0;
        eh.status->safe_stop = 0;
        eh.status->code = 0;
        eh.status->text[0] = '\0';
        eh.safe_stop = 0;
        eh.safe_stop_listed = 0;
    }
    for (int k = 0; k < PUBLISH_PER_CYCLE && eh.npending > 0; k++)
        publish_one();   /* first: an event detected below is listed from the next cycle */
    if (eh.safe_stop && !eh.safe_stop_listed) {
        eh.safe_stop_listed = 1;
        eh.status->safe_stop = 1;
        record_text(ctx, "runtime", ERR_CODE_SAFE_STOP, 1,
                    "cycle-time violation: safe stop, the axes decelerate (MC_Stop)");
    }
    if (!eh.models_looked_up)
        find_models(ctx);
    check_axes(ctx);
    check_models(ctx);
    check_failures(ctx);
}

const PlcProgram error_handling_program = {"ErrorHandling", eh_init, eh_cyclic, NULL, &eh};
