/* main1_client.c -- one client of Main1's handshake (main1_client.h). */
#include "services/command/main1_client.h"

#include <string.h>

#include "plc_runtime/plc_clock.h"

int main1_client_declare(Main1Client *c, PlcRuntime *rt)
{
    memset(c, 0, sizeof *c);
    c->rt = rt;
    c->pv_reply = -1;
    c->pv_cmd = plc_client_declare(rt, MAIN1_COMMAND_PV, &main_command_type, "", 0, NULL);
    return c->pv_cmd < 0 ? c->pv_cmd : PLC_OK;
}

int main1_client_bind(Main1Client *c)
{
    c->pv_reply = plc_client_find(c->rt, MAIN1_REPLY_PV);
    return c->pv_reply < 0 ? PLC_ERR_NOT_FOUND : PLC_OK;
}

int main1_client_post(Main1Client *c, const MainCommand *cmd, int64_t now_ns)
{
    if (c->waiting)
        return PLC_ERR_STATE;
    MainCommand m = *cmd;
    m.counter = c->counter + 1;
    PlcTx tx;
    int rc = plc_client_begin(c->rt, &tx);
    if (rc != PLC_OK)
        return rc;
    rc = plc_client_tx_write(&tx, c->pv_cmd, &main_command_type, &m);
    if (rc != PLC_OK) {
        plc_client_abort(&tx);
        return rc;
    }
    rc = plc_client_commit(&tx);
    if (rc != PLC_OK)
        return rc;
    c->counter = m.counter;
    c->waiting = 1;
    c->sent_ns = now_ns;
    return PLC_OK;
}

int main1_client_poll(Main1Client *c, int64_t now_ns, int64_t timeout_ns, MainReply *reply)
{
    MainReply r;
    if (!c->waiting)
        return MAIN1_IDLE;
    if (plc_client_read(c->rt, c->pv_reply, &main_reply_type, &r) == PLC_OK &&
        r.ack_counter == c->counter) {
        c->waiting = 0;
        if (reply)
            *reply = r;
        return MAIN1_ANSWERED;
    }
    if (now_ns - c->sent_ns > timeout_ns) {
        c->waiting = 0;
        return MAIN1_TIMED_OUT;
    }
    return MAIN1_WAITING;
}

int main1_client_send(Main1Client *c, const MainCommand *cmd, int64_t timeout_ns,
                      MainReply *reply)
{
    int64_t t0 = plc_mono_ns();
    uint64_t seen = plc_client_handovers(c->rt);
    int rc = main1_client_post(c, cmd, 0);
    if (rc != PLC_OK)
        return rc;
    for (;;) {
        int64_t now = plc_mono_ns() - t0;
        rc = main1_client_poll(c, now, timeout_ns, reply);
        if (rc != MAIN1_WAITING)
            return rc;
        /* Main1 answers in a class-#1 cycle: look again after the next hand-over */
        plc_client_wait_handover(c->rt, seen, timeout_ns - now > 0 ? timeout_ns - now : 0, &seen);
    }
}
