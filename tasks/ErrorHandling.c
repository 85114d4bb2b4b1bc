/* ErrorHandling.c -- ErrorHandling (ErrorHandling.h): every cycle, after the axis programs,
 * it records axis errors (entering ErrorStop), lag errors over ERROR_LAG_LIMIT_MOTOR, a
 * dynamic model's divergence (Main1 falls back to the exact model), the failures raised with
 * plc_fail and the runtime's safe stop; an error that needs the axes stopped latches
 * ErrorHandling.status.stop until Main1 answers a reset. Bounded work, no allocation. */
#include "tasks/ErrorHandling.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tasks/axis_interface.h"
#include "tasks/main/error_interface.h"
#include "tasks/main/main1_interface.h"
#include "tasks/model_interface.h"
#include "tasks/motion/mc_axis.h"

#define FAILURES_PER_CYCLE 4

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
} ErrorHandling;

static ErrorHandling eh;

static void copy(char *dst, size_t n, const char *src)
{
    size_t k = 0;   /* bounded, NUL-terminated; not snprintf (~700 instructions a call) */
    for (; src[k] && k + 1 < n; k++)
        dst[k] = src[k];
    dst[k] = '\0';
}

static void record(PlcContext *ctx, const char *source, int32_t code, int stops, const char *text)
{
    ErrorList *l = eh.list;
    memmove(&l->entry[1], &l->entry[0], sizeof l->entry[0] * (ERROR_LIST_MAX - 1));
    ErrorEntry *e = &l->entry[0];
    l->count++;
    e->seq = l->count;
    e->t_ns = plc_cycle_start_ns(ctx);
    copy(e->source, sizeof e->source, source);
    e->code = code;
    e->stops = (uint8_t)(stops != 0);
    copy(e->text, sizeof e->text, text);
    if (stops && !eh.status->stop) {
        eh.status->stop = 1;
        eh.status->stops++;
        eh.status->code = code;
        copy(eh.status->text, sizeof eh.status->text, text);
    }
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
    return plc_register_safe_stop(ctx, safe_stop_hook, p) == 0 ? 0 : -1;
}

/* The texts are formatted only when an error is recorded: a snprintf costs ~700 instructions,
 * four a cycle were half of ErrorHandling's class-#1 cost (tasks/README.md, Measured costs). */
static void check_axes(PlcContext *ctx)
{
    static const char *const src[AXIS_COUNT] = {"Axis_00", "Axis_01", "Axis_02", "Axis_03"};
    char text[ERROR_TEXT_MAX];
    for (int i = 0; i < AXIS_COUNT; i++) {
        const AxisState *s = eh.ax[i];
        if (s->state == MC_STATE_ERRORSTOP && eh.axis_state_old[i] != MC_STATE_ERRORSTOP) {
            snprintf(text, sizeof text, "axis %d ErrorStop: %.60s", (i + 1) % 10, s->error_text);
            record(ctx, src[i], s->error_id, 1, text);
        }
        eh.axis_state_old[i] = s->state;
        int over = s->power_on && fabs(s->lag_error) > ERROR_LAG_LIMIT_MOTOR;
        if (over && !eh.lag_over[i]) {
            snprintf(text, sizeof text, "axis %d lag error %.3f rad over %.3f rad", (i + 1) % 10,
                     s->lag_error, ERROR_LAG_LIMIT_MOTOR);
            record(ctx, src[i], ERR_CODE_LAG, 1, text);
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
            record(ctx, src[k], ERR_CODE_DIVERGED, 0,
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
        record(ctx, f[k].program, f[k].status, f[k].severity != PLC_FAIL_WARNING, f[k].msg);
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
    if (eh.safe_stop && !eh.safe_stop_listed) {
        eh.safe_stop_listed = 1;
        eh.status->safe_stop = 1;
        record(ctx, "runtime", ERR_CODE_SAFE_STOP, 1,
               "cycle-time violation: safe stop, the axes decelerate (MC_Stop)");
    }
    if (!eh.models_looked_up)
        find_models(ctx);
    check_axes(ctx);
    check_models(ctx);
    check_failures(ctx);
}

const PlcProgram error_handling_program = {"ErrorHandling", eh_init, eh_cyclic, NULL, &eh};
