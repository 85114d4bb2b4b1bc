/* plc_runtime.h -- the runtime object shared by both schedulers (real-time threads and the
 * emulated X20CP1486 timeline): program instances, per-class contexts with their input
 * images, init/exit, one cycle of a task class, cycle-time violations and service mode. */
#ifndef PLC_RUNTIME_H
#define PLC_RUNTIME_H

#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>

#include "plc_runtime/plc_api.h"
#include "plc_runtime/plc_client.h"
#include "plc_runtime/plc_config.h"
#include "plc_runtime/plc_failure.h"
#include "plc_runtime/plc_image.h"
#include "plc_runtime/plc_iodriver.h"
#include "plc_runtime/plc_load.h"
#include "plc_runtime/plc_log.h"
#include "plc_runtime/plc_profile.h"
#include "plc_runtime/plc_record.h"
#include "plc_runtime/plc_retain.h"
#include "plc_runtime/plc_service.h"

#define PLC_MAX_VIOLATION_RECORDS 256
#define PLC_MAX_SAFE_STOP 8
#define PLC_PROG_NONE (-1)      /* "no program running" in a violation record */
#define PLC_PROG_NOT_STARTED (-2)

/* Registry of programs by name (global: programs register before the runtime exists). */
int plc_registry_count(void);
const PlcProgram *plc_registry_find(const char *name);
const PlcProgram *plc_registry_at(int i);
void plc_registry_clear(void);   /* tests */

typedef struct PlcProgInst {
    PlcProgram prog;
    int class_index;
    int slot;                   /* position in its class */
    int has_fault;
    int initialised;
    int reported;               /* cost reported in this cycle */
    int64_t reported_ns;
    PlcStat run;                /* gross ns: target cost when emulated, host wall time (with
                                   preemption by higher classes) in real time */
    PlcStat net;                /* net ns: the cost when emulated, own CPU time in real time */
    PlcLoadState load;          /* synthetic load programs only */
} PlcProgInst;

/* The printer's memory of one class's recent messages (non-cyclic side only): a message
 * raised again and again (every cycle, or in turn with up to PLC_REPEAT_KEYS - 1 others) is
 * printed PLC_REPEAT_SHOWN times, then once a second of run time a line with the count of
 * its copies not printed, and the rest's count when it has not come for a second, when a
 * newer message needs its place, or at the run's end (as cycle-time violations stop being
 * logged after PLC_MAX_VIOLATION_RECORDS). */
#define PLC_REPEAT_SHOWN 3
#define PLC_REPEAT_PERIOD_NS 1000000000LL
#define PLC_REPEAT_KEYS 4
#define PLC_REPEAT_TEXT 48            /* of a message, in its count's line */
typedef struct PlcRepeatKey {
    uint64_t key;               /* hash of program, level or severity, status and text */
    uint64_t seen;              /* copies since it came (0: the slot is free) */
    uint64_t hidden;            /* not printed since the last line about it */
    int64_t said_ns;            /* run time of the last line about it */
    int64_t last_ns;
    char text[PLC_REPEAT_TEXT];
} PlcRepeatKey;
typedef struct PlcRepeat {
    PlcRepeatKey k[PLC_REPEAT_KEYS];
} PlcRepeat;

struct PlcContext {
    struct PlcRuntime *rt;
    int class_index;            /* 0..7, or PLC_EXTERNAL for non-cyclic threads */
    int in_init;
    volatile int current;       /* program slot running now, -1 between programs */
    uint64_t cycle;             /* 1-based */
    int64_t release_ns;
    int64_t now_ns;             /* emulated: virtual time of the running program */
    uint64_t owner_errors;      /* writes to variables of another class */
    PlcArena image;             /* this class's consistent copy of all process variables */
    PlcArena scratch;           /* where a producer's publication is copied before it is taken */
    PlcLogRing log;
    PlcFailureRing failures;    /* raised by this class's programs */
    PlcForceSet force;          /* the forces, as this class last took them (plc_image.h) */
    PlcRepeat log_repeat, fail_repeat;
};

typedef struct PlcViolation {
    int class_index;
    uint64_t cycle;
    int program;                /* cfg program index, or PLC_PROG_NONE / PLC_PROG_NOT_STARTED */
    int64_t release_ns, deadline_ns, detected_ns, start_ns;
    volatile int ready;         /* record complete (written by another thread) */
} PlcViolation;

