/* plc_record.c -- the per-cycle record (plc_client.h, plc_record.h): class #1 writes one slot
 * per hand-over from its own image, the consumer reads them in order; head and tail are the
 * only shared words (release/acquire), a slot belongs to one side at a time. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plc_runtime/plc_runtime.h"

#define HEADER_BYTES 24          /* cycle, t_ns, gap_before */

void plc_record_fill(PlcRecordRing *r, const uint8_t *image, uint64_t cycle, int64_t t_ns)
{
    uint64_t head = r->head; /* written by this thread only */
    if (head - __atomic_load_n(&r->tail, __ATOMIC_ACQUIRE) >= r->capacity) {
        r->gap++; /* full: the consumer learns it with the next record written */
        __atomic_store_n(&r->lost, r->lost + 1, __ATOMIC_RELAXED);
        return;
    }
    uint8_t *slot = r->slots + (size_t)r->head_slot * r->slot_bytes;
    memcpy(slot, &cycle, 8);
    memcpy(slot + 8, &t_ns, 8);
    memcpy(slot + 16, &r->gap, 8);
    for (int i = 0; i < r->nruns; i++)
        memcpy(slot + r->run[i].slot_off, image + r->run[i].arena_off, r->run[i].size);
    r->gap = 0;
    r->head_slot = r->head_slot + 1 == r->capacity ? 0 : r->head_slot + 1;
    __atomic_store_n(&r->head, head + 1, __ATOMIC_RELEASE); /* the slot is the consumer's */
}

static int refuse(char *why, size_t len, int rc, const char *fmt, const char *what)
{
    if (why && len)
        snprintf(why, len, fmt, what);
    return rc;
}

static void free_ring(PlcRecordRing *r)
{
    if (!r)
        return;
    free(r->slots);
    free(r->field);
    free(r->run);
    free(r);
}

/* The fields of names (and the copy runs) into r; the slot's bytes, or 0 with why. */
static uint64_t layout(PlcRuntime *rt, PlcRecordRing *r, const char *const *names, int n,
                       char *why, size_t whylen)
{
    uint64_t bytes = HEADER_BYTES;
    for (int i = 0; i < n; i++) {
        PlcPvRef ref;
        if (!names[i] || plc_client_ref(rt, names[i], &ref) != PLC_OK) {
            refuse(why, whylen, 0, "record: no process variable '%s'",
                   names[i] ? names[i] : "(null)");
            return 0;
        }
        PlcRecordField *f = &r->field[i];
        f->arena_off = rt->pv.var[ref.pv].offset + (uint32_t)ref.offset;
        f->slot_off = (uint32_t)bytes;
        f->size = (uint32_t)plc_type_size(ref.type);
        bytes += (f->size + 7u) / 8u * 8u;
        /* A field that follows the last one in the image and in the slot extends its copy:
         * a block of declarations is one memcpy in the cycle. */
        PlcRecordField *last = r->nruns ? &r->run[r->nruns - 1] : NULL;
        if (last && last->arena_off + last->size == f->arena_off &&
            last->slot_off + last->size == f->slot_off)
            last->size += f->size;
        else
            r->run[r->nruns++] = *f;
    }
    r->nfields = n;
    return bytes;
}

