/* axis_ff.h -- the drive's Fig. 6.4 feed-forward parameters of one axis (thesis 6.1, 6.2, 9.5):
 * the four values Axis_0i.request asks for, written to the drive one ParID at a time with
 * MC_BR_WriteParID whenever one differs from what the drive confirmed, and what is in force. */
#ifndef AXIS_FF_H
#define AXIS_FF_H

#include <stdint.h>

#include "tasks/motion/mc_blocks.h"

#define AXIS_FF_PARAMS 4   /* kv_torque, inertia, torque_pos, torque_neg (DriveParId 1..4) */

typedef struct AxisFf {
    MC_BR_WriteParID_typ write;
    int k;                          /* the parameter being written, -1: none */
    uint8_t known;                  /* bit k: have[k] is the drive's read-back */
    double have[AXIS_FF_PARAMS];    /* in force in the drive */
    uint16_t error_id;              /* the last write's error, 0: none (MC_ERR_PARID_REFUSED:
                                     * until the request changes; MC_ERR_PARID_TIMEOUT: until
                                     * a retry has the values in force) */
    double started[AXIS_FF_PARAMS]; /* the request the write in flight belongs to */
    double refused[AXIS_FF_PARAMS]; /* the request of that error */
} AxisFf;

/* Nothing confirmed yet: the first cycles write the whole request (the PLC owns the values,
 * whatever the drive table had). */
void axis_ff_init(AxisFf *f, MC_Axis *ax);
/* One cycle: at most one write in flight, the next one sent in the cycle the last is answered;
 * want[k] is DriveParId k + 1. */
void axis_ff_step(AxisFf *f, const double want[AXIS_FF_PARAMS]);
/* 1 when every value is confirmed and equal to want[] and no write is refused. */
int axis_ff_synced(const AxisFf *f, const double want[AXIS_FF_PARAMS]);

#endif
