/* command_queue.h -- the runtime side of the command protocol (tasks/README.md, "Commands"):
 * the one writer of Main1.command. Clients of any service (the console, DDS) submit commands
 * with their client and request numbers; the queue sends them to Main1 one at a time in
 * arrival order (a command answered later holds the next back), and hands each answer to the
 * client that sent it. A full queue refuses with REASON_QUEUE_FULL. Non-cyclic code. */
#ifndef COMMAND_QUEUE_H
#define COMMAND_QUEUE_H

#include <stdint.h>

#include "plc_runtime/plc_client.h"
#include "tasks/main/main1_interface.h"

#define COMMAND_QUEUE_MAX 16          /* commands waiting for their turn */
#define COMMAND_CLIENTS_MAX 16
/* s of runtime time: a command Main1 has not answered by then gets REASON_NO_ANSWER (Main1
 * not cycling: service mode, a stopped class). The longest later answer is PARAM_SET's
 * ParamCheck wait (APP_PARAM_CHECK_TIMEOUT_S); 2 s is well beyond it. */
#define COMMAND_ANSWER_TIMEOUT_NS 2000000000LL

typedef struct CommandAnswer {
    uint32_t client, request;
    int accepted;
    int32_t code;                     /* MainReason */
    char text[MAIN1_TEXT_MAX];
} CommandAnswer;

/* Called from command_queue_poll, with the queue locked: short and non-blocking. */
typedef void (*CommandAnsweredFn)(const CommandAnswer *a, void *user);

typedef struct CommandQueue CommandQueue;

/* In a service's declare: the queue of rt, made (and Main1.command declared) by the first
 * service that attaches. NULL with why. */
CommandQueue *command_queue_attach(PlcRuntime *rt, char *why, size_t whylen);
void command_queue_detach(CommandQueue *q);
/* A client: its number (>= 1) for submit, or 0 when COMMAND_CLIENTS_MAX are open. */
uint32_t command_queue_open_client(CommandQueue *q, CommandAnsweredFn fn, void *user);
/* Its waiting commands dropped, its answers to come discarded. */
void command_queue_close_client(CommandQueue *q, uint32_t client);
/* REASON_NONE: queued (the answer comes through the client's function); REASON_QUEUE_FULL,
 * or REASON_UNKNOWN_COMMAND for a client not open. cmd's counter, client and request are
 * the queue's to set. */
int command_queue_submit(CommandQueue *q, uint32_t client, uint32_t request,
                         const MainCommand *cmd);
/* The queue's work at runtime time t_ns: an answer delivered, the next command sent. Any
 * attached service may call it; it is cheap when there is nothing to do. */
void command_queue_poll(CommandQueue *q, int64_t t_ns);
/* Commands waiting (not counting the one Main1 has). */
int command_queue_waiting(CommandQueue *q);
/* Commands of this client not answered yet: waiting, or the one Main1 has. */
int command_queue_unanswered(CommandQueue *q, uint32_t client);

#endif
