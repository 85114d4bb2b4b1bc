/* plc_api.h -- the public PLC API that application programs (tasks/) compile against.
 * A program is a plain C unit with init / cyclic / exit functions, registered by name,
 * in the style of an Automation Studio ANSI-C program. Plain C99, no runtime internals. */
#ifndef PLC_API_H
#define PLC_API_H

#include <stddef.h>
#include <stdint.h>

#include "plc_runtime/plc_types.h"

/* printf-style checking where the compiler has it; nothing for another C99 compiler. */
#if defined(__GNUC__)
#define PLC_PRINTF(fmt_, args_) __attribute__((format(printf, fmt_, args_)))
#else
#define PLC_PRINTF(fmt_, args_)
#endif

/* Opaque per-task-class context handed to every program function. */
typedef struct PlcContext PlcContext;

/* init: called once before any cycle, not time-monitored; return 0 on success.
 * cyclic: called once per cycle of its task class; must not block or allocate.
 * exit: called once on shutdown. Any of them may be NULL. */
typedef int  (*PlcInitFn)(PlcContext *ctx, void *user);
typedef void (*PlcCyclicFn)(PlcContext *ctx, void *user);
typedef void (*PlcExitFn)(PlcContext *ctx, void *user);

typedef struct PlcProgram {
    const char *name;     /* unique, at most PLC_PROGRAM_NAME_MAX-1 chars, [A-Za-z0-9_] */
    PlcInitFn init;
    PlcCyclicFn cyclic;
    PlcExitFn exit;
    void *user;           /* passed back to every function */
} PlcProgram;

#define PLC_PROGRAM_NAME_MAX 32
#define PLC_PV_NAME_MAX 48
#define PLC_PV_UNIT_MAX 16

/* Error returns of the API (0 is success). */
enum {
    PLC_OK = 0,
    PLC_ERR_ARG = -1,       /* NULL or malformed argument */
    PLC_ERR_DUPLICATE = -2, /* name already registered / declared */
    PLC_ERR_FULL = -3,      /* fixed-size table or image is full */
    PLC_ERR_NOT_FOUND = -4, /* no such name */
    PLC_ERR_STATE = -5,     /* call not allowed now (e.g. declare after start) */
    PLC_ERR_OWNER = -6,     /* write to a variable another task class produces */
    PLC_ERR_TYPE = -7,      /* the type given is not the variable's, or an invalid descriptor */
    PLC_ERR_HANDLE = -8,    /* no variable has this handle */
    PLC_ERR_RANGE = -9,     /* a value outside its type's range (non-finite REAL, ...) */
    PLC_ERR_DENIED = -10,   /* the task table does not allow it (a force outside [force]) */
    PLC_ERR_BUSY = -11      /* a consistent copy was overtaken by hand-overs every time */
};

/* --- program registry (call before the runtime starts; the registry copies *prog) --- */
int plc_register_program(const PlcProgram *prog);

/* --- process variables ---------------------------------------------------------------
 * A process variable has a name, a type (plc_types.h), a unit and flags, and is identified
 * by a small integer handle. It is produced by exactly one task class: the class of the
 * program whose init declares it. Every class reads a consistent copy of all variables taken
 * at its cycle start, and the variables it produces are handed over to the other classes at
 * its cycle end (never a torn read, also for ARRAYs and STRUCTs). */
#define PLC_PV_RETAIN 1u          /* saved while running, restored on a warm restart */
#define PLC_OWNER_EXTERNAL 0      /* PlcPvInfo.owner_class of a non-cyclic producer */
#define PLC_OWNER_IODRIVER 9      /* ... of the I/O driver's inputs (fieldbus, plc_iodriver.h) */

/* init only; initial may be NULL (all zero), for a STRING[n] a C string (read up to its NUL,
 * at most n characters), else a value of type; unit may be NULL. >= 0 handle, or PLC_ERR_*. */
int plc_pv_declare_typed(PlcContext *ctx, const char *name, const PlcType *type, const char *unit,
                         unsigned flags, const void *initial);
/* A RETAIN variable's restore is a load: fn checks the value a warm restart would restore
 * (its bytes, aligned, before anything is applied; called once, in plc_runtime_init, after
 * every init: non-cyclic, it may take milliseconds). 0 accepts; else why (len bytes) says
 * why, and the file is not applied (every RETAIN variable keeps its initial value, the file
 * is kept aside as FILE.refused, the runtime's log says so). Init only, on a RETAIN variable
 * of the caller's class; PLC_OK or PLC_ERR_*. */
typedef int (*PlcRestoreCheckFn)(const void *value, char *why, size_t len, void *user);
int plc_pv_restore_check(PlcContext *ctx, int pv, PlcRestoreCheckFn fn, void *user);
int plc_pv_find(PlcContext *ctx, const char *name);                    /* >=0 handle or error */
/* In place: a pointer into this class's own image, valid while the runtime lives (cache it
 * in init). view: read only, any class. edit: writable, the producer class only (handed
 * over at its cycle end). type must be the variable's (PLC_ERR_TYPE otherwise). */
