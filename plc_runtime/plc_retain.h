/* plc_retain.h -- RETAIN variables on disk: saved from one consistent publication per producer,
 * atomically (temporary file, fsync, rename, fsync of the folder) by the non-cyclic side;
 * restored on a warm start when the file's layout signature matches the declarations. */
#ifndef PLC_RETAIN_H
#define PLC_RETAIN_H

#include <pthread.h>
#include <stddef.h>
#include <stdint.h>

#include "plc_runtime/plc_image.h"

#define PLC_RETAIN_PATH_MAX 512
#define PLC_RETAIN_PERIOD_NS 1000000000LL   /* default period of saves while running */

typedef struct PlcRetain {
    char path[PLC_RETAIN_PATH_MAX];  /* "" : no retain file */
    int cold;                        /* cold reset: initial values, the file is overwritten */
    int64_t period_ns;               /* between saves while running */
    int64_t next_ns;
    int failing;                     /* the last save failed (said once) */
    uint64_t saves;                  /* files written */
    pthread_mutex_t lock;            /* one saver at a time */
    PlcArena img, scratch;           /* the consistent copy being saved */
} PlcRetain;

struct PlcRuntime;

/* Layout signature of the RETAIN declarations (names, units, types, sizes). */
uint64_t plc_retain_signature(const PlcPvTable *t);
/* Save the RETAIN variables to path; 0, or -1 (err says why; the old file stays). */
int plc_retain_save(struct PlcRuntime *rt, const char *path, char *err, size_t len);
/* Apply path to the declared variables (after the inits, before they are handed over):
 * 1 applied, 0 no such file (initial values), -1 refused (err says why; nothing applied). */
int plc_retain_restore(struct PlcRuntime *rt, const char *path, char *err, size_t len);
/* The supervisor's periodic save (now_ns: runtime time), and the save at the end of a run;
 * errors are printed on the runtime's log. */
void plc_retain_tick(struct PlcRuntime *rt, int64_t now_ns);
int plc_retain_final(struct PlcRuntime *rt);

#endif
