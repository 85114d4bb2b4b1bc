/* plc_image.h -- the process image: a fixed-size byte arena of typed, named process variables,
 * each produced by one task class (or the non-cyclic world), handed between classes through
 * per-producer double buffers so that a class's input copy is never torn, without a lock. */
#ifndef PLC_IMAGE_H
#define PLC_IMAGE_H

#include <stdint.h>

#include "plc_runtime/plc_api.h"

#define PLC_PV_MAX 512
#define PLC_IMAGE_BYTES 65536    /* arena of one image: 8192 LREAL */
#define PLC_IMAGE_ALIGN 8        /* every variable starts on an 8-byte boundary */
#define PLC_PRODUCERS 10         /* eight task classes, the non-cyclic world, the I/O driver */
#define PLC_EXTERNAL 8           /* producer index of non-cyclic writers */
#define PLC_IODRIVER 9           /* producer index of the I/O driver's inputs (plc_iodriver.h) */
#define PLC_COPY_RETRIES 16      /* bounded retry of a copy that a writer overtook */

/* One image: bytes, aligned for any elementary type. */
typedef union PlcArena {
    uint8_t b[PLC_IMAGE_BYTES];
    double align_d;
    int64_t align_i;
} PlcArena;

typedef struct PlcPvVar {
    char name[PLC_PV_NAME_MAX];
    char unit[PLC_PV_UNIT_MAX];
    const PlcType *type;         /* the declarer's static descriptor */
    uint32_t offset, size;       /* bytes in the arena */
    int owner;                   /* producer index: class 0..7, PLC_EXTERNAL or PLC_IODRIVER */
    unsigned flags;              /* PLC_PV_RETAIN ... */
    PlcRestoreCheckFn restore_check; /* RETAIN: the check of a restored value, or NULL */
    void *restore_user;
} PlcPvVar;

/* A run of bytes one producer hands over (adjacent variables merged at seal). */
typedef struct PlcRange { uint32_t offset, size; } PlcRange;

/* Published values of one producer. A writer fills buffer (gen+1)&1 and then bumps gen;
 * a reader copies buffer gen&1 and retries when gen moved meanwhile. */
typedef struct PlcProducer {
    volatile uint64_t gen;
    int nvars;                   /* number of variables it produces */
    int nranges;
    PlcRange range[PLC_PV_MAX];
    PlcArena buf[2];             /* indexed by arena offset, like every image */
} PlcProducer;

/* Forces (plc_force.c): parts of variables whose forced bytes replace their producer's in
 * every consumer's copy. A state is a list of byte runs of the arena and their values. The
 * non-cyclic world (under ext_lock) writes a new state into force[(gen+1)&1] and bumps
 * force_gen, as a producer publishes; a consumer copies it only when force_gen moved, so
 * with no force ever set its latch costs one load. */
#define PLC_FORCE_MAX 32         /* forced parts at once */
#define PLC_FORCE_BYTES 4096     /* their value bytes, all together */
typedef struct PlcForceSet {
    uint64_t gen;                /* a consumer's copy: the force_gen it was taken at */
    uint32_t n, used;            /* forced parts; bytes of value used */
    uint32_t offset[PLC_FORCE_MAX], size[PLC_FORCE_MAX]; /* the part in the arena */
    int32_t owner[PLC_FORCE_MAX];                        /* its variable's producer */
    uint32_t at[PLC_FORCE_MAX];                          /* its bytes in value */
    uint8_t value[PLC_FORCE_BYTES];
} PlcForceSet;

typedef struct PlcPvTable {
    int count;
    uint32_t used;               /* arena bytes taken */
    PlcPvVar var[PLC_PV_MAX];
    PlcArena initial;            /* declared initial values (a cold start's values) */
    PlcProducer producer[PLC_PRODUCERS];
    uint64_t stale_copies;       /* copies overtaken PLC_COPY_RETRIES times: old copy kept */
    volatile uint64_t force_gen;
    PlcForceSet force[2];        /* the forces, published like a producer's values */
} PlcPvTable;

/* Declare (before seal); initial may be NULL (zeros). >= 0 handle, or PLC_ERR_*. */
int plc_pv_table_declare(PlcPvTable *t, const char *name, const PlcType *type, const char *unit,
                         unsigned flags, int owner, const void *initial);
int plc_pv_table_find(const PlcPvTable *t, const char *name);
/* The variable of a handle, or NULL. */
const PlcPvVar *plc_pv_table_var(const PlcPvTable *t, int pv);
/* Introspection of variable pv: 0, PLC_ERR_HANDLE or PLC_ERR_ARG. */
int plc_pv_fill_info(const PlcPvTable *t, int pv, PlcPvInfo *out);
/* After the declarations: index every producer's variables and publish the initial values. */
void plc_pv_table_seal(PlcPvTable *t);
/* Publish producer p's variables from image (its end of cycle, or a commit). */
void plc_pv_publish(PlcPvTable *t, int p, const PlcArena *image);
/* Copy producer p's latest publication into image (its ranges only) through scratch;
 * 0, or -1 when every retry was overtaken (image unchanged). Lock free, bounded. */
int plc_pv_copy_producer(PlcPvTable *t, int p, PlcArena *image, PlcArena *scratch);
/* Refresh every variable not produced by `self` in image from the producers (stale copies
 * counted). */
void plc_pv_latch(PlcPvTable *t, int self, PlcArena *image, PlcArena *scratch);
/* A snapshot across producers (plc_client_read_many) in three steps: the generation of
 * producer p (its publications so far), size bytes at arena offset off of that
 * publication copied into out (byte-exact, the offset need not be aligned), and whether
 * p still has that generation (then the copy is the publication, else it may be torn).
 * Lock free; the caller retries, bounded. */
uint64_t plc_pv_generation(const PlcPvTable *t, int p);
void plc_pv_copy_part(const PlcPvTable *t, int p, uint64_t gen, uint32_t off, uint32_t size,
                      void *out);
int plc_pv_unchanged(const PlcPvTable *t, int p, uint64_t gen);

/* Publish a new force state (non-cyclic, one writer at a time: the caller holds ext_lock). */
void plc_pv_force_publish(PlcPvTable *t, const PlcForceSet *s);
/* A consumer's side of the hand-over, after its latch: take the newest force state into
 * *local when it moved (through scratch; lock free, bounded; when every retry is overtaken
 * the old state is kept and counted as a stale copy), then write the forced bytes of every
 * variable that `self` does not produce into image. Nothing forced: a load and a compare. */
void plc_pv_force_apply(PlcPvTable *t, PlcForceSet *local, int self, PlcArena *image,
                        PlcArena *scratch);

#endif
