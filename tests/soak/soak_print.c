/* soak_print.c -- a soak run's figures as text (docs/hardening.md): virtual time,
 * commands by kind, faults, extremes against the bounds, heap, invariant violations and the
 * first one with the seed that replays it. */
#include <inttypes.h>
#include <stdio.h>

#include "tests/soak/soak.h"

static const char *const NAMES[SOAK_CODES] = {
    "none", "MOVE", "HOME", "JOG_LINE", "JOG_CIRCLE", "JOG_SPEED", "STOP", "RESET", "FF_SOURCE",
    "PARAM_SET", "MOTORS_ON", "MOTORS_OFF"};
static const char *const STATES[7] = {"WAIT", "CHECK_WORKSPACE", "MOVING", "REF_CHANGE",
                                      "JOGGING", "STOPPING", "ERROR"};

void soak_print(FILE *f, const SoakStats *s)
{
    fprintf(f, "soak: seed %" PRIu64 "\n", s->seed);
    fprintf(f, "virtual time: %.1f s = %.3f h (%.0f s wall, %.1f x real time), %" PRIu64
            " bus instants checked, robot in motion %.1f %% of them\n", s->virtual_s,
            s->virtual_s / 3600.0, s->wall_s, s->wall_s > 0 ? s->virtual_s / s->wall_s : 0.0,
            s->instants, s->instants ? 100.0 * (double)s->moving_instants / (double)s->instants : 0.0);
    fprintf(f, "commands: %" PRIu64 " sent, %" PRIu64 " answered%s; meant to be refused %" PRIu64
            ", refused %" PRIu64 "; motions %" PRIu64 ", stopped by STOP %" PRIu64 "\n",
            s->commands, s->answered, s->in_flight ? " (1 in flight when the run ended)" : "",
            s->meant_invalid, s->invalid_refused, s->motions, s->stops_commanded);
    for (int c = 1; c < SOAK_CODES; c++)
        fprintf(f, "  %-10s sent %8" PRIu64 "  accepted %8" PRIu64 "  refused %8" PRIu64 "\n",
                NAMES[c], s->sent[c], s->accepted[c], s->refused[c]);
    if (s->sent[0])
        fprintf(f, "  %-10s sent %8" PRIu64 "  refused %8" PRIu64 " (unknown codes)\n", "other",
                s->sent[0], s->refused[0]);
    fprintf(f, "paths the workspace check must refuse %" PRIu64 ", refused by it %" PRIu64
            " (a STOP or fault during the check decides none)\n", s->ws_meant, s->ws_refusals);
    fprintf(f, "jogs back into the workspace after a border stop: %" PRIu64 "\n", s->jogs_back);
    fprintf(f, "parameter sets: %" PRIu64 " applied, %" PRIu64 " refused\n", s->params_applied,
            s->params_refused);
    fprintf(f, "faults injected: %" PRIu64 " (class-#1 overruns %" PRIu64 ", class-#3 overruns %"
            PRIu64 ", encoder faults %" PRIu64 "), recovered %" PRIu64 "; cycle-time violations %"
            PRIu64 ", service-mode resets %" PRIu64 ", stops latched %" PRIu64 " (unprompted %"
            PRIu64 ")\n", s->faults[0] + s->faults[1] + s->faults[2], s->faults[0], s->faults[1],
            s->faults[2], s->recovered, s->violations_runtime, s->service_resets, s->error_stops,
            s->unprompted_stops);
    fprintf(f, "extremes: motor torque %.3f N m, motor speed %.1f rad/s, TCP outside the "
            "workspace by %.3g m (during stops %.3g m)\n", s->max_torque_nm, s->max_speed_rad_s,
            s->max_ws_excess_m, s->max_ws_excess_stop_m);
    fprintf(f, "answers: within %" PRIu64 " instants (PARAM_SET %" PRIu64 ")\n",
            s->max_answer_cycles, s->max_answer_cycles_param);
    fprintf(f, "longest in a state (instants):");
    for (int k = 1; k < 7; k++)
        fprintf(f, " %s %" PRIu64, STATES[k], s->max_state_cycles[k]);
    fprintf(f, "\n");
    if (s->heap_counted)
        fprintf(f, "heap: %lld allocations after the warm-up; %lld bytes in use then, %lld at the end\n",
                s->heap_allocs_after_warmup, s->heap_bytes_warmup, s->heap_bytes_end);
    else
        fprintf(f, "heap: allocations not counted (sanitizer build); %lld bytes in use after the "
                "warm-up, %lld at the end\n", s->heap_bytes_warmup, s->heap_bytes_end);
    fprintf(f, "invariant violations: %" PRIu64 "\n", s->violations);
    if (s->violations)
        fprintf(f, "first violation (seed %" PRIu64 "): %s\n", s->seed, s->first_violation);
}
