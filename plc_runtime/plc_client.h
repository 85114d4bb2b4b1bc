/* plc_client.h -- what non-cyclic clients (the digital twin, the DDS bridge, the HMI) use:
 * list and find process variables, read them consistently, and write as transactions that
 * the task classes see whole or not at all. Nothing of the runtime's internals. */
#ifndef PLC_CLIENT_H
#define PLC_CLIENT_H

#include <stddef.h>
#include <stdint.h>

#include "plc_runtime/plc_api.h"
#include "plc_runtime/plc_value.h"

typedef struct PlcRuntime PlcRuntime;   /* opaque to clients */

/* --- introspection --- */
int plc_client_count(PlcRuntime *rt);
int plc_client_info(PlcRuntime *rt, int pv, PlcPvInfo *out);
int plc_client_find(PlcRuntime *rt, const char *name);
/* A variable or a part of it: "robot.param", "robot.param.l3", "axis.q[2]". */
typedef struct PlcPvRef {
    int pv;
    size_t offset;              /* bytes into the variable */
    const PlcType *type;        /* type of the part */
} PlcPvRef;
int plc_client_ref(PlcRuntime *rt, const char *path, PlcPvRef *out);

/* --- variables the non-cyclic world produces (before the runtime starts) --- */
int plc_client_declare(PlcRuntime *rt, const char *name, const PlcType *type, const char *unit,
                       unsigned flags, const void *initial);
int plc_client_declare_lreal(PlcRuntime *rt, const char *name, double initial);

/* --- reads: the latest publication of the variable's producer (consistent) --- */
int plc_client_read(PlcRuntime *rt, int pv, const PlcType *type, void *out);
int plc_client_read_ref(PlcRuntime *rt, const PlcPvRef *ref, void *out);
int plc_client_read_lreal(PlcRuntime *rt, int pv, double *out);
/* One snapshot of n variables or parts: refs[i] into outs[i] (plc_type_size(refs[i].type)
 * bytes), every value from the same hand-over state -- no producer handed over between the
 * first value and the last, whichever classes produce them -- and, when gens is not NULL,
 * gens[i] the generation of refs[i]'s producer in it (plc_client_generation). Lock free: the
 * copy is retried when a hand-over overtook it. A variable of the non-cyclic world reads as
 * its last commit, or as this thread's open transaction wrote it. Every ref is checked
 * before anything is copied. PLC_OK; PLC_ERR_ARG, PLC_ERR_HANDLE, PLC_ERR_TYPE (a ref outside
 * its variable) with the outs untouched; PLC_ERR_BUSY when 1000 copies in a row were
 * overtaken (the outs then undefined). Before the start: the declared initial values, gens 0. */
int plc_client_read_many(PlcRuntime *rt, const PlcPvRef *refs, void *const *outs, int n,
                         uint64_t *gens);
/* The generation of variable pv: its producer's publications so far (1 once the start has
 * handed the initial values over, then one more at each of the producer's hand-overs: a
 * class's cycle end, a commit with writes, an I/O bus cycle). A client that kept the
 * generation of its last read knows the variable was handed over again (not whether the
 * value differs) when this one is larger. 0 before the start or for a bad handle. */
uint64_t plc_client_generation(PlcRuntime *rt, int pv);

/* --- class #1's hand-over: waiting for the next cycle instead of polling ---
 * plc_client_handovers: class #1's hand-overs (cycle ends) since the runtime was created.
 * plc_client_wait_handover: 1 as soon as that count is larger than after (*count, when not
 * NULL, set to it), 0 when timeout_ns (>= 0) passed first, PLC_ERR_ARG. Real time: the
 * caller sleeps on a futex that class #1 wakes lock free at its hand-over (a system call in
 * class #1 only while some client waits; class #1 never waits on a client). Emulated: the
 * clients run between cycles on the emulator's thread and a wait would stop the timeline,
 * so it returns at once as if timeout_ns were 0 (1 when a hand-over came after `after`,
 * else 0), with the current count. */
uint64_t plc_client_handovers(PlcRuntime *rt);
int plc_client_wait_handover(PlcRuntime *rt, uint64_t after, int64_t timeout_ns,
                             uint64_t *count);

/* --- the per-cycle record: every class-#1 cycle, or a counted gap ---
 * open: a ring of capacity records that class #1 fills at each of its hand-overs with the
 * values of names[0..n-1] (variables or parts, as plc_client_ref takes them) as class #1
 * had them at its cycle end: what it handed over and the inputs it latched at its start.
 * After plc_runtime_init (the variables are declared then), before or while the cycles
 * run; allocated here, never in a cycle; lives until plc_runtime_destroy. The handle
 * (>= 0), or PLC_ERR_* with why filled (a name not found, n or capacity out of range, too
 * many records, out of memory). One consumer per record. Class #1 never waits for it:
 * when the ring is full the cycle's record is dropped and counted. */
#define PLC_RECORDS_MAX 4
#define PLC_RECORD_VARS_MAX 1024
#define PLC_RECORD_CAPACITY_MAX (1 << 20)
#define PLC_RECORD_BYTES_MAX (256u << 20)   /* the ring's memory */
typedef struct PlcCycleRecord {
    uint64_t cycle;             /* class #1's cycle number (1-based) */
    int64_t t_ns;               /* its release, runtime time [ns] */
    uint64_t gap_before;        /* records dropped (ring full) just before this one */
} PlcCycleRecord;
int plc_client_record_open(PlcRuntime *rt, const char *const *names, int n, int capacity,
                           char *why, size_t whylen);