int plc_client_record_open(PlcRuntime *rt, const char *const *names, int n, int capacity,
                           char *why, size_t whylen)
{
    char num[32];
    if (!rt || !names)
        return refuse(why, whylen, PLC_ERR_ARG, "record: %s", "no runtime or no names");
    if (!rt->started)
        return refuse(why, whylen, PLC_ERR_STATE, "record: %s", "open it after plc_runtime_init "
                      "(the variables are declared by then)");
    if (n < 1 || n > PLC_RECORD_VARS_MAX) {
        snprintf(num, sizeof num, "%d", n);
        return refuse(why, whylen, PLC_ERR_ARG, "record: %s variables (1 to "
                      "PLC_RECORD_VARS_MAX = 1024)", num);
    }
    if (capacity < 1 || capacity > PLC_RECORD_CAPACITY_MAX) {
        snprintf(num, sizeof num, "%d", capacity);
        return refuse(why, whylen, PLC_ERR_ARG, "record: capacity %s (1 to "
                      "PLC_RECORD_CAPACITY_MAX = 1048576 records)", num);
    }
    PlcRecordRing *r = calloc(1, sizeof *r);
    if (r) {
        r->field = calloc((size_t)n, sizeof *r->field);
        r->run = calloc((size_t)n, sizeof *r->run);
    }
    if (!r || !r->field || !r->run) {
        free_ring(r);
        return refuse(why, whylen, PLC_ERR_FULL, "record: %s", "out of memory");
    }
    uint64_t bytes = layout(rt, r, names, n, why, whylen);
    if (bytes == 0) {
        free_ring(r);
        return PLC_ERR_NOT_FOUND;
    }
    uint64_t total = bytes * (uint64_t)capacity;
    if (total > PLC_RECORD_BYTES_MAX) {
        free_ring(r);
        snprintf(num, sizeof num, "%llu", (unsigned long long)total);
        return refuse(why, whylen, PLC_ERR_FULL, "record: %s bytes, more than "
                      "PLC_RECORD_BYTES_MAX (256 MiB): fewer records or variables", num);
    }
    /* Touched now: class #1 must not take the page faults (mlockall keeps them). */
    r->slots = malloc((size_t)total);
    if (!r->slots) {
        free_ring(r);
        return refuse(why, whylen, PLC_ERR_FULL, "record: %s", "out of memory");
    }
    memset(r->slots, 0, (size_t)total);
    r->capacity = (uint32_t)capacity;
    r->slot_bytes = (uint32_t)bytes;
    /* Openers take turns on the clients' mutex (class #1 never takes it); class #1 sees the
     * record whole once the count says it is there. */
    pthread_mutex_lock(&rt->ext_lock);
    int id = __atomic_load_n(&rt->nrecords, __ATOMIC_ACQUIRE);
    if (id < PLC_RECORDS_MAX) {
        rt->record[id] = r;
        __atomic_store_n(&rt->nrecords, id + 1, __ATOMIC_RELEASE);
    }
    pthread_mutex_unlock(&rt->ext_lock);
    if (id >= PLC_RECORDS_MAX) {
        free_ring(r);
        return refuse(why, whylen, PLC_ERR_FULL, "record: %s", "PLC_RECORDS_MAX (4) records "
                      "are open already");
    }
    return id;
}

static PlcRecordRing *ring(PlcRuntime *rt, int rec)
{
    if (!rt || rec < 0 || rec >= __atomic_load_n(&rt->nrecords, __ATOMIC_ACQUIRE))
        return NULL;
    return rt->record[rec];
}

int plc_client_record_read(PlcRuntime *rt, int rec, PlcCycleRecord *out, void *const *outs)
{
    PlcRecordRing *r = ring(rt, rec);
    if (!rt || !out || !outs)
        return PLC_ERR_ARG;
    if (!r)
        return PLC_ERR_HANDLE;
    for (int i = 0; i < r->nfields; i++)
        if (!outs[i])
            return PLC_ERR_ARG;
    uint64_t tail = r->tail; /* written by this thread only */
    if (__atomic_load_n(&r->head, __ATOMIC_ACQUIRE) == tail)
        return 0;
    const uint8_t *slot = r->slots + (size_t)r->tail_slot * r->slot_bytes;
    memcpy(&out->cycle, slot, 8);
    memcpy(&out->t_ns, slot + 8, 8);
    memcpy(&out->gap_before, slot + 16, 8);
    for (int i = 0; i < r->nfields; i++)
        memcpy(outs[i], slot + r->field[i].slot_off, r->field[i].size);
    r->tail_slot = r->tail_slot + 1 == r->capacity ? 0 : r->tail_slot + 1;
    __atomic_store_n(&r->tail, tail + 1, __ATOMIC_RELEASE); /* the slot is class #1's again */
    return 1;
}

uint64_t plc_client_record_lost(PlcRuntime *rt, int rec)
{
    PlcRecordRing *r = ring(rt, rec);
    return r ? __atomic_load_n(&r->lost, __ATOMIC_RELAXED) : 0;
}

void plc_record_free_all(PlcRuntime *rt)
{
    for (int i = 0; i < rt->nrecords; i++) {
        free_ring(rt->record[i]);
        rt->record[i] = NULL;
    }
    rt->nrecords = 0;
}
