/* plc_failure.h -- the failure channel's store: one overwrite-on-full ring of the latest
 * failures per task class, written by that class only (lock free, no allocation) and read by
 * the supervisor (printing) and by the application (plc_failures_latest) with a per-slot
 * sequence lock, so a reader never sees half of a failure. */
#ifndef PLC_FAILURE_H
#define PLC_FAILURE_H

#include <stdint.h>

#include "plc_runtime/plc_api.h"

#define PLC_FAILURE_SLOTS 16     /* latest failures kept per class */

typedef struct PlcFailureSlot {
    volatile uint32_t stamp;     /* odd while the class writes the slot */
    uint64_t index;              /* which failure of the class (0-based) the slot holds */
    PlcFailure f;
} PlcFailureSlot;

typedef struct PlcFailureRing {
    volatile uint64_t head;      /* failures raised by the class so far */
    uint64_t printed;            /* the supervisor's cursor */
    uint64_t lost;               /* overwritten before the supervisor printed them */
    PlcFailureSlot slot[PLC_FAILURE_SLOTS];
} PlcFailureRing;

/* Writer (the class itself). */
void plc_failure_push(PlcFailureRing *r, const PlcFailure *f);
/* Failure number `index` of the ring into *out: 0, or -1 when it is overwritten already or
 * being overwritten (bounded retries). */
int plc_failure_get(const PlcFailureRing *r, uint64_t index, PlcFailure *out);
/* The newest failures over the nrings rings, newest first (by seq), at most max; their number. */
int plc_failure_merge(const PlcFailureRing *const *rings, int nrings, PlcFailure *out, int max);

const char *plc_severity_name(PlcSeverity s);

#endif
