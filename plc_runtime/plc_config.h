/* plc_config.h -- the task configuration: the Automation Studio task table as a text file
 * (eight cyclic task classes with cycle time, tolerance and ordered program list, the
 * system tick, the violation reaction, the emulation cost model and fault injections). */
#ifndef PLC_CONFIG_H
#define PLC_CONFIG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "common/parse_error.h"
#include "plc_runtime/plc_api.h"

#define PLC_CLASS_COUNT 8
#define PLC_MAX_PROGRAMS 64          /* program instances in one configuration */
#define PLC_MAX_CLASS_PROGRAMS 32    /* programs in one task class */
#define PLC_MAX_FAULTS 16
#define PLC_ERR_MAX 256
#define PLC_CONFIG_LINE_MAX 1023     /* characters of one line of the file */
#define PLC_CONFIG_FILE_MAX 1048575  /* bytes of the file: a table is a few kB, more is a mistake */

typedef enum { PLC_REACT_LOG = 0, PLC_REACT_SERVICE = 1 } PlcReaction;
typedef enum { PLC_COST_FIXED = 0, PLC_COST_MEASURED = 1, PLC_COST_REPORTED = 2 } PlcCostModel;

/* A synthetic load: busy for busy_ns (+ uniform jitter in [0, jitter_ns]) every cycle, and
 * spike_ns more on every spike_every-th cycle of its class (0: never). */
typedef struct PlcLoadSpec {
    int defined;
    int64_t busy_ns;
    int64_t jitter_ns;
    int64_t spike_ns;
    uint64_t spike_every;
    uint32_t seed;
} PlcLoadSpec;

/* One program instance of the table. */
typedef struct PlcProgramCfg {
    char name[PLC_PROGRAM_NAME_MAX];
    int64_t cost_ns;     /* fixed emulation cost; -1: the [system] default */
    int64_t instructions; /* measured worst-case instructions per cycle (x ns_per_instruction:
                           * its fixed cost when it has no cost_ns); -1: none */
    PlcLoadSpec load;    /* defined: a synthetic load program, not from the registry */
    int line;            /* line of its [program] section, 0 if none */
    int class_index;     /* 0..7, -1 while in no class */
    int ref_line;        /* line where a class lists it */
} PlcProgramCfg;

typedef struct PlcClassCfg {
    int defined;
    int line;
    int64_t cycle_ns;
    int64_t tolerance_ns;
    int nprograms;
    int program[PLC_MAX_CLASS_PROGRAMS]; /* indexes into PlcConfig.program, in run order */
    int cpu;             /* -1: the [system] cpu */
    int priority;        /* SCHED_FIFO priority; 0: derived from the class number */
} PlcClassCfg;

/* Fault injection: program costs extra_ns more on cycles first..last (1-based, of its class). */
typedef struct PlcFault {
    int program;         /* index into PlcConfig.program */
    int64_t extra_ns;
    uint64_t first, last;
    int line;
} PlcFault;

/* The [io] section: the I/O (fieldbus) driver and its options (plc_iodriver.h). */
#define PLC_IO_OPTIONS_MAX 16
#define PLC_IO_OPTION_MAX 300        /* one "key=value" string */
typedef struct PlcIoCfg {
    int defined;
    int line;
    char driver[PLC_PROGRAM_NAME_MAX];       /* "" until given */
    int noptions;
    char option[PLC_IO_OPTIONS_MAX][PLC_IO_OPTION_MAX]; /* the other keys, "key=value", in order */
} PlcIoCfg;

/* A [service NAME] section: a runtime service (plc_service.h) that runs in this table, with
 * its options. Several sections, each service at most once. */
#define PLC_MAX_SERVICES 8
#define PLC_SERVICE_OPTIONS_MAX 16
typedef struct PlcServiceCfg {
    int line;
    char name[PLC_PROGRAM_NAME_MAX];
    int noptions;
    char option[PLC_SERVICE_OPTIONS_MAX][PLC_IO_OPTION_MAX]; /* "key=value", in order */
} PlcServiceCfg;
/* The [force] section: which variables (or parts) a client may force (plc_client_force).
 * No section: forcing is off. A pattern is a glob of '*' (any characters, '.' too) and '?'
 * (one), every other character literal ('[' and ']' too, for array elements). */
#define PLC_FORCE_PATTERNS_MAX 32
#define PLC_FORCE_PATTERN_MAX 96
typedef struct PlcForceCfg {
    int defined;
    int line;
    int npatterns;
    char pattern[PLC_FORCE_PATTERNS_MAX][PLC_FORCE_PATTERN_MAX]; /* `allow`, in order */
} PlcForceCfg;

