/* mc_read.c -- the read blocks: MC_ReadStatus (the axis state), MC_ReadAxisError,
 * MC_ReadActualPosition, MC_ReadActualTorque and B&R's MC_BR_ReadCyclicPosition, from the
 * drive status of this cycle. A non-finite drive value is not handed on (Valid = 0). */
#include "tasks/motion/mc_blocks.h"

#include <math.h>

/* The common Enable part: 1 if the block may read this cycle. */
#define READ_BEGIN(fb)                                                     \
    do {                                                                   \
        if (!(fb)->Enable) {                                               \
            (fb)->Valid = (fb)->Busy = (fb)->Error = 0;                    \
            (fb)->ErrorID = 0;                                             \
            return;                                                        \
        }                                                                  \
        (fb)->Busy = 1;                                                    \
        if (!(fb)->Axis || !(fb)->Axis->bound) {                           \
            (fb)->Valid = 0;                                               \
            (fb)->Error = 1;                                               \
            (fb)->ErrorID = MC_ERR_AXIS_INVALID;                           \
            return;                                                        \
        }                                                                  \
        (fb)->Error = 0;                                                   \
        (fb)->ErrorID = 0;                                                 \
    } while (0)

void MC_ReadStatus(MC_ReadStatus_typ *fb)
{
    READ_BEGIN(fb);
    MC_AxisState s = fb->Axis->state;
    fb->Disabled = s == MC_STATE_DISABLED;
    fb->Standstill = s == MC_STATE_STANDSTILL;
    fb->Homing = s == MC_STATE_HOMING;
    fb->DiscreteMotion = s == MC_STATE_DISCRETE_MOTION;
    fb->ContinuousMotion = s == MC_STATE_CONTINUOUS_MOTION;
    fb->SynchronizedMotion = s == MC_STATE_SYNCHRONIZED_MOTION;
    fb->Stopping = s == MC_STATE_STOPPING;
    fb->ErrorStop = s == MC_STATE_ERRORSTOP;
    fb->Valid = 1;
}

void MC_ReadAxisError(MC_ReadAxisError_typ *fb)
{
    READ_BEGIN(fb);
    const MC_Axis *ax = fb->Axis;
    fb->AxisErrorID = ax->error_id;
    fb->DriveError = ax->drive_error;
    fb->Warning = (ax->st->status & DRIVE_ST_WARNING) != 0;
    fb->ErrorText = ax->error_text;
    fb->Valid = 1;
}

static void read_value(double v, double *out, uint8_t *valid)
{
    if (isfinite(v)) {
        *out = v;
        *valid = 1;
    } else {
        *valid = 0;   /* the last finite value stays */
    }
}

void MC_ReadActualPosition(MC_ReadActualPosition_typ *fb)
{
    READ_BEGIN(fb);
    read_value(fb->Axis->st->s_act, &fb->Position, &fb->Valid);
}

void MC_ReadActualTorque(MC_ReadActualTorque_typ *fb)
{
    READ_BEGIN(fb);
    read_value(fb->Axis->st->torque_act, &fb->Torque, &fb->Valid);
}

void MC_BR_ReadCyclicPosition(MC_BR_ReadCyclicPosition_typ *fb)
{
    READ_BEGIN(fb);
    read_value(fb->Axis->st->s_act, &fb->CyclicPosition, &fb->Valid);
}
