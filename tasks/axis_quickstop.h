/* axis_quickstop.h -- the drive table's quick-stop deceleration of one axis, read over the
 * parameter channel (MC_BR_ReadParID) when the axis has its drive: the deceleration of the
 * safe stop the bus master runs after a cycle-time violation, which Main1's workspace rule
 * must know (STATE_CHECK_WORKSPACE checks where that stop would end). */
#ifndef AXIS_QUICKSTOP_H
#define AXIS_QUICKSTOP_H

#include <stdint.h>

#include "tasks/motion/mc_blocks.h"

typedef struct AxisQuickStop {
    MC_BR_ReadParID_typ read;
    double decel;          /* rad/s^2, motor side: the drive's value, 0 until read */
    uint16_t error_id;     /* the last read's error (MC_ERR_PARID_REFUSED: the drive has no
                            * such parameter or reports no positive value, not asked again;
                            * MC_ERR_PARID_TIMEOUT: asked again), 0: none */
} AxisQuickStop;

void axis_quickstop_init(AxisQuickStop *q, MC_Axis *ax);
/* One cycle: until the value is read, a read goes out whenever the channel is free (a timeout
 * or a busy channel is tried again; a refusal is final). 1 while a read is in flight (the
 * channel is the read's this cycle), else 0. */
int axis_quickstop_step(AxisQuickStop *q);

#endif
