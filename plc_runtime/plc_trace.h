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

/* bytes: the default size limit of a trace file (~4 virtual hours of load.cfg's JSON): a
 * forgotten --trace on a long run does not fill the disk; --trace-max sets another. */
#define PLC_TRACE_BYTES_DEFAULT (1LL << 30)
#define PLC_TRACE_BYTES_MIN 4096LL   /* the header and the end marker fit */

typedef struct PlcTrace {
    FILE *f;
    char path[512];
    uint64_t events;
    int vcd;                    /* 1: Value Change Dump, collected and sorted at close */
    const PlcConfig *cfg;
    PlcVcdChange *changes;
    size_t nchanges, cap;
    int truncated;              /* VCD: more changes than memory holds */
    int64_t bytes, limit;       /* written so far / the size limit */
    int full;                   /* the limit was reached: no more events, the file says so */
    int64_t full_at_ns;         /* the time of the first event left out */
    int write_errno;            /* the first failed write's errno (0: none) */
} PlcTrace;

/* 0, or -1 when the file cannot be created (err says why). limit_bytes: the size limit
 * (0: PLC_TRACE_BYTES_DEFAULT). */
int plc_trace_open(PlcTrace *t, const char *path, const PlcConfig *cfg, const char *mode_name,
                   int64_t limit_bytes, char *err, size_t errlen);
void plc_trace_slice(PlcTrace *t, int class_index, const char *name, const char *cat,
                     uint64_t cycle, int64_t start_ns, int64_t dur_ns);
void plc_trace_instant(PlcTrace *t, int class_index, const char *name, uint64_t cycle,
                       int64_t t_ns);
/* Ends the file (closing the JSON array, or the VCD's changes) and closes it: 0 complete;
 * 1 complete but cut at the size limit (err says where and how to raise it); -1 a write
 * failed (err says why; the file is incomplete). */
int plc_trace_close(PlcTrace *t, char *err, size_t errlen);

#endif
