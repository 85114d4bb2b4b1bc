/* mc_parid.c -- MC_BR_WriteParID and MC_BR_ReadParID: one drive parameter written or read over
 * the parameter channel of the drive frame (a request number out, the drive's answer with that
 * number back), as the PLC sets the ACOPOS's Fig. 6.4 feed-forward parameters (thesis 6.1,
 * 9.5) and reads the drive table's quick-stop deceleration. */
#include "tasks/motion/mc_blocks.h"

#include <math.h>

/* One request on the axis' channel: its number in *seq, or the error that kept it back. */
static uint16_t par_send(MC_Axis *ax, int32_t id, double value, uint32_t *seq)
{
    if (!ax || !ax->bound)
        return MC_ERR_AXIS_INVALID;
    if (ax->par_busy)   /* another block's request is in flight */
        return MC_ERR_STATE;
    if (++ax->par_seq == 0)
        ax->par_seq = 1;   /* 0 is "no request" */
    *seq = ax->par_seq;
    ax->cmd->par_seq = *seq;
    ax->cmd->par_id = id;
    ax->cmd->par_value = value;
    ax->par_busy = 1;
    return MC_ERR_NONE;
}

/* The request seq after one more cycle: 1 answered (*result, *value the drive's), -1 timed out
 * (a late answer carries an old number: never taken for a new one), 0 still waiting. */
static int par_poll(MC_Axis *ax, uint32_t seq, uint32_t *cycles, int32_t *result, double *value)
{
    ++*cycles;
    if (ax->st->par_ack == seq) {
        ax->par_busy = 0;
        *result = ax->st->par_result;
        *value = ax->st->par_value;
        return 1;
    }
    if ((double)*cycles * ax->par.cycle_s > MC_PARID_TIMEOUT_S) {
        ax->par_busy = 0;
        return -1;
    }
    return 0;
}

/* The outputs of both blocks: shown until Execute falls, or for one call. */
static void par_clear(uint8_t *done, uint8_t *error, uint16_t *error_id)
{
    *done = *error = 0;
    *error_id = 0;
}

static void par_answered(int got, int32_t result, uint8_t *done, uint8_t *error,
                         uint16_t *error_id)
{
    if (got > 0 && result == DRIVE_PAR_OK) {
        *done = 1;
    } else {
        *error = 1;
        *error_id = got > 0 ? MC_ERR_PARID_REFUSED : MC_ERR_PARID_TIMEOUT;
    }
}

void MC_BR_WriteParID(MC_BR_WriteParID_typ *fb)
{
    int rising = fb->Execute && !fb->execute_old;
    fb->execute_old = fb->Execute;
    if (!fb->Execute && !fb->Busy)
        par_clear(&fb->Done, &fb->Error, &fb->ErrorID);
    if (rising && !fb->Busy) {
        par_clear(&fb->Done, &fb->Error, &fb->ErrorID);
        uint16_t id = isfinite(fb->Value) ? par_send(fb->Axis, fb->ParID, fb->Value, &fb->seq)
                                          : (fb->Axis && fb->Axis->bound ? MC_ERR_BAD_INPUT
                                                                         : MC_ERR_AXIS_INVALID);
        if (id != MC_ERR_NONE) {
            fb->Error = 1;
            fb->ErrorID = id;
            return;
        }
        fb->Busy = 1;
        fb->cycles = 0;
        return;
    }
    if (!fb->Busy)
        return;
    int got = par_poll(fb->Axis, fb->seq, &fb->cycles, &fb->DriveResult, &fb->ValueRead);
    if (got == 0)
        return;
    fb->Busy = 0;
    par_answered(got, fb->DriveResult, &fb->Done, &fb->Error, &fb->ErrorID);
}

void MC_BR_ReadParID(MC_BR_ReadParID_typ *fb)
{
    int rising = fb->Execute && !fb->execute_old;
    fb->execute_old = fb->Execute;
    if (!fb->Execute && !fb->Busy)
        par_clear(&fb->Done, &fb->Error, &fb->ErrorID);
    if (rising && !fb->Busy) {
        par_clear(&fb->Done, &fb->Error, &fb->ErrorID);
        uint16_t id = par_send(fb->Axis, fb->ParID | DRIVE_PAR_READ, 0.0, &fb->seq);
        if (id != MC_ERR_NONE) {
            fb->Error = 1;
            fb->ErrorID = id;
            return;
        }
        fb->Busy = 1;
        fb->cycles = 0;
        return;
    }
    if (!fb->Busy)
        return;
    double value = 0.0;
    int got = par_poll(fb->Axis, fb->seq, &fb->cycles, &fb->DriveResult, &value);
    if (got == 0)
        return;
    fb->Busy = 0;
    if (got > 0 && fb->DriveResult == DRIVE_PAR_OK)
        fb->Value = value;
    par_answered(got, fb->DriveResult, &fb->Done, &fb->Error, &fb->ErrorID);
}
