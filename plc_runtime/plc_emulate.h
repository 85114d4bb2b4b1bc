/* plc_emulate.h -- the emulated X20CP1486 timeline: the configured task classes run on a
 * virtual clock as a single-core fixed-priority preemptive schedule, program costs from the
 * cost model. Deterministic and much faster than real time. */
#ifndef PLC_EMULATE_H
#define PLC_EMULATE_H

#include "plc_runtime/plc_runtime.h"
#include "plc_runtime/plc_trace.h"

/* Run after plc_runtime_init: the services start first and stop at the end. trace may be
 * NULL. Returns 0 (the run ended at a limit or in service mode; the profile and violation
 * records are in rt), or -1 when a service refused to start (said on rt->log_file). */
int plc_emulate_run(PlcRuntime *rt, const PlcRunLimits *lim, PlcTrace *trace);

#endif
