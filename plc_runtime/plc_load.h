/* plc_load.h -- synthetic load programs: busy for a configured time each cycle, with
 * optional uniform jitter and a periodic spike, so the runtime can be tried, calibrated and
 * overrun-tested before the application exists. Deterministic (seeded PRNG). */
#ifndef PLC_LOAD_H
#define PLC_LOAD_H

#include <stdint.h>

#include "plc_runtime/plc_api.h"
#include "plc_runtime/plc_config.h"

typedef struct PlcLoadState {
    PlcLoadSpec spec;
    uint32_t rng;
} PlcLoadState;

/* Fill prog (named name) as a load program whose user data is st. */
void plc_load_program(PlcProgram *prog, PlcLoadState *st, const char *name, const PlcLoadSpec *spec);
/* The cost of one cycle: busy + jitter draw + spike when due (advances the PRNG). */
int64_t plc_load_cycle_cost_ns(PlcLoadState *st, uint64_t cycle);
/* Burn this thread's CPU for ns (CPU time, so preemption does not shorten the load). */
void plc_burn_cpu_ns(int64_t ns);

#endif