typedef struct PlcConfig {
    char source[256];            /* the file it was read from */
    char cost_table_file[1024];  /* the cost table as opened ("" none): an input in use */
    int64_t tick_ns;             /* system tick: every cycle time is a multiple of it */
    PlcReaction reaction;
    PlcReaction failure_reaction; /* to a program's PLC_FAIL_ERROR (plc_fail); default log */
    PlcCostModel cost_model;
    int64_t default_cost_ns;     /* fixed cost of a program without its own */
    double cpu_factor;           /* target time = host time * cpu_factor ("measured") */
    double ns_per_instruction;   /* target ns per reported instruction ("reported") */
    int cpu;                     /* CPU of the PLC classes (-1: no affinity) */
    int nonrt_cpu;               /* CPU of all non-real-time threads (-1: no affinity) */
    int priority;                /* SCHED_FIFO priority of class #1; class n gets priority-(n-1) */
    PlcClassCfg cls[PLC_CLASS_COUNT];
    PlcProgramCfg program[PLC_MAX_PROGRAMS];
    int nprograms;
    PlcFault fault[PLC_MAX_FAULTS];
    int nfaults;
    PlcIoCfg io;                 /* no [io] section: no driver */
    PlcServiceCfg service[PLC_MAX_SERVICES];
    int nservices;
    PlcForceCfg force;           /* no [force] section: no force allowed */
} PlcConfig;

/* Fill cfg with an empty table (no class defined) and the [system] defaults. */
void plc_config_clear(PlcConfig *cfg);
/* Parse a configuration text (source: its name in errors) / file (plc_config_parse.c, on
 * libinih). 0 on success; else -1 and *err (may be NULL) says where, which and why:
 * file, line, section ("class 1"), key, code, reason; parse_error_text makes it the line
 * "FILE:LINE: reason". A file must be a regular file of at most PLC_CONFIG_FILE_MAX bytes. */
int plc_config_parse_string(PlcConfig *cfg, const char *text, const char *source, ParseError *err);
int plc_config_parse_file(PlcConfig *cfg, const char *path, ParseError *err);
/* Add a fault from the command line, "PROGRAM:EXTRA_US:K..L" (or K for one cycle). */
int plc_config_add_fault(PlcConfig *cfg, const char *spec, char *err, size_t errlen);
/* Write cfg in the file format (plc_config_parse_string reads it back). */
void plc_config_write(FILE *f, const PlcConfig *cfg);
/* 1 if s is a valid program name: 1..PLC_PROGRAM_NAME_MAX-1 chars of [A-Za-z0-9_]. */
int plc_valid_program_name(const char *s);
/* 1 if the glob pattern (PlcForceCfg) matches the whole of s; with prefix, 1 if it
 * matches some text that starts with s. */
int plc_glob_match(const char *pattern, const char *s, int prefix);
/* Index of a program instance by name, or -1. */
int plc_config_find_program(const PlcConfig *cfg, const char *name);
/* Index of the program instance NAME, added (in no class yet) if new; -1 if the table is full. */
int plc_config_add_program(PlcConfig *cfg, const char *name);
/* Effective SCHED_FIFO priority / CPU of class index c. */
int plc_config_class_priority(const PlcConfig *cfg, int c);
int plc_config_class_cpu(const PlcConfig *cfg, int c);

/* Longest duration the runtime accepts: 10^7 s (about 116 days). Any time it adds up
 * (release + cycle + tolerance, start + costs) then stays far inside int64_t ns. */
#define PLC_DURATION_MAX_NS 10000000000000000LL

/* Largest cpu_factor / ns_per_instruction: a cost scaled by it still fits the limit above. */
#define PLC_FACTOR_MAX 1000.0
/* Largest instruction count of one program cycle (x PLC_FACTOR_MAX still under the limit). */
#define PLC_INSTRUCTIONS_MAX 1000000000000LL

/* Fixed emulation cost of program i (ns): its cost, else its instructions x
 * ns_per_instruction, else a load's busy time, else the [system] cost. */
int64_t plc_config_program_cost_ns(const PlcConfig *cfg, int i);
/* Worst-case cost of program i on the target (ns): its fixed cost, a load's busy + jitter +
 * spike. */
int64_t plc_config_program_worst_ns(const PlcConfig *cfg, int i);
/* The single-core demand bound of class index c (plc check): *own = the sum of its
 * programs' worst cases; returned, own + for every higher class j ceil(cycle_c / cycle_j)
 * releases of its worst case — the CPU the class may need within one cycle. Above
 * cycle_c the layout does not fit the target. */
int64_t plc_config_class_demand_ns(const PlcConfig *cfg, int c, int64_t *own);
/* 1 if any program of a class has measured instructions (a cost table or its own). */
int plc_config_has_instructions(const PlcConfig *cfg);

/* "log" / "service" and "fixed" / "measured" / "reported": parse (0, or -1) and name. */
int plc_parse_reaction(const char *s, PlcReaction *out);
int plc_parse_cost_model(const char *s, PlcCostModel *out);
const char *plc_reaction_name(PlcReaction r);
const char *plc_cost_model_name(PlcCostModel m);

/* Parse cycles "K" or "K..L" (1 <= K <= L). 0 on success, -1. */
int plc_parse_cycles(const char *text, uint64_t *first, uint64_t *last);

/* Parse "400us", "0.4 ms", "1 s", "250ns" into ns (0..PLC_DURATION_MAX_NS). 0 on success. */
int plc_parse_duration(const char *text, int64_t *ns);
/* Format ns as the shortest exact "<n> ms|us|ns|s" into buf; returns buf. */
const char *plc_format_duration(int64_t ns, char *buf, size_t len);

#endif
