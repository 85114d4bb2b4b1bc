/* soak.h -- the soak of the whole application (issue 10, item 7): the task table's programs on
 * the digital twin in emulated X20CP1486 time for hours, driven by a seeded random operator
 * (moves, jogs, stops, resets, parameter sets, motors off and on, injected drive faults and
 * cycle-time violations) through Main1's handshake, with invariants checked at every bus
 * instant from the process variables and the twin's plant (tests/soak/README.md). */
#ifndef SOAK_H
#define SOAK_H

#include <stdint.h>

#include "tasks/main/main1_interface.h"

#define SOAK_CODES 12            /* MainCommandCode 0..11 */
#define SOAK_TEXT_MAX 1024

/* The kinds of fault the operator injects. */
enum { SOAK_FAULT_OVERRUN = 0,   /* a class-#1 program overruns: cycle-time violation, safe stop */
       SOAK_FAULT_OVERRUN_C3,    /* NeWmoving (class #3) overruns its cycle */
       SOAK_FAULT_ENCODER,       /* a resolver delivers no angle: the drive's ENCODER fault */
       SOAK_FAULTS };

typedef struct SoakOptions {
    uint64_t seed;
    double virtual_s;            /* emulated seconds to run */
    const char *config;          /* the task table (default tasks/tasks.cfg of the source tree) */
    int verbose;                 /* 1: a progress line every virtual minute (stderr) */
    int no_avoid;                /* accepted, no effect: no known defect is avoided any more */
    int trace;                   /* 1: every command, answer, state change and fault (stderr) */
    /* Limits of the invariants; 0: the documented one (soak_check.c). A test narrows one to
     * show the check fires. */
    double torque_limit_nm;
    double ws_tolerance_m;       /* != 0: the TCP allowance (negative: that far inside) */
    double fault_mean_s;         /* s of motion between faults (mean); 0: 20 s */
} SoakOptions;

/* The figures of a run. */
typedef struct SoakStats {
    uint64_t seed;
    double virtual_s;            /* emulated time run */
    double wall_s;
    uint64_t instants;           /* bus instants checked (= class-#1 cycles of the timeline) */
    uint64_t moving_instants;    /* Main1 not in STATE_WAIT / STATE_ERROR */
    uint64_t sent[SOAK_CODES], accepted[SOAK_CODES], refused[SOAK_CODES];
    uint64_t commands, answered;
    int in_flight;               /* 1: the last command was still unanswered when the run ended */
    uint64_t meant_invalid, invalid_refused; /* commands the operator knew must be refused */
    uint64_t ws_refusals;        /* out-of-workspace paths refused by STATE_CHECK_WORKSPACE */
    uint64_t ws_meant;           /* paths sent that the operator predicts the check refuses (a
                                    point outside, or a safe stop leaving: soak_stop.h) */
    uint64_t params_applied, params_refused;
    uint64_t motions;            /* moves and jogs that ran (left STATE_WAIT for MOVING / JOGGING) */
    uint64_t stops_commanded;
    uint64_t jogs_back;          /* the operator jogged back into the workspace (README.md) */
    uint64_t faults[SOAK_FAULTS], recovered;   /* recovered: motors on again, no error, after a fault */
    uint64_t service_resets, violations_runtime; /* plc_client_service_reset calls; the runtime's count */
    uint64_t error_stops;        /* ErrorHandling latched a stop */
    uint64_t unprompted_stops;   /* ... with no fault injected: a defect */
    /* extremes seen (what the bounds are checked against) */
    double max_torque_nm, max_ws_excess_m, max_ws_excess_stop_m, max_speed_rad_s;
    uint64_t max_answer_cycles, max_answer_cycles_param;
    uint64_t max_state_cycles[7];
    /* heap */
    long long heap_allocs_after_warmup;   /* malloc/calloc/realloc calls after the warm-up */
    long long heap_bytes_warmup, heap_bytes_end; /* bytes in use (mallinfo2) */
    int heap_counted;            /* 0: the counter is not linked (sanitizer builds) */
    /* invariants */
    uint64_t violations;
    char first_violation[SOAK_TEXT_MAX];
    char error[SOAK_TEXT_MAX];   /* the run could not start */
} SoakStats;

/* Runs the soak; 0 (violations in st->violations), or -1 with st->error. */
int soak_run(const SoakOptions *o, SoakStats *st);
/* The figures as text (the README's), to f. */
#include <stdio.h>
void soak_print(FILE *f, const SoakStats *st);

#endif
