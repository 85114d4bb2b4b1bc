/* plc_image.h -- the process image: named process variables, each produced by one task
 * class, handed between classes through per-producer double buffers so that a class's
 * input copy is never torn, without a lock that a lower class could hold. */
#ifndef PLC_IMAGE_H
#define PLC_IMAGE_H

#include <stdint.h>

#include "plc_runtime/plc_api.h"

#define PLC_PV_MAX 512
#define PLC_PRODUCERS 9          /* eight task classes + the non-cyclic world */
#define PLC_EXTERNAL 8           /* producer index of non-cyclic writers */
#define PLC_COPY_RETRIES 16      /* bounded retry of a copy that a writer overtook */

/* Published values of one producer. A writer fills buffer (gen+1)&1 and then bumps gen;
 * a reader copies buffer gen&1 and retries when gen moved meanwhile. */
typedef struct PlcProducer {
    volatile uint64_t gen;
    int n;                       /* number of variables it produces */
    int ids[PLC_PV_MAX];
    double val[2][PLC_PV_MAX];   /* indexed by variable handle */
} PlcProducer;

typedef struct PlcPvTable {
    int count;
    char name[PLC_PV_MAX][PLC_PV_NAME_MAX];
    int owner[PLC_PV_MAX];       /* producer index */
    double initial[PLC_PV_MAX];
    PlcProducer producer[PLC_PRODUCERS];
    uint64_t stale_copies;       /* copies overtaken PLC_COPY_RETRIES times: old copy kept */
} PlcPvTable;

int plc_pv_table_declare(PlcPvTable *t, const char *name, int owner, double initial);
int plc_pv_table_find(const PlcPvTable *t, const char *name);
/* After the declarations: index every producer's variables and publish the initial values. */
void plc_pv_table_seal(PlcPvTable *t);
/* Publish producer p's variables from image (its end of cycle). */
void plc_pv_publish(PlcPvTable *t, int p, const double *image);
/* Refresh every variable not produced by `self` in image from the producers. */
void plc_pv_latch(PlcPvTable *t, int self, double *image);

#endif
