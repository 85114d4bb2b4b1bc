/* axis_ff.c -- the Fig. 6.4 parameter writer of one axis (axis_ff.h): compare, write the first
 * value that differs, take the drive's read-back as what is in force. Bounded: one block call
 * per cycle, no loop over more than the four values. */
#include "tasks/axis_ff.h"

#include <string.h>

void axis_ff_init(AxisFf *f, MC_Axis *ax)
{
    memset(f, 0, sizeof *f);
    f->write.Axis = ax;
    f->k = -1;
}

static int differs(const AxisFf *f, const double want[AXIS_FF_PARAMS], int k)
{
    return !(f->known & (1u << k)) || f->have[k] != want[k];
}

/* The first value to write, -1 when all are in force or the request is the refused one. A
 * refused request is not sent again (the drive would refuse it again); an unanswered one is
 * (the drive may be back), and its error stays until the values are in force. */
static int next_write(AxisFf *f, const double want[AXIS_FF_PARAMS])
{
    int same = memcmp(f->refused, want, sizeof f->refused) == 0;
    if (f->error_id == MC_ERR_PARID_REFUSED && same)
        return -1;
    if (f->error_id && !same)
        f->error_id = 0;   /* a new request */
    for (int k = 0; k < AXIS_FF_PARAMS; k++)
        if (differs(f, want, k))
            return k;
    f->error_id = 0;       /* everything asked for is in force */
    return -1;
}

/* The write in flight has its answer: the read-back is what is in force (also after a refusal:
 * the drive keeps its old value and says which). */
static void finish(AxisFf *f)
{
    MC_BR_WriteParID_typ *w = &f->write;
    if (w->Done || (w->Error && w->ErrorID == MC_ERR_PARID_REFUSED)) {
        f->have[f->k] = w->ValueRead;
        f->known |= (uint8_t)(1u << f->k);
    }
    if (w->Error) {
        f->error_id = w->ErrorID;
        memcpy(f->refused, f->started, sizeof f->refused);
        if (w->ErrorID == MC_ERR_PARID_TIMEOUT)   /* it may have been taken, or not */
            f->known &= (uint8_t)~(1u << f->k);
    }
    w->Execute = 0;   /* Execute falls: the next write is a new edge */
    MC_BR_WriteParID(w);
    f->k = -1;
}

void axis_ff_step(AxisFf *f, const double want[AXIS_FF_PARAMS])
{
    MC_BR_WriteParID_typ *w = &f->write;
    if (f->k >= 0) {
        MC_BR_WriteParID(w);
        if (w->Busy)
            return;
        finish(f);
    }
    /* The next value goes out in the same cycle: a write costs the bus round trip only. */
    f->k = next_write(f, want);
    if (f->k < 0)
        return;
    memcpy(f->started, want, sizeof f->started);
    w->ParID = DRIVE_PAR_FF_KV_TORQUE + f->k;
    w->Value = want[f->k];
    w->Execute = 1;
    MC_BR_WriteParID(w);
    if (!w->Busy)
        finish(f);   /* refused before it went out (not finite, no drive) */
}

int axis_ff_synced(const AxisFf *f, const double want[AXIS_FF_PARAMS])
{
    if (f->error_id || f->k >= 0)
        return 0;
    for (int k = 0; k < AXIS_FF_PARAMS; k++)
        if (differs(f, want, k))
            return 0;
    return 1;
}
