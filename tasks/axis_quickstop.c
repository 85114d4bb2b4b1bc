/* axis_quickstop.c -- reads the drive's quick-stop deceleration once (axis_quickstop.h).
 * Bounded: one block call a cycle. */
#include "tasks/axis_quickstop.h"

#include <math.h>
#include <string.h>

void axis_quickstop_init(AxisQuickStop *q, MC_Axis *ax)
{
    memset(q, 0, sizeof *q);
    q->read.Axis = ax;
    q->read.ParID = DRIVE_PAR_QUICKSTOP_DECEL;
}

int axis_quickstop_step(AxisQuickStop *q)
{
    MC_BR_ReadParID_typ *r = &q->read;
    if (!r->Axis || !r->Axis->bound || q->decel > 0.0 || q->error_id == MC_ERR_PARID_REFUSED)
        return 0;
    if (!r->Busy && !r->Axis->par_busy)
        r->Execute = !r->Execute;   /* an edge every other cycle until it is read */
    MC_BR_ReadParID(r);
    if (r->Busy)
        return 1;
    if (r->Done && r->Value > 0.0 && r->Value < INFINITY)
        q->decel = r->Value;
    else if (r->Done)   /* no usable deceleration: asking again gives the same */
        q->error_id = MC_ERR_PARID_REFUSED;
    else if (r->Error && r->ErrorID != MC_ERR_STATE)
        q->error_id = r->ErrorID;
    return 0;
}
