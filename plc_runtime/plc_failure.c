/* plc_failure.c -- the failure channel: plc_fail (cyclic code raises a status and a message,
 * the reaction follows its severity) over per-class rings with a single writer, many readers
 * and a sequence lock per slot. Every loop is bounded by the ring size or PLC_FAILURE_RETRIES. */
#include "plc_runtime/plc_failure.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "plc_runtime/plc_clock.h"
#include "plc_runtime/plc_runtime.h"

#define PLC_FAILURE_RETRIES 8
#define PLC_FAILURE_CLASSES_MAX 16

void plc_failure_push(PlcFailureRing *r, const PlcFailure *f)
{
    uint64_t h = r->head;
    PlcFailureSlot *s = &r->slot[h % PLC_FAILURE_SLOTS];
    uint32_t st = s->stamp;
    __atomic_store_n(&s->stamp, st + 1, __ATOMIC_RELAXED); /* odd: being written */
    __atomic_thread_fence(__ATOMIC_RELEASE);
    s->index = h;
    memcpy(&s->f, f, sizeof *f);
    __atomic_store_n(&s->stamp, st + 2, __ATOMIC_RELEASE);
    __atomic_store_n(&r->head, h + 1, __ATOMIC_RELEASE);
}

int plc_failure_get(const PlcFailureRing *r, uint64_t index, PlcFailure *out)
{
    const PlcFailureSlot *s = &r->slot[index % PLC_FAILURE_SLOTS];
    for (int attempt = 0; attempt < PLC_FAILURE_RETRIES; attempt++) {
        uint32_t s1 = __atomic_load_n(&s->stamp, __ATOMIC_ACQUIRE);
        if (s1 & 1)
            continue;
        uint64_t idx = s->index;
        memcpy(out, &s->f, sizeof *out);
        __atomic_thread_fence(__ATOMIC_ACQUIRE);
        if (__atomic_load_n(&s->stamp, __ATOMIC_RELAXED) == s1)
            return idx == index ? 0 : -1;
    }
    return -1;
}

/* The newest readable failure of ring r below *next (moving *next down); 0 or -1 if none. */
static int newest_below(const PlcFailureRing *r, uint64_t *next, uint64_t floor, PlcFailure *out)
{
    while (*next > floor) {
        (*next)--;
        if (plc_failure_get(r, *next, out) == 0)
            return 0;
    }
    return -1;
}

int plc_failure_merge(const PlcFailureRing *const *rings, int nrings, PlcFailure *out, int max)
{
    PlcFailure cur[PLC_FAILURE_CLASSES_MAX];
    uint64_t next[PLC_FAILURE_CLASSES_MAX], floor[PLC_FAILURE_CLASSES_MAX];
    int have[PLC_FAILURE_CLASSES_MAX], n = 0;
    if (nrings > PLC_FAILURE_CLASSES_MAX)
        nrings = PLC_FAILURE_CLASSES_MAX;
    for (int c = 0; c < nrings; c++) {
        next[c] = __atomic_load_n(&rings[c]->head, __ATOMIC_ACQUIRE);
        floor[c] = next[c] > PLC_FAILURE_SLOTS ? next[c] - PLC_FAILURE_SLOTS : 0;
        have[c] = newest_below(rings[c], &next[c], floor[c], &cur[c]) == 0;
    }
    while (n < max) { /* bounded: each pass consumes one of at most nrings * SLOTS entries */
        int best = -1;
        for (int c = 0; c < nrings; c++)
            if (have[c] && (best < 0 || cur[c].seq > cur[best].seq))
                best = c;
        if (best < 0)
            break;
        out[n++] = cur[best];
        have[best] = newest_below(rings[best], &next[best], floor[best], &cur[best]) == 0;
    }
    return n;
}

const char *plc_severity_name(PlcSeverity s)
{
    switch (s) {
    case PLC_FAIL_WARNING: return "warning";
    case PLC_FAIL_ERROR: return "error";
    case PLC_FAIL_FATAL: return "fatal";
    }
    return "?";
}

/* --- the API (plc_api.h) ------------------------------------------------------------------- */

int plc_fail(PlcContext *ctx, PlcSeverity severity, int status, const char *fmt, ...)
{
    if (!ctx || ctx->class_index >= PLC_CLASS_COUNT || !fmt ||
        (severity != PLC_FAIL_WARNING && severity != PLC_FAIL_ERROR && severity != PLC_FAIL_FATAL))
        return PLC_ERR_ARG;
    PlcRuntime *rt = ctx->rt;
    PlcFailure f;
    f.seq = __atomic_add_fetch(&rt->failure_seq, 1, __ATOMIC_RELAXED);
    f.t_ns = rt->emulated ? (ctx->now_ns > ctx->release_ns ? ctx->now_ns : ctx->release_ns)
                          : (rt->epoch_ns ? plc_mono_ns() - rt->epoch_ns : 0);
    f.task_class = ctx->class_index + 1;
    snprintf(f.program, sizeof f.program, "%s",
             ctx->current >= 0 ? plc_runtime_program_name(rt, rt->cfg.cls[ctx->class_index].program[ctx->current])
                               : "(runtime)");
    f.severity = severity;
    f.status = status;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(f.msg, sizeof f.msg, fmt, ap);
    va_end(ap);
    plc_failure_push(&ctx->failures, &f);
    if (severity == PLC_FAIL_FATAL ||
        (severity == PLC_FAIL_ERROR && rt->cfg.failure_reaction == PLC_REACT_SERVICE)) {
        /* As a violation does: the flag now, the hooks from the supervisor. */
        __atomic_store_n(&rt->service_mode, 1, __ATOMIC_RELEASE);
        if (rt->wake)
            rt->wake(rt->wake_arg);
    }
    return PLC_OK;
}

int plc_failures_latest(const PlcContext *ctx, PlcFailure *out, int max)
{
    if (!ctx || !out || max < 0)
        return PLC_ERR_ARG;
    const PlcFailureRing *rings[PLC_CLASS_COUNT];
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        rings[c] = &ctx->rt->ctx[c].failures;
    return plc_failure_merge(rings, PLC_CLASS_COUNT, out, max);
}
