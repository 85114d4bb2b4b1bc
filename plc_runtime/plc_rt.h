/* plc_rt.h -- real-time mode on Linux: one SCHED_FIFO thread per task class (priorities in
 * class order), absolute-time clock_nanosleep on CLOCK_MONOTONIC, mlockall, pre-faulted
 * stacks, CPU affinity from the configuration, and a watchdog that catches a class still
 * running at cycle + tolerance. Falls back to ordinary threads (said once) without rights. */
#ifndef PLC_RT_H
#define PLC_RT_H

#include "plc_runtime/plc_runtime.h"
#include "plc_runtime/plc_trace.h"

typedef struct PlcRtReport {
    int realtime;           /* 1: SCHED_FIFO threads; 0: ordinary threads */
    int locked;             /* mlockall succeeded */
    char note[256];         /* why not, when not */
    int cpu_warned;         /* a configured CPU does not exist (said once) */
} PlcRtReport;

/* Run after plc_runtime_init until a limit, *lim->stop, or (with --cycles) service mode.
 * trace may be NULL (events are kept in memory and written at the end). */
int plc_rt_run(PlcRuntime *rt, const PlcRunLimits *lim, PlcTrace *trace, PlcRtReport *rep);

#endif