/* The I/O driver of a run ([io] in the table): its bus image and its counters. */
enum { PLC_IO_NONE = 0, PLC_IO_IN = 1, PLC_IO_OUT = 2 };
struct PlcIoSetup {
    struct PlcRuntime *rt;
    int open;                   /* declarations allowed: only while the driver's init runs */
    char why[PLC_ERR_MAX];      /* plc_io_fail */
};
struct PlcIoBus {
    struct PlcRuntime *rt;
    PlcIoDriver drv;            /* the registered driver (copied at create) */
    PlcIoSetup setup;           /* lives with the bus: a pointer the driver kept stays valid */
    int initialised;
    int nin, nout;
    unsigned char kind[PLC_PV_MAX]; /* PLC_IO_* by process-variable handle */
    volatile uint64_t cycles;   /* bus cycles run */
    volatile uint64_t late;     /* real time: finished after the class-#1 release it fed */
    volatile uint64_t skipped;  /* real time: bus slots missed entirely (the driver overran) */
    PlcStat run;                /* real time: host ns of a driver cycle (emulated: none, free) */
    PlcArena image;             /* the driver's copy: outputs latched from class #1, its inputs */
    PlcArena scratch;
    PlcForceSet force;          /* the forces, as the bus last took them */
};

/* A service of this run ([service NAME]): the registered service and its section. */
typedef struct PlcServiceInst {
    PlcService svc;                          /* copied at create */
    const PlcServiceCfg *cfg;                /* its section in rt->cfg */
    const char *options[PLC_SERVICE_OPTIONS_MAX + 1]; /* "key=value", NULL-terminated */
    int declared, started;
} PlcServiceInst;
/* The forces of a run (plc_force.c), kept by the non-cyclic world under ext_lock: set is
 * what is published to the consumers (plc_pv_force_publish), entry[i] says who forced its
 * part i, when and by which path. */
typedef struct PlcForceEntry {
    char path[PLC_FORCE_PATH_MAX];
    char who[PLC_FORCE_WHO_MAX];
    int64_t since_ns;
    int pv;
    const PlcType *type;        /* the part's */
} PlcForceEntry;
typedef struct PlcForces {
    PlcForceSet set;
    PlcForceEntry entry[PLC_FORCE_MAX];
} PlcForces;

typedef struct PlcSafeStop { PlcSafeStopFn fn; void *user; } PlcSafeStop;
typedef void (*PlcBetweenFn)(struct PlcRuntime *rt, int64_t t_ns, void *user);

struct PlcRuntime {
    PlcConfig cfg;
    int emulated;
    PlcProgInst prog[PLC_MAX_PROGRAMS];      /* indexed like cfg.program */
    PlcContext ctx[PLC_CLASS_COUNT];
    PlcContext ext;                          /* non-cyclic writers (drive simulation, bridges) */
    pthread_mutex_t ext_lock;                /* non-cyclic writers and readers take turns */
    volatile int tx_open;                    /* a transaction holds ext_lock ... */
    pthread_t tx_thread;                     /* ... in this thread */
    PlcPvTable pv;
    PlcClassProfile prof[PLC_CLASS_COUNT];
    int64_t elapsed_ns;                      /* run length for CPU load */
    PlcViolation viol[PLC_MAX_VIOLATION_RECORDS];
    volatile uint32_t nviol_reserved;        /* slots taken (may exceed the array) */
    uint32_t nviol_printed;
    int overflow_noted;                      /* "more violations than records" said once */
    volatile uint64_t violations;            /* total count */
    PlcSafeStop safe_stop[PLC_MAX_SAFE_STOP];
    int nsafe_stop;
    volatile int service_mode;
    volatile uint32_t service_resets;        /* times service mode was left (plc_client_service_reset) */
    volatile int reset_request;              /* real time: a client asks the supervisor to reset */
    int safe_stop_called;
    int64_t service_ns;                      /* when the safe-stop hooks were called */
    int started;                             /* inits done */
    int64_t epoch_ns;                        /* CLOCK_MONOTONIC of runtime time 0 (real time) */
    FILE *log_file;                          /* where logs and violations are printed */
    int quiet;                               /* suppress INFO/DEBUG program logs */
    volatile uint64_t failure_seq;           /* failures raised, all classes */
    void (*wake)(void *arg);                 /* wakes the supervisor (lock free), or NULL */
    void *wake_arg;
    PlcRetain retain;                        /* RETAIN file, set before plc_runtime_init */
    PlcIoBus *io;                            /* the I/O driver, or NULL (no [io]) */
    PlcBetweenFn between;                    /* emulated: the non-cyclic world per bus instant */
    void *between_user;
    PlcServiceInst svc[PLC_MAX_SERVICES];    /* indexed like cfg.service */
    int nsvc;
    double pace;                             /* emulated: wall-clock pace factor, 0 none */
    uint64_t pace_slips;                     /* times the host fell behind the pace */
    int64_t pace_slip_ns;                    /* and by how much in all */
    PlcForces forces;                        /* none at create: forces are not RETAIN */
    /* class #1's hand-over as clients see it (plc_handover.c) */
    volatile uint64_t handovers;             /* class-#1 cycle ends so far */
    volatile uint32_t handover_word;         /* futex: the count's low 32 bits */
    volatile int handover_waiters;           /* clients in plc_client_wait_handover */
    PlcRecordRing *record[PLC_RECORDS_MAX];  /* per-cycle records (plc_record.c) ... */
    volatile int nrecords;                   /* ... open: class #1 fills these */
};

