/* plc_image.c -- process variables and their consistent hand-over between task classes.
 * Single writer per producer buffer, so a preempted writer never blocks a reader: the reader
 * always finds one complete buffer. Retries are bounded (cyclic code has no unbounded loop). */
#include "plc_runtime/plc_image.h"

#include <stdio.h>
#include <string.h>

int plc_pv_table_declare(PlcPvTable *t, const char *name, int owner, double initial)
{
    if (!name || !name[0] || strlen(name) >= PLC_PV_NAME_MAX || owner < 0 || owner >= PLC_PRODUCERS)
        return PLC_ERR_ARG;
    if (plc_pv_table_find(t, name) >= 0)
        return PLC_ERR_DUPLICATE;
    if (t->count >= PLC_PV_MAX)
        return PLC_ERR_FULL;
    int id = t->count++;
    snprintf(t->name[id], sizeof t->name[id], "%s", name);
    t->owner[id] = owner;
    t->initial[id] = initial;
    return id;
}

int plc_pv_table_find(const PlcPvTable *t, const char *name)
{
    if (!name)
        return PLC_ERR_ARG;
    for (int i = 0; i < t->count; i++)
        if (strcmp(t->name[i], name) == 0)
            return i;
    return PLC_ERR_NOT_FOUND;
}

void plc_pv_table_seal(PlcPvTable *t)
{
    for (int p = 0; p < PLC_PRODUCERS; p++)
        t->producer[p].n = 0;
    for (int i = 0; i < t->count; i++) {
        PlcProducer *pr = &t->producer[t->owner[i]];
        pr->ids[pr->n++] = i;
        pr->val[0][i] = pr->val[1][i] = t->initial[i];
    }
}

void plc_pv_publish(PlcPvTable *t, int p, const double *image)
{
    PlcProducer *pr = &t->producer[p];
    if (pr->n == 0)
        return;
    uint64_t g = __atomic_load_n(&pr->gen, __ATOMIC_RELAXED);
    /* The buffer written now is the one a reader may still copy from since the previous
     * publish: keep these stores after that gen store (free on x86, a barrier elsewhere),
     * so a reader that overlaps them always sees gen moved and retries. */
    __atomic_thread_fence(__ATOMIC_RELEASE);
    double *dst = pr->val[(g + 1) & 1];
    for (int k = 0; k < pr->n; k++)
        dst[pr->ids[k]] = image[pr->ids[k]];
    __atomic_store_n(&pr->gen, g + 1, __ATOMIC_RELEASE);
}

/* Copy into a scratch buffer and take it only when no publish overtook the copy: when the
 * retries run out the class keeps its previous copy (stale but consistent, and counted). */
static int copy_from(PlcProducer *pr, double *image)
{
    double scratch[PLC_PV_MAX];
    for (int attempt = 0; attempt < PLC_COPY_RETRIES; attempt++) {
        uint64_t g1 = __atomic_load_n(&pr->gen, __ATOMIC_ACQUIRE);
        const volatile double *src = pr->val[g1 & 1];
        for (int k = 0; k < pr->n; k++)
            scratch[k] = src[pr->ids[k]];
        __atomic_thread_fence(__ATOMIC_ACQUIRE);
        if (__atomic_load_n(&pr->gen, __ATOMIC_RELAXED) == g1) {
            for (int k = 0; k < pr->n; k++)
                image[pr->ids[k]] = scratch[k];
            return 0;
        }
    }
    return -1;
}

void plc_pv_latch(PlcPvTable *t, int self, double *image)
{
    for (int p = 0; p < PLC_PRODUCERS; p++) {
        if (p == self || t->producer[p].n == 0)
            continue;
        if (copy_from(&t->producer[p], image) != 0)
            __atomic_add_fetch(&t->stale_copies, 1, __ATOMIC_RELAXED);
    }
}