int plc_pv_view(const PlcContext *ctx, int pv, const PlcType *type, const void **ptr);
int plc_pv_edit(PlcContext *ctx, int pv, const PlcType *type, void **ptr);
/* Typed copies: type checked, 0 or PLC_ERR_*. */
int plc_pv_get(const PlcContext *ctx, int pv, const PlcType *type, void *out);
int plc_pv_set(PlcContext *ctx, int pv, const PlcType *type, const void *value);
/* Convenience for scalar LREAL variables. */
int plc_pv_declare(PlcContext *ctx, const char *name, double initial); /* init only; >=0 handle */
int plc_pv_read(const PlcContext *ctx, int pv, double *out);           /* 0 or PLC_ERR_* */
int plc_pv_write(PlcContext *ctx, int pv, double value);               /* PLC_ERR_OWNER if not ours */

/* --- introspection: every declared variable, by handle 0 .. plc_pv_count()-1 --- */
typedef struct PlcPvInfo {
    const char *name;
    const PlcType *type;
    char type_name[PLC_TYPE_NAME_MAX];  /* e.g. "ARRAY[0..3] OF LREAL" */
    size_t size;                        /* bytes */
    int owner_class;                    /* 1..8, PLC_OWNER_EXTERNAL or PLC_OWNER_IODRIVER */
    const char *unit;
    unsigned flags;
} PlcPvInfo;
int plc_pv_count(const PlcContext *ctx);
int plc_pv_info(const PlcContext *ctx, int pv, PlcPvInfo *out);

/* --- time (ns; the runtime's own time base: wall-clock monotonic in real-time mode,
 * the virtual X20CP1486 clock in emulated mode; 0 is the runtime start). On a NULL context
 * they answer 0, plc_task_class PLC_ERR_ARG. --- */
int64_t plc_cycle_start_ns(const PlcContext *ctx);  /* nominal start (release) of this cycle */
int64_t plc_cycle_time_ns(const PlcContext *ctx);   /* the task class's configured cycle time */
uint64_t plc_cycle_count(const PlcContext *ctx);    /* 1 on the first cycle */
int plc_task_class(const PlcContext *ctx);          /* 1..8 */
int plc_is_emulated(const PlcContext *ctx);         /* 1 on the virtual timeline */

/* --- cost reporting for the emulated target: what this cycle of the calling program
 * costs on the X20CP1486 (used by the "reported" cost model, ignored otherwise) --- */
void plc_report_cost_ns(PlcContext *ctx, int64_t target_ns);
void plc_report_instructions(PlcContext *ctx, uint64_t count);

/* --- logger (non-blocking; messages from cyclic code go through a bounded queue) --- */
typedef enum { PLC_LOG_ERROR = 0, PLC_LOG_WARN = 1, PLC_LOG_INFO = 2, PLC_LOG_DEBUG = 3 } PlcLogLevel;
void plc_log(PlcContext *ctx, PlcLogLevel level, const char *fmt, ...) PLC_PRINTF(3, 4);

/* --- failure channel: a program raises a status and a message (non-blocking, bounded, no
 * allocation). WARNING is reported only; ERROR gets the configured reaction
 * ([system] failure_reaction = log | service); FATAL always enters service mode. Every
 * failure is printed by the supervisor and kept among the latest for the application. --- */
typedef enum { PLC_FAIL_WARNING = 0, PLC_FAIL_ERROR = 1, PLC_FAIL_FATAL = 2 } PlcSeverity;
#define PLC_FAILURE_MSG_MAX 96
typedef struct PlcFailure {
    uint64_t seq;               /* 1, 2, ...: order of raising over all classes */
    int64_t t_ns;               /* runtime time when raised */
    int task_class;             /* 1..8 */
    char program[PLC_PROGRAM_NAME_MAX];
    PlcSeverity severity;
    int status;                 /* the program's own code */
    char msg[PLC_FAILURE_MSG_MAX];
} PlcFailure;
/* 0, or PLC_ERR_ARG (NULL context, bad severity, a non-cyclic context). */
int plc_fail(PlcContext *ctx, PlcSeverity severity, int status, const char *fmt, ...) PLC_PRINTF(4, 5);
/* The latest failures of every class, newest first, at most max: their number (>= 0). */
int plc_failures_latest(const PlcContext *ctx, PlcFailure *out, int max);

/* --- safe stop: called once when the runtime enters service mode (after a cycle-time
 * violation or a failure) so the application can stop its axes. Register from init. --- */
typedef void (*PlcSafeStopFn)(void *user);
int plc_register_safe_stop(PlcContext *ctx, PlcSafeStopFn fn, void *user);

#endif