/* Create from a validated configuration. Resolves every program (registry or synthetic
 * load); on an unknown program returns NULL with err naming the line. */
PlcRuntime *plc_runtime_create(const PlcConfig *cfg, int emulated, char *err, size_t errlen);
/* With stub_missing, unregistered programs become empty programs instead of an error. */
PlcRuntime *plc_runtime_create_ex(const PlcConfig *cfg, int emulated, int stub_missing,
                                  char *err, size_t errlen);
void plc_runtime_destroy(PlcRuntime *rt);
/* Names of configured programs that are neither registered nor loads, comma separated;
 * returns their count. */
int plc_runtime_missing_programs(const PlcConfig *cfg, char *out, size_t len);

/* All init functions in class order then program order. 0, or -1 (err names the program). */
int plc_runtime_init(PlcRuntime *rt, char *err, size_t errlen);
/* All exit functions of initialised programs, in reverse init order. */
void plc_runtime_exit(PlcRuntime *rt);

/* One cycle of a class, in three steps. begin: latch the consistent input copy. */
void plc_class_begin(PlcRuntime *rt, int c, uint64_t cycle, int64_t release_ns);
/* Run the program in slot; returns its cost: target ns when emulated (cost model), host
 * ns in real time (measured, fault extra burnt). */
int64_t plc_class_run_program(PlcRuntime *rt, int c, int slot);
/* end: hand the outputs over to the other classes (class #1: and to the clients,
 * plc_handover_class1). */
void plc_class_end(PlcRuntime *rt, int c);
/* Class #1's hand-over to the clients: its records filled, its count, the waiting clients
 * woken. Lock free, no heap, no wait; with no record open and no client waiting it costs a
 * few loads and stores. */
void plc_handover_class1(PlcRuntime *rt);
/* The records' memory, at destroy. */
void plc_record_free_all(PlcRuntime *rt);

/* Record a cycle-time violation (thread safe, lock free: called from class threads);
 * sets the service-mode flag when configured (the supervisor then calls the hooks). */
void plc_runtime_violation(PlcRuntime *rt, int c, uint64_t cycle, int program,
                           int64_t release_ns, int64_t start_ns, int64_t detected_ns);
/* Stop the cyclic classes and call the safe-stop hooks (once), at runtime time now_ns.
 * Non-cyclic context. */
void plc_runtime_enter_service_mode(PlcRuntime *rt, int64_t now_ns);
/* Leave service mode (plc_client_service_reset; in real time called by the supervisor
 * thread on a client's reset_request): logged, the cyclic classes restart on the grid at the
 * scheduler's next instant (real time: plc_rt.c's resume time), the safe-stop hooks armed
 * again. PLC_OK, or PLC_ERR_STATE when not in service mode. */
int plc_runtime_service_reset(PlcRuntime *rt, int64_t now_ns);
/* Name of a configured program by index, or what a violation record's PLC_PROG_* means. */
const char *plc_runtime_program_name(const PlcRuntime *rt, int program);
/* Print pending program logs, failures and new violation records (non-cyclic context). */
void plc_runtime_drain_logs(PlcRuntime *rt);
/* Set by the plc binary's handlers of SIGINT, SIGTERM, SIGHUP (and SIGPIPE for `plc run`),
 * installed at its first instruction (plc_main.c): a run in progress stops as its limit
 * would; the demo's observer polls it too. */
extern volatile sig_atomic_t plc_signal_stop;
/* The lines about repeated messages not printed yet (PlcRepeat): at the end of a run. */
void plc_runtime_flush_repeats(PlcRuntime *rt);
/* Use a RETAIN file: restored by plc_runtime_init (warm) or not (cold), saved every
 * period_ns (0: PLC_RETAIN_PERIOD_NS) while running and at the end. 0, PLC_ERR_ARG, or
 * PLC_ERR_STATE after the start. */
