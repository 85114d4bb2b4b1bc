/* mc_parid.c -- MC_BR_WriteParID and MC_BR_ReadParID: one drive parameter written or read over
 * the parameter channel of the drive frame (a request number out, the drive's answer with that
 * number back), as the PLC sets the ACOPOS's Fig. 6.4 feed-forward parameters (thesis 6.1,
 * 9.5) and reads the drive table's quick-stop deceleration. */
#include "tasks/motion/mc_blocks.h"

#include <math.h>

static void parid_start(MC_BR_WriteParID_typ *fb)
{
    MC_Axis *ax = fb->Axis;
    uint16_t id = MC_ERR_NONE;
    if (!ax || !ax->bound)
        id = MC_ERR_AXIS_INVALID;
    else if (!isfinite(fb->Value))
        id = MC_ERR_BAD_INPUT;
    else if (ax->par_busy)   /* another block's request is in flight */
        id = MC_ERR_STATE;
    if (id != MC_ERR_NONE) {
        fb->Error = 1;
        fb->ErrorID = id;
        return;
    }
    if (++ax->par_seq == 0)
        ax->par_seq = 1;   /* 0 is "no request" */
    fb->seq = ax->par_seq;
    ax->cmd->par_seq = fb->seq;
    ax->cmd->par_id = fb->ParID;
    ax->cmd->par_value = fb->Value;
    ax->par_busy = 1;
    fb->Busy = 1;
    fb->cycles = 0;
}

void MC_BR_WriteParID(MC_BR_WriteParID_typ *fb)
{
    int rising = fb->Execute && !fb->execute_old;
    fb->execute_old = fb->Execute;
    if (!fb->Execute && !fb->Busy) {   /* shown until Execute falls, or for one call */
        fb->Done = fb->Error = 0;
        fb->ErrorID = 0;
    }
    if (rising && !fb->Busy) {
        fb->Done = fb->Error = 0;
        fb->ErrorID = 0;
        parid_start(fb);
        return;
    }
    if (!fb->Busy)
        return;
    MC_Axis *ax = fb->Axis;
    fb->cycles++;
    if (ax->st->par_ack == fb->seq) {
        fb->Busy = 0;
        ax->par_busy = 0;
        fb->DriveResult = ax->st->par_result;
        fb->ValueRead = ax->st->par_value;
        if (ax->st->par_result == DRIVE_PAR_OK) {
            fb->Done = 1;
        } else {
            fb->Error = 1;
            fb->ErrorID = MC_ERR_PARID_REFUSED;
        }
    } else if ((double)fb->cycles * ax->par.cycle_s > MC_PARID_TIMEOUT_S) {
        fb->Busy = 0;
        ax->par_busy = 0;   /* a late answer carries an old number: never taken for a new one */
        fb->Error = 1;
        fb->ErrorID = MC_ERR_PARID_TIMEOUT;
    }
}

/* A read is a request of the write block with DRIVE_PAR_READ in the id: the same edge, channel,
 * answer and timeout; only the outputs are the read's (Value only from an OK answer). */
void MC_BR_ReadParID(MC_BR_ReadParID_typ *fb)
{
    MC_BR_WriteParID_typ *w = &fb->request;
    w->Axis = fb->Axis;
    w->Execute = fb->Execute;
    w->ParID = fb->ParID | DRIVE_PAR_READ;
    w->Value = 0.0;
    MC_BR_WriteParID(w);
    fb->Done = w->Done;
    fb->Busy = w->Busy;
    fb->Error = w->Error;
    fb->ErrorID = w->ErrorID;
    fb->DriveResult = w->DriveResult;
    if (w->Done)
        fb->Value = w->ValueRead;
}