/* The oldest record not yet read: *rec and its values into outs[i] (the size of names[i]'s
 * type), then 1; 0 when none is waiting; PLC_ERR_ARG / PLC_ERR_HANDLE. */
int plc_client_record_read(PlcRuntime *rt, int rec, PlcCycleRecord *out, void *const *outs);
/* Records of rec dropped so far (those not yet told by a gap_before included). */
uint64_t plc_client_record_lost(PlcRuntime *rt, int rec);

/* --- transactions: begin, write many, commit (or abort). Only variables the non-cyclic
 * world produces can be written. Non-cyclic writers take turns on a mutex between begin and
 * commit; cyclic classes never wait on it. Do not nest; reads inside one are fine. --- */
typedef struct PlcTx {
    PlcRuntime *rt;
    int open;
    int writes;
} PlcTx;
int plc_client_begin(PlcRuntime *rt, PlcTx *tx);
int plc_client_tx_write(PlcTx *tx, int pv, const PlcType *type, const void *value);
int plc_client_tx_write_ref(PlcTx *tx, const PlcPvRef *ref, const void *value);
int plc_client_tx_write_lreal(PlcTx *tx, int pv, double value);
int plc_client_commit(PlcTx *tx);       /* publishes every write at once */
void plc_client_abort(PlcTx *tx);       /* drops them */
/* One LREAL value as its own transaction. */
int plc_client_write_lreal(PlcRuntime *rt, int pv, double value);

/* --- service mode (after a cycle-time violation or a fatal failure with reaction service) ---
 * 1 while in service mode, else 0; the violations so far (the records: the runtime's log). */
int plc_client_service_mode(PlcRuntime *rt);
uint64_t plc_client_violations(PlcRuntime *rt);
/* Leave service mode: the cyclic classes restart on their grid, the cycles in between not
 * run and not violations, the safe-stop hooks armed again, the violation count kept; the I/O
 * driver sees plc_io_service_mode drop (the twin's drives stay off until the application
 * re-powers them). Emulated: at the next bus instant. Real time (from any non-cyclic thread
 * while plc_rt_run runs): the supervisor leaves service mode within its 5 ms period, this
 * call waits for it, and every class starts again at its first release 20 ms on. The
 * application sees the safe stop in its own state (its error list) and re-powers its axes.
 * PLC_OK, PLC_ERR_STATE when not in service mode (or another client's reset is under way). */
int plc_client_service_reset(PlcRuntime *rt);

/* --- failures raised by the programs, newest first --- */
int plc_client_failures(PlcRuntime *rt, PlcFailure *out, int max);

/* --- forces (plc_force.c), as an engineer forces a variable in Automation Studio: the forced
 * value replaces what the producer wrote in every consumer's copy (every other task class's
 * input image, the I/O driver's outputs, every client read), from each consumer's next
 * cycle on, until released. Only what the task table's [force] allow patterns match (a whole
 * variable allows its parts); off without [force]. path is a variable or a part of it as
 * plc_client_ref reads it ("Robot.status.state", "drive1.status.statusword", "q[2]").
 * who (1..PLC_FORCE_WHO_MAX-1 printable characters) is logged with every force, release and
 * refusal. Not RETAIN: a new runtime starts with none. Non-cyclic callers only. --- */
#define PLC_FORCE_PATH_MAX 96
#define PLC_FORCE_WHO_MAX 48
typedef struct PlcForceInfo {
    char path[PLC_FORCE_PATH_MAX];        /* as the force named it */
    char type_name[PLC_TYPE_NAME_MAX];
    char value[PLC_VALUE_TEXT_MAX];       /* plc_value_format */
    char who[PLC_FORCE_WHO_MAX];
    int64_t since_ns;                     /* runtime time of the force */
} PlcForceInfo;
/* Force path to *value, a value of type (the part's own type). Forcing a forced part again
 * replaces its value. PLC_OK; else the refusal, with why filled (why may be NULL) and
 * nothing changed: PLC_ERR_STATE (not started; or the part overlaps another forced part),
 * PLC_ERR_DENIED (no [force] section, or no pattern allows path), PLC_ERR_NOT_FOUND (no
 * such variable or part), PLC_ERR_TYPE (type is not the part's), PLC_ERR_RANGE (a value the
 * type does not have: plc_value_check), PLC_ERR_FULL (PLC_FORCE_MAX parts or
 * PLC_FORCE_BYTES bytes forced), PLC_ERR_ARG. */
int plc_client_force(PlcRuntime *rt, const char *path, const PlcType *type, const void *value,
                     const char *who, char *why, size_t whylen);
/* The same from text (plc_value_parse: the command console's and the DDS bridge's way);
 * also PLC_ERR_ARG for a malformed text and PLC_ERR_TYPE for an ARRAY or STRUCT part. */
int plc_client_force_text(PlcRuntime *rt, const char *path, const char *text, const char *who,
                          char *why, size_t whylen);
/* Release the force of path, or every force of a part inside it ("P.status" releases its
 * forced members): the producer's value from each consumer's next cycle on. PLC_OK,
 * PLC_ERR_NOT_FOUND (neither path nor a part of it is forced), PLC_ERR_ARG. */
int plc_client_release(PlcRuntime *rt, const char *path, const char *who);
/* Release every force: their number (>= 0), or PLC_ERR_ARG. */
int plc_client_release_all(PlcRuntime *rt, const char *who);
/* The forces, oldest first, at most max: their number (>= 0), or PLC_ERR_ARG. */
int plc_client_forced(PlcRuntime *rt, PlcForceInfo *out, int max);
/* 1 if [force] allows path (nothing checked of the variable), else 0. */
int plc_client_force_allowed(PlcRuntime *rt, const char *path);

#endif
