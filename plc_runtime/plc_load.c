/* plc_load.c -- the synthetic load program. On the emulated target it reports its cost;
 * in real time it burns that much CPU time on the host. */
#include "plc_runtime/plc_load.h"

#include <string.h>

#include "plc_runtime/plc_clock.h"

static uint32_t xorshift32(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return *s = x;
}

static uint32_t name_seed(const char *name)
{
    uint32_t h = 2166136261u; /* FNV-1a: a stable seed per program name */
    for (; *name; name++)
        h = (h ^ (uint8_t)*name) * 16777619u;
    return h ? h : 1;
}

int64_t plc_load_cycle_cost_ns(PlcLoadState *st, uint64_t cycle)
{
    int64_t cost = st->spec.busy_ns;
    if (st->spec.jitter_ns > 0)
        cost += (int64_t)(xorshift32(&st->rng) % (uint64_t)(st->spec.jitter_ns + 1));
    if (st->spec.spike_every > 0 && cycle % st->spec.spike_every == 0)
        cost += st->spec.spike_ns;
    return cost;
}

void plc_burn_cpu_ns(int64_t ns)
{
    if (ns <= 0)
        return;
    int64_t end = plc_thread_cpu_ns() + ns;
    /* Bounded: CPU time always advances while this loop runs. */
    while (plc_thread_cpu_ns() < end) {
    }
}

static void load_cyclic(PlcContext *ctx, void *user)
{
    PlcLoadState *st = user;
    int64_t cost = plc_load_cycle_cost_ns(st, plc_cycle_count(ctx));
    if (plc_is_emulated(ctx))
        plc_report_cost_ns(ctx, cost);
    else
        plc_burn_cpu_ns(cost);
}

void plc_load_program(PlcProgram *prog, PlcLoadState *st, const char *name, const PlcLoadSpec *spec)
{
    memset(st, 0, sizeof *st);
    st->spec = *spec;
    st->rng = spec->seed ? spec->seed : name_seed(name);
    memset(prog, 0, sizeof *prog);
    prog->name = name;
    prog->cyclic = load_cyclic;
    prog->user = st;
}
