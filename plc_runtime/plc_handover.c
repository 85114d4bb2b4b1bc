/* plc_handover.c -- class #1's hand-over as the non-cyclic world sees it: the records filled
 * (plc_record.c), the hand-over count, and the clients waiting for it woken on a futex
 * (Linux), which class #1 posts without a lock and never waits on. */
#define _GNU_SOURCE /* syscall */
#include <limits.h>
#include <linux/futex.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include "plc_runtime/plc_clock.h"
#include "plc_runtime/plc_runtime.h"

static void futex_wake_all(volatile uint32_t *word)
{
    syscall(SYS_futex, word, FUTEX_WAKE_PRIVATE, INT_MAX, NULL, NULL, 0);
}

/* Sleeps while *word == seen, at most rel; a wake, a changed word, a signal or the time-out
 * end it (the caller looks again). */
static void futex_wait(volatile uint32_t *word, uint32_t seen, int64_t rel_ns)
{
    struct timespec ts = {(time_t)(rel_ns / 1000000000LL), (long)(rel_ns % 1000000000LL)};
    syscall(SYS_futex, word, FUTEX_WAIT_PRIVATE, seen, &ts, NULL, 0);
}

void plc_handover_class1(PlcRuntime *rt)
{
    const PlcContext *ctx = &rt->ctx[0];
    int n = __atomic_load_n(&rt->nrecords, __ATOMIC_ACQUIRE);
    for (int i = 0; i < n; i++)
        plc_record_fill(rt->record[i], ctx->image.b, ctx->cycle, ctx->release_ns);
    uint64_t h = rt->handovers + 1; /* written by class #1 only */
    __atomic_store_n(&rt->handovers, h, __ATOMIC_RELEASE);
    /* The count before the futex word, the word before the look at the waiters: a client
     * that saw the old count saw the old word, and either its wait finds the word changed
     * or it was counted here and is woken (both sides sequentially consistent). */
    __atomic_store_n(&rt->handover_word, (uint32_t)h, __ATOMIC_SEQ_CST);
    if (__atomic_load_n(&rt->handover_waiters, __ATOMIC_SEQ_CST) > 0)
        futex_wake_all(&rt->handover_word);
}

uint64_t plc_client_handovers(PlcRuntime *rt)
{
    return rt ? __atomic_load_n(&rt->handovers, __ATOMIC_ACQUIRE) : 0;
}

int plc_client_wait_handover(PlcRuntime *rt, uint64_t after, int64_t timeout_ns,
                             uint64_t *count)
{
    if (!rt || timeout_ns < 0)
        return PLC_ERR_ARG;
    uint64_t h = __atomic_load_n(&rt->handovers, __ATOMIC_ACQUIRE);
    if (h <= after && !rt->emulated && timeout_ns > 0) {
        int64_t end = plc_mono_ns() + timeout_ns;
        __atomic_add_fetch(&rt->handover_waiters, 1, __ATOMIC_SEQ_CST);
        for (;;) {
            uint32_t seen = __atomic_load_n(&rt->handover_word, __ATOMIC_SEQ_CST);
            h = __atomic_load_n(&rt->handovers, __ATOMIC_ACQUIRE);
            int64_t left = end - plc_mono_ns();
            if (h > after || left <= 0)
                break;
            futex_wait(&rt->handover_word, seen, left);
        }
        __atomic_sub_fetch(&rt->handover_waiters, 1, __ATOMIC_SEQ_CST);
    }
    if (count)
        *count = h;
    return h > after;
}
