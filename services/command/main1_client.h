/* main1_client.h -- one client of Main1's handshake (tasks/README.md, "Commands"): a command
 * sent as one transaction with a new counter, its answer waited for, a time-out. The command
 * queue, `plc demo`, the soak and the tests use it instead of each a loop of their own.
 * Non-cyclic code; post/poll never block (emulated: between cycles), send does (real time). */
#ifndef MAIN1_CLIENT_H
#define MAIN1_CLIENT_H

#include <stdint.h>

#include "plc_runtime/plc_client.h"
#include "tasks/main/main1_interface.h"

typedef struct Main1Client {
    PlcRuntime *rt;
    int pv_cmd, pv_reply;       /* Main1.command (declared by this client), Main1.reply */
    uint32_t counter;           /* of the last command sent */
    int waiting;                /* sent, not answered yet */
    int64_t sent_ns;            /* runtime time it was sent */
} Main1Client;

/* What main1_client_poll says. */
enum { MAIN1_ANSWERED = 1, MAIN1_WAITING = 0, MAIN1_TIMED_OUT = -1, MAIN1_IDLE = -2 };

/* Before plc_runtime_init: declares Main1.command (one client may). PLC_OK or its error. */
int main1_client_declare(Main1Client *c, PlcRuntime *rt);
/* After plc_runtime_init: finds Main1.reply. PLC_OK, or PLC_ERR_NOT_FOUND (no Main1). */
int main1_client_bind(Main1Client *c);
/* cmd with the next counter, at runtime time now_ns. PLC_OK; PLC_ERR_STATE while the last
 * one is not answered (the rule of order: one command at a time); a transaction's error. */
int main1_client_post(Main1Client *c, const MainCommand *cmd, int64_t now_ns);
/* The answer to the command posted: MAIN1_ANSWERED (*reply filled, waiting over),
 * MAIN1_WAITING, MAIN1_TIMED_OUT (more than timeout_ns since it was sent; waiting over, a
 * late answer is not taken), MAIN1_IDLE (nothing posted). reply may be NULL. */
int main1_client_poll(Main1Client *c, int64_t now_ns, int64_t timeout_ns, MainReply *reply);
/* Real time, from a thread of its own: post, then wait for the answer at each class-#1
 * hand-over, at most timeout_ns. MAIN1_ANSWERED, MAIN1_TIMED_OUT, or a post error (< 0). */
int main1_client_send(Main1Client *c, const MainCommand *cmd, int64_t timeout_ns,
                      MainReply *reply);

#endif
