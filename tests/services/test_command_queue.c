/* test_command_queue.c -- the runtime side of the command protocol (command_queue.h) with a
 * stand-in Main1 that answers after a delay: one command in flight at a time in arrival
 * order across clients, each answer to its own client with its request, a full queue refused
 * with REASON_QUEUE_FULL, a closed client's commands dropped, REASON_NO_ANSWER when Main1
 * does not answer, and a second declarer of Main1.command refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "plc_runtime/plc_emulate.h"
#include "services/command/command_queue.h"
#include "tests/plc_runtime/plc_test.h"

#define US 1000LL
#define T_NS (400 * US)

/* --- the stand-in: answers the new counter `delay` cycles after it saw it; STOP accepted,
 * anything else refused REASON_BUSY with its code's number as text. mute: never answers. */
typedef struct Fake {
    const MainCommand *cmd;
    MainReply *reply;
    uint32_t seen;
    int wait, delay, mute;
    int max_in_flight;        /* commands written while one was unanswered: must stay 0 */
} Fake;
static Fake fake;

static int fake_init(PlcContext *ctx, void *u)
{
    Fake *f = u;
    void *p;
    int h = plc_pv_declare_typed(ctx, MAIN1_REPLY_PV, &main_reply_type, "", 0, NULL);
    if (h < 0 || plc_pv_edit(ctx, h, &main_reply_type, &p) != PLC_OK)
        return -1;
    f->reply = p;
    /* Main1's own init finds the command the queue declared before it */
    const void *c;
    h = plc_pv_find(ctx, MAIN1_COMMAND_PV);
    if (h < 0 || plc_pv_view(ctx, h, &main_command_type, &c) != PLC_OK)
        return -1;
    f->cmd = c;
    return 0;
}

static void fake_cyclic(PlcContext *ctx, void *u)
{
    Fake *f = u;
    (void)ctx;
    if (f->cmd->counter == f->reply->ack_counter)
        return;
    if (f->cmd->counter != f->seen) {
        if (f->seen != f->reply->ack_counter)
            f->max_in_flight++;   /* a new one before the last was answered */
        f->seen = f->cmd->counter;
        f->wait = f->delay;
    }
    if (f->mute || f->wait-- > 0)
        return;
    MainReply *r = f->reply;
    r->ack_counter = f->cmd->counter;
    r->accepted = f->cmd->code == CMD_STOP;
    r->code = r->accepted ? REASON_NONE : REASON_BUSY;
    snprintf(r->reason, sizeof r->reason, "%s", r->accepted ? "" : "busy");
    r->client = f->cmd->client;
    r->request = f->cmd->request;
    r->answered++;
}

/* --- two clients recording their answers --- */
typedef struct Got { int n; CommandAnswer a[64]; int64_t t_ns[64]; } Got;
static Got got[3];
static int64_t now_ns;   /* the bus instant being polled */

static void on_answer(const CommandAnswer *a, void *user)
{
    Got *g = user;
    if (g->n < 64) {
        g->t_ns[g->n] = now_ns;
        g->a[g->n++] = *a;
    }
}

static CommandQueue *queue;
static void between(PlcRuntime *rt, int64_t t_ns, void *user)
{
    (void)rt;
    (void)user;
    now_ns = t_ns;
    command_queue_poll(queue, t_ns);
}

static const char TABLE[] = "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = Main1\n";
static PlcConfig cfg;

static PlcRuntime *start(void)
{
    char err[256];
    memset(&fake, 0, sizeof fake);
    memset(got, 0, sizeof got);
    plc_registry_clear();
    PlcProgram p = {"Main1", fake_init, fake_cyclic, NULL, &fake};
    assert_int_equal(plc_register_program(&p), PLC_OK);
    PlcRuntime *rt = plc_test_create(&cfg, TABLE, 1, 0);
    queue = command_queue_attach(rt, err, sizeof err);
    assert_non_null(queue);
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    plc_runtime_set_between(rt, between, NULL);
    return rt;
}

