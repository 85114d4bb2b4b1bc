/* plc_record.h -- the per-cycle record's ring (plc_client_record_open): single producer
 * (class #1 at its hand-over), single consumer (a recorder), bounded and lock free; a full
 * ring drops the cycle's record and counts it, so the consumer learns every gap. */
#ifndef PLC_RECORD_H
#define PLC_RECORD_H

#include <stdint.h>

typedef struct PlcRecordField {
    uint32_t arena_off;          /* where the value is in class #1's image */
    uint32_t slot_off;           /* and in a slot */
    uint32_t size;
} PlcRecordField;

typedef struct PlcRecordRing {
    int nfields;
    PlcRecordField *field;       /* nfields, in declared order (the consumer's outs) */
    int nruns;
    PlcRecordField *run;         /* what class #1 copies: adjacent fields merged */
    uint32_t capacity;           /* slots */
    uint32_t slot_bytes;         /* header and values, whole words */
    uint8_t *slots;              /* capacity x slot_bytes */
    /* class #1's side */
    volatile uint64_t head;      /* records written */
    uint32_t head_slot;          /* head % capacity */
    uint64_t gap;                /* dropped since the last record written */
    volatile uint64_t lost;      /* dropped in all */
    char pad[64];                /* the consumer's line apart from class #1's */
    /* the consumer's side */
    volatile uint64_t tail;      /* records read */
    uint32_t tail_slot;
} PlcRecordRing;

/* Class #1, at its hand-over: one record of image (class #1's), or a counted drop. No
 * heap, no lock, no wait; nruns copies. */
void plc_record_fill(PlcRecordRing *r, const uint8_t *image, uint64_t cycle, int64_t t_ns);

#endif
