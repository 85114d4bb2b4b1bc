/* plc_log.c -- single-producer / single-consumer ring buffer of log messages. */
#include "plc_runtime/plc_log.h"

PlcLogEntry *plc_log_ring_reserve(PlcLogRing *r)
{
    uint32_t head = r->head;
    uint32_t tail = __atomic_load_n(&r->tail, __ATOMIC_ACQUIRE);
    if (head - tail >= PLC_LOG_SLOTS) {
        r->dropped++;
        return NULL;
    }
    return &r->slot[head % PLC_LOG_SLOTS];
}

void plc_log_ring_commit(PlcLogRing *r)
{
    __atomic_store_n(&r->head, r->head + 1, __ATOMIC_RELEASE);
}

const PlcLogEntry *plc_log_ring_peek(PlcLogRing *r)
{
    uint32_t tail = r->tail;
    if (__atomic_load_n(&r->head, __ATOMIC_ACQUIRE) == tail)
        return NULL;
    return &r->slot[tail % PLC_LOG_SLOTS];
}

void plc_log_ring_release(PlcLogRing *r)
{
    __atomic_store_n(&r->tail, r->tail + 1, __ATOMIC_RELEASE);
}

void plc_log_time(FILE *f, int64_t t_ns)
{
    fprintf(f, "[%6lld.%06lld s]", (long long)(t_ns / 1000000000LL),
            (long long)(t_ns % 1000000000LL / 1000));
}