int plc_runtime_set_retain(PlcRuntime *rt, const char *path, int cold, int64_t period_ns);
/* Print the declared process variables (name, type, size, owner, unit, flags). */
void plc_runtime_print_vars(PlcRuntime *rt, FILE *f);

/* The I/O driver (plc_iodriver.c). resolve: at create, the [io] driver by name (0, or -1
 * with err). start: its init, before the programs' (they find its variables in theirs).
 * bus_cycle: one bus cycle at t_ns (outputs latched from class #1, the driver's cycle, its
 * inputs published). stop: its exit. */
int plc_io_resolve(PlcRuntime *rt, char *err, size_t errlen);
int plc_io_start(PlcRuntime *rt, char *err, size_t errlen);
void plc_io_bus_cycle(PlcRuntime *rt, int64_t t_ns);
void plc_io_stop(PlcRuntime *rt);

/* The services of the table (plc_service.c). resolve: at create, each [service NAME] by name
 * (0, or -1 with err naming the line). declare: in plc_runtime_init, before the I/O driver
 * and the programs. start / stop: by the scheduler, before the first cycle and after the last
 * (plc_emulate.c on its thread; plc_rt.c each on its own thread, start_one / stop_one); a
 * refused start stops the ones started and names the service. poll: emulated, at every bus
 * instant. */
int plc_services_resolve(PlcRuntime *rt, char *err, size_t errlen);
int plc_services_declare(PlcRuntime *rt, char *err, size_t errlen);
int plc_services_start(PlcRuntime *rt, char *err, size_t errlen);
int plc_service_start_one(PlcRuntime *rt, int i, char *err, size_t errlen);
void plc_services_poll(PlcRuntime *rt, int64_t t_ns);
void plc_service_stop_one(PlcRuntime *rt, int i);
void plc_services_stop(PlcRuntime *rt);

/* Non-cyclic access to process variables (HMI, bridges, drive simulation, tests):
 * plc_client.h. ext_lock as a client call takes it: not again in the thread of an open
 * transaction. 1 if taken (then unlock it). */
int plc_client_lock(PlcRuntime *rt);
/* A client's copy of size bytes at arena offset lo: the forced bytes in it replace the
 * producers' (plc_force.c; the caller holds ext_lock). */
void plc_force_overlay_read(PlcRuntime *rt, size_t lo, size_t size, void *out);
/* `plc vars`: the force mark of variable pv into buf ("" without [force]): FORCED (whole),
 * FORCED:part, force (may be forced), force:part (parts of it may be). */
void plc_force_flags(PlcRuntime *rt, int pv, char *buf, size_t len);
/* `plc vars`: the [force] patterns and every force (path := value (type) by who since). */
void plc_force_print(PlcRuntime *rt, FILE *f);

/* Limits of a run: stop after `cycles` cycles of class #1 or `duration_ns`, whichever is
 * first (0: no limit); `stop` is polled (signal handler flag). */
typedef struct PlcRunLimits {
    uint64_t cycles;
    int64_t duration_ns;
    volatile sig_atomic_t *stop;
} PlcRunLimits;
/* Emulated only (before plc_emulate_run; fn NULL: none): the non-cyclic world at each bus
 * instant t_ns, before the bus cycle, on the emulator's thread: clients read, write
 * transactions, reset service mode (what their threads do in real time), deterministically. */
void plc_runtime_set_between(PlcRuntime *rt, PlcBetweenFn fn, void *user);
/* Emulated only (before plc_emulate_run): lock the timeline to the wall clock, factor x real
 * time (1: real time, 2: twice as fast; 0: as fast as the host goes, the default). The
 * statistics stay the emulated ones; a host that falls behind delays the timeline (said once,
 * counted in pace_slips), never skips a cycle. PLC_OK, or PLC_ERR_ARG for a factor outside
 * [0, PLC_FACTOR_MAX]. */
int plc_runtime_set_pace(PlcRuntime *rt, double factor);
#define PLC_PACE_SLACK_NS 100000000LL /* behind the wall clock by more: a slip, re-anchored;
                                       * less is caught up (a host hiccup of a few ms) */

/* Emulated, with an I/O driver: how long the bus runs on after service mode when the run has
 * no --duration (the drives' quick stop takes at most ~0.2 s). */
#define PLC_SERVICE_BUS_NS 1000000000LL

#endif