static void run(PlcRuntime *rt, int cycles)
{
    PlcRunLimits lim = {0, cycles * T_NS, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
}

static void finish(PlcRuntime *rt)
{
    command_queue_detach(queue);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
}

static MainCommand stop_cmd(void) { return (MainCommand){.code = CMD_STOP}; }

static void test_order_and_routing(void **state)
{
    (void)state;
    PlcRuntime *rt = start();
    fake.delay = 3;   /* an answer given later: the next command must wait for it */
    uint32_t a = command_queue_open_client(queue, on_answer, &got[1]);
    uint32_t b = command_queue_open_client(queue, on_answer, &got[2]);
    assert_true(a >= 1 && b >= 1 && a != b);
    MainCommand move = {.code = CMD_MOVE};
    for (uint32_t k = 1; k <= 3; k++) {
        assert_int_equal(command_queue_submit(queue, a, 10 + k, &(MainCommand){.code = CMD_STOP}),
                         REASON_NONE);
        assert_int_equal(command_queue_submit(queue, b, 20 + k, &move), REASON_NONE);
    }
    assert_int_equal(command_queue_submit(queue, 99, 1, &move), REASON_UNKNOWN_COMMAND);
    run(rt, 100);   /* 6 commands x (3 + a few) cycles */
    assert_int_equal(fake.max_in_flight, 0);
    assert_int_equal(got[1].n, 3);
    assert_int_equal(got[2].n, 3);
    for (int k = 0; k < 3; k++) {
        assert_int_equal(got[1].a[k].client, a);
        assert_int_equal(got[1].a[k].request, 11 + k);
        assert_true(got[1].a[k].accepted);
        assert_int_equal(got[2].a[k].client, b);
        assert_int_equal(got[2].a[k].request, 21 + k);
        assert_false(got[2].a[k].accepted);
        assert_int_equal(got[2].a[k].code, REASON_BUSY);
        assert_string_equal(got[2].a[k].text, "busy");
    }
    finish(rt);
}

static void test_full_queue_and_closed_client(void **state)
{
    (void)state;
    PlcRuntime *rt = start();
    uint32_t a = command_queue_open_client(queue, on_answer, &got[1]);
    uint32_t b = command_queue_open_client(queue, on_answer, &got[2]);
    MainCommand c = stop_cmd();
    for (int k = 0; k < COMMAND_QUEUE_MAX; k++)
        assert_int_equal(command_queue_submit(queue, k % 2 ? b : a, (uint32_t)k, &c), REASON_NONE);
    assert_int_equal(command_queue_submit(queue, a, 99, &c), REASON_QUEUE_FULL);
    assert_int_equal(command_queue_waiting(queue), COMMAND_QUEUE_MAX);
    command_queue_close_client(queue, b);   /* its 8 waiting ones go */
    assert_int_equal(command_queue_waiting(queue), COMMAND_QUEUE_MAX / 2);
    run(rt, 100);
    assert_int_equal(got[1].n, COMMAND_QUEUE_MAX / 2);
    assert_int_equal(got[2].n, 0);
    for (int k = 0; k < got[1].n; k++)
        assert_int_equal(got[1].a[k].request, 2 * k);   /* a's, in order */
    finish(rt);
}

static void test_no_answer(void **state)
{
    (void)state;
    PlcRuntime *rt = start();
    fake.mute = 1;
    uint32_t a = command_queue_open_client(queue, on_answer, &got[1]);
    MainCommand c = stop_cmd();
    assert_int_equal(command_queue_submit(queue, a, 7, &c), REASON_NONE);
    /* COMMAND_ANSWER_TIMEOUT_NS = 2 s after it was sent (at the first instant, 0): NO_ANSWER
     * at the first instant past it */
    run(rt, 6000);
    assert_int_equal(got[1].n, 1);
    assert_int_equal(got[1].t_ns[0], COMMAND_ANSWER_TIMEOUT_NS + T_NS);
    assert_int_equal(got[1].a[0].code, REASON_NO_ANSWER);
    assert_int_equal(got[1].a[0].request, 7);
    assert_non_null(strstr(got[1].a[0].text, "did not answer"));
    finish(rt);
}

static void test_second_declarer_refused(void **state)
{
    (void)state;
    char err[256];
    plc_registry_clear();
    PlcRuntime *rt = plc_test_create(&cfg, "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n", 1, 0);
    assert_true(plc_client_declare(rt, MAIN1_COMMAND_PV, &main_command_type, "", 0, NULL) >= 0);
    assert_null(command_queue_attach(rt, err, sizeof err));
    assert_non_null(strstr(err, "cannot declare Main1.command"));
    plc_runtime_destroy(rt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_and_routing),
        cmocka_unit_test(test_full_queue_and_closed_client),
        cmocka_unit_test(test_no_answer),
        cmocka_unit_test(test_second_declarer_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
