/* command_queue.c -- the one writer of Main1.command (command_queue.h): a FIFO of the
 * clients' commands, one in flight at a time, each answer routed back by client number. */
#include "services/command/command_queue.h"
#include "services/command/main1_client.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define QUEUES_MAX 4   /* runtimes in one process (tests make several) */

typedef struct Waiting { uint32_t client, request; MainCommand cmd; } Waiting;
typedef struct Client { int open; CommandAnsweredFn fn; void *user; } Client;

struct CommandQueue {
    PlcRuntime *rt;
    int users;                        /* services attached */
    pthread_mutex_t lock;             /* services poll from threads of their own */
    Main1Client main1;                /* Main1.command is ours; bound once Main1.reply exists */
    int bound;
    Client client[COMMAND_CLIENTS_MAX + 1];   /* by number, 0 unused */
    Waiting wait[COMMAND_QUEUE_MAX];  /* ring: head .. head + n */
    int head, n;
    Waiting sent;                     /* the one Main1 has (main1.waiting) */
};

static CommandQueue *queues[QUEUES_MAX];
static pthread_mutex_t queues_lock = PTHREAD_MUTEX_INITIALIZER;

CommandQueue *command_queue_attach(PlcRuntime *rt, char *why, size_t whylen)
{
    CommandQueue *q = NULL;
    pthread_mutex_lock(&queues_lock);
    int free_slot = -1;
    for (int i = 0; i < QUEUES_MAX && !q; i++) {
        if (queues[i] && queues[i]->rt == rt)
            q = queues[i];
        else if (!queues[i] && free_slot < 0)
            free_slot = i;
    }
    if (!q && free_slot < 0)
        snprintf(why, whylen, "more than %d runtimes with a command queue", QUEUES_MAX);
    else if (!q && (q = calloc(1, sizeof *q)) == NULL)
        snprintf(why, whylen, "out of memory");
    else if (q->users == 0) {
        q->rt = rt;
        int rc = main1_client_declare(&q->main1, rt);
        if (rc != PLC_OK) {
            snprintf(why, whylen, "cannot declare %s (status %d: another client declares it?)",
                     MAIN1_COMMAND_PV, rc);
            free(q);
            q = NULL;
        } else {
            pthread_mutex_init(&q->lock, NULL);
            queues[free_slot] = q;
        }
    }
    if (q)
        q->users++;
    pthread_mutex_unlock(&queues_lock);
    return q;
}

void command_queue_detach(CommandQueue *q)
{
    if (!q)
        return;
    pthread_mutex_lock(&queues_lock);
    if (--q->users == 0) {
        for (int i = 0; i < QUEUES_MAX; i++)
            if (queues[i] == q)
                queues[i] = NULL;
        pthread_mutex_destroy(&q->lock);
        free(q);
    }
    pthread_mutex_unlock(&queues_lock);
}

uint32_t command_queue_open_client(CommandQueue *q, CommandAnsweredFn fn, void *user)
{
    uint32_t id = 0;
    pthread_mutex_lock(&q->lock);
    for (uint32_t i = 1; i <= COMMAND_CLIENTS_MAX && !id; i++)
        if (!q->client[i].open) {
            q->client[i] = (Client){1, fn, user};
            id = i;
        }
    pthread_mutex_unlock(&q->lock);
    return id;
}

void command_queue_close_client(CommandQueue *q, uint32_t client)
{
    if (client < 1 || client > COMMAND_CLIENTS_MAX)
        return;
    pthread_mutex_lock(&q->lock);
    q->client[client].open = 0;
    int kept = 0;   /* its waiting commands out, the others' order kept */
    for (int k = 0; k < q->n; k++) {
        Waiting w = q->wait[(q->head + k) % COMMAND_QUEUE_MAX];
        if (w.client != client)
            q->wait[(q->head + kept++) % COMMAND_QUEUE_MAX] = w;
    }
    q->n = kept;
    pthread_mutex_unlock(&q->lock);
}

int command_queue_submit(CommandQueue *q, uint32_t client, uint32_t request,
                         const MainCommand *cmd)
{
    int rc = REASON_NONE;
    pthread_mutex_lock(&q->lock);
    if (client < 1 || client > COMMAND_CLIENTS_MAX || !q->client[client].open)
        rc = REASON_UNKNOWN_COMMAND;
    else if (q->n >= COMMAND_QUEUE_MAX)
        rc = REASON_QUEUE_FULL;
    else
        q->wait[(q->head + q->n++) % COMMAND_QUEUE_MAX] = (Waiting){client, request, *cmd};
    pthread_mutex_unlock(&q->lock);
    return rc;
}

int command_queue_waiting(CommandQueue *q)
{
    pthread_mutex_lock(&q->lock);
    int n = q->n;
    pthread_mutex_unlock(&q->lock);
    return n;
}

int command_queue_unanswered(CommandQueue *q, uint32_t client)
{
    pthread_mutex_lock(&q->lock);
    int n = q->main1.waiting && q->sent.client == client;
    for (int k = 0; k < q->n; k++)
        n += q->wait[(q->head + k) % COMMAND_QUEUE_MAX].client == client;
    pthread_mutex_unlock(&q->lock);
    return n;
}

static void deliver(CommandQueue *q, const CommandAnswer *a)
{
    const Client *c = a->client <= COMMAND_CLIENTS_MAX ? &q->client[a->client] : NULL;
    if (c && c->open && c->fn)
        c->fn(a, c->user);
}

/* The command Main1 has: answered (Main1.reply acknowledges its counter), or timed out. */
static void collect(CommandQueue *q, int64_t t_ns)
{
    MainReply r;
    int rc = main1_client_poll(&q->main1, t_ns, COMMAND_ANSWER_TIMEOUT_NS, &r);
    if (rc == MAIN1_WAITING || rc == MAIN1_IDLE)
        return;
    CommandAnswer a = {q->sent.client, q->sent.request, 0, REASON_NO_ANSWER, ""};
    if (rc == MAIN1_ANSWERED) {
        a.accepted = r.accepted;
        a.code = r.code;
        memcpy(a.text, r.reason, sizeof a.text);
        a.text[sizeof a.text - 1] = '\0';
    } else {
        snprintf(a.text, sizeof a.text, "Main1 did not answer within %.0f s (not cycling?)",
                 COMMAND_ANSWER_TIMEOUT_NS / 1e9);
    }
    deliver(q, &a);
}

/* The next waiting command to Main1 (one transaction with a new counter). */
static void send_next(CommandQueue *q, int64_t t_ns)
{
    Waiting w = q->wait[q->head];
    q->head = (q->head + 1) % COMMAND_QUEUE_MAX;
    q->n--;
    w.cmd.client = w.client;
    w.cmd.request = w.request;
    int rc = main1_client_post(&q->main1, &w.cmd, t_ns);
    if (rc != PLC_OK) {
        CommandAnswer a = {w.client, w.request, 0, REASON_NO_ANSWER, ""};
        snprintf(a.text, sizeof a.text, "cannot write %s (status %d)", MAIN1_COMMAND_PV, rc);
        deliver(q, &a);
        return;
    }
    q->sent = w;
}

void command_queue_poll(CommandQueue *q, int64_t t_ns)
{
    pthread_mutex_lock(&q->lock);
    if (!q->bound)
        q->bound = main1_client_bind(&q->main1) == PLC_OK;
    if (q->bound) {
        collect(q, t_ns);
        if (!q->main1.waiting && q->n > 0)
            send_next(q, t_ns);
    }
    pthread_mutex_unlock(&q->lock);
}
