/* plc_trace.h -- the timeline of a run, in Chrome trace-event JSON (chrome://tracing,
 * Perfetto UI: one lane per task class, one slice per program piece and per class cycle, an
 * instant event per cycle-time violation) or, for a FILE ending in .vcd, as a Value Change
 * Dump for GTKWave. Times come from integer ns: an emulated run gives a byte-identical file. */
#ifndef PLC_TRACE_H
#define PLC_TRACE_H

#include <stdint.h>
#include <stdio.h>

#include "plc_runtime/plc_config.h"

typedef struct PlcVcdChange { int64_t t; uint32_t seq; int var; int value; } PlcVcdChange;

typedef struct PlcTrace {
    FILE *f;
    uint64_t events;
    int vcd;                    /* 1: Value Change Dump, collected and sorted at close */
    const PlcConfig *cfg;
    PlcVcdChange *changes;
    size_t nchanges, cap;
    int truncated;
} PlcTrace;

/* 0, or -1 when the file cannot be created (err says why). */
int plc_trace_open(PlcTrace *t, const char *path, const PlcConfig *cfg, const char *mode_name,
                   char *err, size_t errlen);
void plc_trace_slice(PlcTrace *t, int class_index, const char *name, const char *cat,
                     uint64_t cycle, int64_t start_ns, int64_t dur_ns);
void plc_trace_instant(PlcTrace *t, int class_index, const char *name, uint64_t cycle,
                       int64_t t_ns);
void plc_trace_close(PlcTrace *t);

#endif
