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
    int cold;                        /* cold reset: initial values, the file is overwritten
                                      * (a file the reader refuses is kept aside first) */
    int lock_fd;                     /* the flock on .NAME.lock while in use; -1 none */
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
/* Why a RETAIN file is not applied (err says which file and why; nothing applied): */
#define PLC_RETAIN_REFUSED (-1)     /* a regular file the reader refuses (not one, damaged,
                                     * another layout) */
#define PLC_RETAIN_UNREADABLE (-2)  /* it cannot be read (permissions, I/O error) */
#define PLC_RETAIN_NOT_REGULAR (-3) /* a FIFO, folder, device (never opened for a read) */
#define PLC_RETAIN_VALUE_REFUSED (-4) /* a value its declarer's check refuses
                                       * (plc_pv_restore_check): not applied */
#define PLC_RETAIN_ASIDE_MAX 100    /* FILE.refused, FILE.refused.2 .. this */

/* Apply path to the declared variables (after the inits, before they are handed over):
 * 1 applied, 0 no such file (initial values), or one of the refusals above. */
int plc_retain_restore(struct PlcRuntime *rt, const char *path, char *err, size_t len);
/* As plc_retain_restore, nothing applied: 1 the file would be, 0 none, or a refusal. */
int plc_retain_check(struct PlcRuntime *rt, const char *path, char *err, size_t len);
/* Keep path aside as PATH.refused (or .refused.2, ... never replacing one), its symbolic
 * links followed: the cold start's way of never destroying a file the PLC did not write.
 * 0 (aside: the name), or -1 with err. */
int plc_retain_set_aside(const char *path, char *aside, size_t n, char *err, size_t len);
/* The RETAIN file's lock: an flock on .NAME.lock beside the file the path finally names (the
 * file itself is replaced by rename, which a lock on it would not survive). Held from the
 * start to plc_runtime_destroy, dropped by the kernel when the process dies; the lock file
 * stays (removing it would race with the next PLC's open). 0, or -1 with err (another PLC
 * holds it: "in use by another PLC"). */
int plc_retain_lock(PlcRetain *r, char *err, size_t len);
void plc_retain_unlock(PlcRetain *r);
/* The supervisor's periodic save (now_ns: runtime time), and the save at the end of a run;
 * errors are printed on the runtime's log. */
void plc_retain_tick(struct PlcRuntime *rt, int64_t now_ns);
int plc_retain_final(struct PlcRuntime *rt);

#endif
