/* test_plc_killsave.c -- issue 10 item 8: the whole application (the shipped task table
 * tasks/tasks.cfg, the twin as its bus, emulated X20CP1486 time) changes its parameter set
 * again and again while the runtime saves RETAIN, and is killed with SIGKILL at random
 * moments, hundreds of times; every warm restart must find the old or the new set, whole.
 *
 * The same program is the application (`--child FILE PERIOD_MS`) and the test: the parent
 * starts a child, kills it after a random delay, checks the file it left (its own decoder
 * of the RETAIN format, independent of plc_retain.c) and the next child's warm restart.
 * The same again in real time (`--child-rt`, fewer kills: the 500 ms of ParamCheck are real).
 * KILLSAVE_KILLS (default 300), KILLSAVE_RT_KILLS (12) and KILLSAVE_SEED change the
 * campaigns (`make kill-soak`). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <dirent.h>
#include <errno.h>
#include <pthread.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "params/param_validate.h"
#include "plc_runtime/plc_app.h"
#include "plc_runtime/plc_client.h"
#include "plc_runtime/plc_config.h"
#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_retain.h"
#include "plc_runtime/plc_rt.h"
#include "plc_runtime/plc_runtime.h"
#include "twin/twin.h"
#include "robot/robot_param.h"
#include "tasks/app_params.h"
#include "tests/plc_runtime/plc_rt_lock.h"
#include "tasks/main/main1_interface.h"
#include "tasks/model_interface.h"

#ifndef KILLSAVE_CONFIG
#define KILLSAVE_CONFIG "tasks/tasks.cfg"
#endif

/* Saves every 50 ms of emulated time: ParamCheck (class #8, 500 ms) lets Main1 apply a set
 * every 0.5 s, so each set is saved 10 times, and most wall time of a child is spent inside
 * saves (fsync, ~1.5 ms each here, far more when other jobs use the disk). */
#define SAVE_PERIOD_MS 50
/* Kill moments, emulated: 1 in 8 at a random time 0-KILL_WINDOW_MS after the start (the
 * start itself -- task table, twin, every init, the warm restore -- takes ~15 ms, the first
 * save comes ~10 ms later); the others after a random number 0..KILL_SAVES_MAX of finished
 * saves plus a random part of one save period: 1.25 sets per kill on average, whatever the
 * disk's speed. */
#define KILL_WINDOW_MS 40
#define KILL_SAVES_MAX 25
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
/* Under the sanitizers (make test-sanitize) each start is ~3 times slower: they look at
 * the same code paths with fewer kills, the counts are the plain build's. */
#define DEFAULT_KILLS 100
#else
#define DEFAULT_KILLS 300
#endif
/* Real time: ParamCheck's 500 ms are real, so a kill comes 0-1.2 s after the start (two
 * sets on average); the supervisor saves every 5 ms (every 20 ms it would rarely be hit). */
#define RT_SAVE_PERIOD_MS 5
#define RT_KILL_WINDOW_MS 1200
#define DEFAULT_RT_KILLS 12

/* --- the two parameter sets: generation g has set (g odd ? A : B) ---------------------- */

/* A is the default set (generation 1 is robot_param_default: Main1's initial value). B is
 * MODEL.md's 0.25 kg payload mismatch, with fields at the start, middle and end of the
 * struct changed too, so a file mixing the two in any part would equal neither. */
static void set_for(uint32_t g, RobotParameter *P)
{
    robot_param_default(P);
    if (g % 2 == 0) {
        P->l4center *= 1.01;          /* geometry, near the struct's start */
        P->MassLoad += 0.25;          /* kg */
        P->Iloady *= 2.0;
        P->FrictionCoulomb *= 1.05;
        P->MotorTorqueMax = 7.5;      /* N m, limits */
        P->WorkspaceRadius *= 0.99;   /* the last section */
    }
}

/* 0 when S is generation S->generation's set exactly and passes the validator; else why. */
static const char *set_verdict(const ModelParamSet *S)
{
    RobotParameter want;
    ParseError perr;
    if (S->generation == 0)
        return "generation 0";
    set_for(S->generation, &want);
    if (memcmp(&want, &S->P, sizeof want) != 0) {
        RobotParameter other;
        set_for(S->generation + 1, &other);
        return memcmp(&other, &S->P, sizeof other) == 0 ? "the other set under this generation"
                                                        : "a mix of the sets (neither A nor B)";
    }
    if (robot_param_validate(&S->P, &perr) != 0)
        return "refused by robot_param_validate";
    return NULL;
}

/* ==================================================================== the child ======== */

typedef struct Child {
    PlcRuntime *rt;
    int pv_cmd, pv_prq, pv_reply, pv_param;
    uint32_t cmd_counter, prq_counter;
    int waiting;              /* a PARAM_SET sent, its answer not yet seen */
    uint32_t committed;       /* the generation the last set sent is to have in force */
    uint32_t seen_gen;
    uint64_t saves;
    volatile sig_atomic_t stop;
} Child;

static Child C;

/* One line to the parent, unbuffered: what was written before a kill is in the pipe. */
static void say(const char *fmt, ...)
{
    char line[256];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(line, sizeof line - 1, fmt, ap);
    va_end(ap);
    if (n < 0)
        return;
    if (n > (int)sizeof line - 2)
        n = (int)sizeof line - 2;
    line[n++] = '\n';
    for (int off = 0; off < n;) {
        ssize_t w = write(1, line + off, (size_t)(n - off));
        if (w <= 0 && errno != EINTR)
            _exit(4);
        off += w > 0 ? (int)w : 0;
    }
}

static int tx_write(int pv, const PlcType *type, const void *value)
{
    PlcTx tx;
    if (plc_client_begin(C.rt, &tx) != PLC_OK)
        return -1;
    if (plc_client_tx_write(&tx, pv, type, value) != PLC_OK) {
        plc_client_abort(&tx);
        return -1;
    }
    return plc_client_commit(&tx) == PLC_OK ? 0 : -1;
}

/* The HMI: reads the set in force (said when it changes) and Main1's reply, commits the
 * next set when the last one is answered. Emulated: at every bus instant, after which the
 * supervisor's RETAIN tick runs (t_ns >= 0); real time: the client thread's loop. */
static void hmi(PlcRuntime *rt, int64_t t_ns)
{
    ModelParamSet S;
    MainReply rp;
    /* One snapshot: the set in force and the reply from the same hand-over of Main1. */
    const PlcPvRef refs[2] = {{C.pv_param, 0, &model_type_param_set},
                              {C.pv_reply, 0, &main_reply_type}};
    void *const outs[2] = {&S, &rp};
    if (plc_client_read_many(rt, refs, outs, 2, NULL) != PLC_OK) {
        say("FAIL cannot read Main1.param and Main1.reply");
        _exit(3);
    }
    if (S.generation != C.seen_gen) {
        const char *why = set_verdict(&S);
        say("applied %u %s", S.generation, why ? why : "ok");
        C.seen_gen = S.generation;
    }
    if (t_ns >= 0) {
        /* The save copies the same publication just read (one thread: nothing runs between),
         * so a finished save is known to hold S. In real time the supervisor saves on its
         * own thread; there the file decoded after the kill is what is known durable. */
        plc_retain_tick(rt, t_ns);
        if (rt->retain.saves != C.saves) {
            C.saves = rt->retain.saves;
            say("durable %u", S.generation);
        }
    }
    if (C.waiting && rp.ack_counter == C.cmd_counter) {
        if (!rp.accepted) {
            say("FAIL PARAM_SET refused: %s", rp.reason);
            _exit(3);
        }
        /* Main1 applies the set and answers in one cycle: in one snapshot the accepted
         * reply comes with the set it put in force, in real time too. */
        if (S.generation != C.committed) {
            say("FAIL PARAM_SET %u answered with generation %u in force", C.committed,
                S.generation);
            _exit(3);
        }
        C.waiting = 0;
    }
    if (!C.waiting) {   /* a new request counter, PARAM_SET */
        AppParamRequest rq = {.counter = ++C.prq_counter};
        set_for(S.generation + 1, &rq.P);
        MainCommand cmd = {.counter = ++C.cmd_counter, .code = CMD_PARAM_SET};
        say("commit %u", S.generation + 1);
        C.committed = S.generation + 1;
        if (tx_write(C.pv_prq, &app_param_request_type, &rq) != 0 ||
            tx_write(C.pv_cmd, &main_command_type, &cmd) != 0) {
            say("FAIL the transaction failed");
            _exit(3);
        }
        C.waiting = 1;
    }
}

static void between(PlcRuntime *rt, int64_t t_ns, void *user)
{
    (void)user;
    hmi(rt, t_ns);
}

/* Real time: the HMI every millisecond on its own thread, beside the task classes, the
 * bus thread and the supervisor (which saves RETAIN every period, plc_rt.c). */
static void *client_thread(void *arg)
{
    PlcRuntime *rt = arg;
    for (;;) {
        hmi(rt, -1);
        nanosleep(&(struct timespec){0, 1000000}, NULL);
    }
    return NULL;
}

/* The application until it is killed, emulated or (realtime) in real time. Lines: "start G
 * verdict" (after the warm restore), "commit G", "applied G verdict", "durable G"
 * (emulated), or "FAIL why" (exit 3). */
static int child_main(const char *file, int period_ms, int realtime)
{
    PlcConfig cfg;
    ParseError perr;
    char err[PLC_ERR_MAX + 256], text[PARSE_ERROR_TEXT_MAX];
    char *log = NULL;
    size_t loglen = 0;
    if (plc_app_register() != 0 || twin_register() != 0) {
        say("FAIL cannot register the application or the twin");
        return 3;
    }
    if (plc_config_parse_file(&cfg, KILLSAVE_CONFIG, &perr) != 0) {
        say("FAIL %s", parse_error_text(&perr, text, sizeof text));
        return 3;
    }
    cfg.nservices = 0; /* this child is the operator: not the table's command console */
    /* Real time on a shared VM: a late cycle is logged, not the shipped table's service mode,
     * so that the application goes on taking parameter sets (the saves go on either way). */
    if (realtime)
        cfg.reaction = PLC_REACT_LOG;
    C.rt = plc_runtime_create(&cfg, !realtime, err, sizeof err);
    if (!C.rt) {
        say("FAIL %s", err);
        return 3;
    }
    FILE *mem = open_memstream(&log, &loglen);
    C.rt->log_file = mem;
    C.rt->quiet = 1;
    if (!mem || plc_runtime_set_retain(C.rt, file, 0, (int64_t)period_ms * 1000000) != PLC_OK) {
        say("FAIL cannot set the retain file");
        return 3;
    }
    C.pv_cmd = plc_client_declare(C.rt, MAIN1_COMMAND_PV, &main_command_type, "", 0, NULL);
    C.pv_prq = plc_client_declare(C.rt, APP_PARAM_REQUEST_PV, &app_param_request_type, "", 0, NULL);
    if (C.pv_cmd < 0 || C.pv_prq < 0 || plc_runtime_init(C.rt, err, sizeof err) != 0) {
        say("FAIL %s", C.pv_cmd < 0 || C.pv_prq < 0 ? "cannot declare the client's variables" : err);
        return 3;
    }
    fflush(mem);
    /* The restore's line is read; the rest (late cycles in real time) is not this test's. */
    C.rt->log_file = realtime ? fopen("/dev/null", "w") : NULL;
    const char *restored = strstr(log, "warm restart: RETAIN variables restored");
    if (!restored && !strstr(log, "no retain file yet")) {
        char *nl = strchr(log, '\n');
        if (nl)
            *nl = '\0';
        say("FAIL the warm restart refused the file: %.200s", log);
        return 3;
    }
    C.pv_reply = plc_client_find(C.rt, MAIN1_REPLY_PV);
    C.pv_param = plc_client_find(C.rt, MODEL_PV_PARAM);
    ModelParamSet S;
    if (C.pv_reply < 0 || C.pv_param < 0 ||
        plc_client_read(C.rt, C.pv_param, &model_type_param_set, &S) != 0) {
        say("FAIL the table runs no Main1");
        return 3;
    }
    const char *why = set_verdict(&S);
    say("start %u %s %s", S.generation, restored ? "restored" : "fresh", why ? why : "ok");
    C.seen_gen = S.generation;
    PlcRunLimits lim = {0, 3600LL * 1000000000LL, &C.stop};
    if (realtime) {
        PlcRtReport rep;
        pthread_t th;
        if (pthread_create(&th, NULL, client_thread, C.rt) != 0) {
            say("FAIL cannot start the client thread");
            return 3;
        }
        plc_rt_run(C.rt, &lim, NULL, &rep);
    } else {
        plc_runtime_set_between(C.rt, between, NULL);
        plc_emulate_run(C.rt, &lim, NULL);
    }
    say("FAIL the run ended (service mode %d, %llu violations)", C.rt->service_mode,
        (unsigned long long)C.rt->violations);
    return 3;
}

/* ==================================================================== the parent ======= */

static char dir[256], file[300];
static char self[1024];

/* The RETAIN file as the format says (plc_retain.c's header comment), decoded here on its
 * own: 1 and *S when the file is complete (magic, byte-order mark, one variable of
 * sizeof(ModelParamSet) bytes, checksum), 0 when there is none, -1 with why. */
static int decode_file(const char *path, ModelParamSet *S, const char **why)
{
    uint8_t buf[8 + 4 + 4 + 8 + 8 + sizeof(ModelParamSet) + 8 + 1];
    int fd = open(path, O_RDONLY);
    if (fd < 0) {
        *why = "cannot open";
        return errno == ENOENT ? 0 : -1;
    }
    ssize_t n = read(fd, buf, sizeof buf);
    close(fd);
    uint32_t bom, nvars;
    uint64_t payload, sum, h = 14695981039346656037ULL;
    if (n != (ssize_t)sizeof buf - 1) {
        *why = n < (ssize_t)sizeof buf - 1 ? "truncated" : "too long";
        return -1;
    }
    memcpy(&bom, buf + 8, 4);
    memcpy(&nvars, buf + 12, 4);
    memcpy(&payload, buf + 24, 8);
    memcpy(&sum, buf + n - 8, 8);
    for (ssize_t i = 0; i < n - 8; i++)
        h = (h ^ buf[i]) * 1099511628211ULL;   /* FNV-1a 64 */
    if (memcmp(buf, "PLCRETN1", 8) != 0 || bom != 0x01020304u || nvars != 1 ||
        payload != sizeof(ModelParamSet)) {
        *why = "bad header";
        return -1;
    }
    if (h != sum) {
        *why = "bad checksum";
        return -1;
    }
    memcpy(S, buf + 32, sizeof *S);
    return 1;
}

/* Temporaries in dir: of pid (pid > 0) or all of them (pid 0). */
static int temps(pid_t pid)
{
    char pre[64];
    int n = 0;
    snprintf(pre, sizeof pre, ".%s.tmp.%ld.", strrchr(file, '/') + 1, (long)pid);
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d)) != NULL;)
        n += pid ? strncmp(e->d_name, pre, strlen(pre)) == 0 : strstr(e->d_name, ".tmp.") != NULL;
    if (d)
        closedir(d);
    return n;
}

typedef struct Run {
    pid_t pid;
    int fd;
    char out[1 << 16];
    size_t len;
} Run;

static void spawn(Run *r, int realtime)
{
    int p[2];
    char period[16];
    snprintf(period, sizeof period, "%d", realtime ? RT_SAVE_PERIOD_MS : SAVE_PERIOD_MS);
    assert_int_equal(pipe(p), 0);
    r->len = 0;
    r->out[0] = '\0';
    r->pid = fork();
    assert_true(r->pid >= 0);
    if (r->pid == 0) {
        dup2(p[1], 1);
        close(p[0]);
        close(p[1]);
        execl(self, self, realtime ? "--child-rt" : "--child", file, period, (char *)NULL);
        _exit(127);
    }
    close(p[1]);
    r->fd = p[0];
}

/* Everything the child wrote (after its end). */
static void drain(Run *r)
{
    ssize_t n;
    while (r->len < sizeof r->out - 1 &&
           ((n = read(r->fd, r->out + r->len, sizeof r->out - 1 - r->len)) > 0 ||
            (n < 0 && errno == EINTR)))
        r->len += n > 0 ? (size_t)n : 0;
    r->out[r->len] = '\0';
    close(r->fd);
}

static void sleep_ms(double ms)
{
    struct timespec ts = {(time_t)(ms / 1000), (long)((ms - (double)(time_t)(ms / 1000) * 1000) * 1e6)};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
}

typedef struct Tally {
    int kills, killed_mid_save, starts_restored, starts_fresh;
    int corrupt, mixed, older, newer, refused;
    uint32_t last_durable, max_commit, max_gen;
    long applied, saves;
} Tally;

/* The lines of one child: the start (checks the previous kill), its sets and saves. */
static void account(Tally *t, const char *out, int round)
{
    const char *line = out;
    while (*line) {
        const char *nl = strchr(line, '\n');
        size_t n = nl ? (size_t)(nl - line) : strlen(line);
        char l[256], word[16], verdict[128] = "";
        unsigned g = 0;
        snprintf(l, sizeof l, "%.*s", (int)(n < sizeof l - 1 ? n : sizeof l - 1), line);
        line += nl ? n + 1 : n;
        if (strncmp(l, "FAIL", 4) == 0) {
            t->refused++;
            print_message("round %d: %s\n", round, l);
            continue;
        }
        if (sscanf(l, "%15s %u %127[^\n]", word, &g, verdict) < 2) {
            if (nl)
                fail_msg("round %d: unexpected line '%s'", round, l);
            continue;   /* the last line, cut by the kill */
        }
        if (strcmp(word, "start") == 0) {
            strstr(verdict, "fresh") ? t->starts_fresh++ : t->starts_restored++;
            if (!strstr(verdict, " ok")) {
                t->mixed++;
                print_message("round %d: restart found generation %u: %s\n", round, g, verdict);
            }
            if (g < t->last_durable) {
                t->older++;
                print_message("round %d: restart found generation %u, older than %u (saved)\n",
                              round, g, t->last_durable);
            }
            if (g > t->max_commit && g != 1) {
                t->newer++;
                print_message("round %d: restart found generation %u, never committed (last %u)\n",
                              round, g, t->max_commit);
            }
        } else if (strcmp(word, "commit") == 0) {
            t->max_commit = g > t->max_commit ? g : t->max_commit;
        } else if (strcmp(word, "applied") == 0) {
            t->applied++;
            t->max_gen = g > t->max_gen ? g : t->max_gen;
            if (strcmp(verdict, "ok") != 0) {
                t->mixed++;
                print_message("round %d: applied generation %u: %s\n", round, g, verdict);
            }
        } else if (strcmp(word, "durable") == 0) {
            t->saves++;
            t->last_durable = g > t->last_durable ? g : t->last_durable;
        }
    }
}

/* The file a kill left, decoded independently: complete, one of the committed sets, not
 * older than the last save the child reported finished. */
static void check_file(Tally *t, int round)
{
    ModelParamSet S;
    const char *why = NULL;
    int rc = decode_file(file, &S, &why);
    if (rc == 0)
        return;   /* killed before the first save ever finished */
    if (rc < 0) {
        t->corrupt++;
        print_message("round %d: the file is not complete: %s\n", round, why);
        return;
    }
    if ((why = set_verdict(&S)) != NULL) {
        t->mixed++;
        print_message("round %d: the file holds generation %u: %s\n", round, S.generation, why);
    }
    if (S.generation < t->last_durable) {
        t->older++;
        print_message("round %d: the file holds generation %u, older than %u (saved)\n", round,
                      S.generation, t->last_durable);
    }
    if (S.generation > t->max_commit && S.generation != 1) {
        t->newer++;
        print_message("round %d: the file holds generation %u, never committed\n", round,
                      S.generation);
    }
    if (S.generation > t->last_durable)
        t->last_durable = S.generation;   /* on disk now: what a restart must find at least */
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* More of what the child wrote, without waiting. */
static void peek(Run *r)
{
    int fl = fcntl(r->fd, F_GETFL);
    fcntl(r->fd, F_SETFL, fl | O_NONBLOCK);
    ssize_t n = read(r->fd, r->out + r->len, sizeof r->out - 1 - r->len);
    fcntl(r->fd, F_SETFL, fl);
    r->len += n > 0 ? (size_t)n : 0;
    r->out[r->len] = '\0';
}

/* kills rounds of start, random wait, SIGKILL, checks; then one more start that checks the
 * last kill's file and saves once. */
static void campaign(int realtime, int kills, double window_ms)
{
    const char *s = getenv("KILLSAVE_SEED");
    unsigned seed = s ? (unsigned)strtoul(s, NULL, 10) : (unsigned)time(NULL);
    assert_true(kills > 0);
    srand(seed);
    snprintf(dir, sizeof dir, "/tmp/plc_killsave.XXXXXX");
    assert_non_null(mkdtemp(dir));
    snprintf(file, sizeof file, "%s/plc.retain", dir);
    Tally t = {0};
    pid_t last = 0;
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    for (int round = 0; round <= kills; round++) {
        Run r;
        spawn(&r, realtime);
        if (round < kills && (realtime || rand() % 8 == 0)) {
            sleep_ms(window_ms * (double)rand() / RAND_MAX);
        } else if (round < kills) {
            /* Emulated: after a random number of finished saves, then a random part of one
             * save period more (into the emulation or the next save: the period as this
             * child runs it, measured), so the sets reached and the share of kills inside a
             * save depend neither on the disk's speed today nor on the build's. */
            int want = rand() % (KILL_SAVES_MAX + 1), seen = 0;
            double t_first = 0, t_want = 0, period_ms = 2.0;
            for (int waited = 0; seen < want && waited < 40000; waited++) {
                sleep_ms(0.25);
                peek(&r);
                int before = seen;
                seen = 0;
                for (const char *q = r.out; (q = strstr(q, "durable ")) != NULL; q++)
                    seen++;
                if (before == 0 && seen > 0)
                    t_first = now_ms();
                if (seen >= want)
                    t_want = now_ms();
                if (strstr(r.out, "FAIL"))
                    break;
            }
            if (want >= 3 && seen > 1)
                period_ms = (t_want - t_first) / (seen - 1);
            sleep_ms(period_ms * (double)rand() / RAND_MAX);
        } else {   /* the last start: until its start line and its first save */
            for (int waited = 0; waited < 5000 && !strstr(r.out, realtime ? "start " : "durable ");
                 waited++) {
                sleep_ms(1);
                peek(&r);
            }
            if (realtime)   /* the supervisor's save: several periods after the start */
                sleep_ms(10 * RT_SAVE_PERIOD_MS);
        }
        kill(r.pid, SIGKILL);
        int st;
        assert_int_equal(waitpid(r.pid, &st, 0), r.pid);
        drain(&r);
        if (!WIFSIGNALED(st) || WTERMSIG(st) != SIGKILL)
            fail_msg("round %d: the child ended by itself (status %d): %s", round, st, r.out);
        if (round < kills) {
            t.kills++;
            t.killed_mid_save += temps(r.pid) > 0;   /* created, not yet renamed */
        }
        if (getenv("KILLSAVE_VERBOSE"))
            print_message("round %d: %.300s\n", round, r.out);
        account(&t, r.out, round);
        check_file(&t, round);
        if (round == kills) {
            assert_non_null(strstr(r.out, "start "));
            last = r.pid;
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &w1);
    double wall = (double)(w1.tv_sec - w0.tv_sec) + (double)(w1.tv_nsec - w0.tv_nsec) * 1e-9;
    print_message("SIGKILL during persistence (%s): %d kills in %.1f s (seed %u), %d of them "
                  "between a temporary's creation and its rename; %d warm restarts restored the "
                  "file, %d found none yet; %ld sets applied (last generation %u), %ld saves "
                  "reported finished; corrupt files %d, mixed or invalid sets %d, older than the "
                  "last save %d, never committed %d, refused or failed %d\n",
                  realtime ? "real time" : "emulated", t.kills, wall, seed, t.killed_mid_save,
                  t.starts_restored, t.starts_fresh, t.applied, t.max_gen, t.saves, t.corrupt,
                  t.mixed, t.older, t.newer, t.refused);
    assert_int_equal(t.corrupt, 0);
    assert_int_equal(t.mixed, 0);
    assert_int_equal(t.older, 0);
    assert_int_equal(t.newer, 0);
    assert_int_equal(t.refused, 0);
    /* The campaign did what it claims: the set changed again and again across the kills
     * (emulated ~1 set per kill, fewer when other jobs slow the fsyncs down; real time one
     * per ParamCheck cycle of 500 ms) and, emulated, kills hit saves (real time: a save is
     * ~5 % of the time, counted, not required): a run where neither happens shows nothing. */
    assert_true(t.max_gen >= (realtime ? 3u : 4u));
    if (!realtime)
        assert_true(t.killed_mid_save > 0);
    /* The last child's first save removed every killed saver's temporary (only its own, if
     * its kill hit its next save, may remain). */
    assert_int_equal(temps(0) - temps(last), 0);
}

/* The campaign's folder goes, whatever the outcome. */
static int remove_dir(void **state)
{
    (void)state;
    char cmd[600];
    if (!dir[0] || strncmp(dir, "/tmp/plc_killsave.", 18) != 0)
        return 0;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    dir[0] = '\0';
    return system(cmd) == 0 ? 0 : -1;
}

static int env_count(const char *name, int fallback)
{
    const char *v = getenv(name);
    return v ? atoi(v) : fallback;
}

static void test_sigkill_during_persistence(void **state)
{
    (void)state;
    campaign(0, env_count("KILLSAVE_KILLS", DEFAULT_KILLS), KILL_WINDOW_MS);
}

/* The same in real time: the task classes, the bus and the supervisor's saves on their own
 * threads, the client on another, so the save's copy races the publications it must take
 * whole (the seqlock hand-over, plc_pv_copy_producer). One real-time test at a time on the
 * machine (plc_rt_lock). */
static void test_sigkill_during_persistence_real_time(void **state)
{
    (void)state;
    plc_rt_lock();
    campaign(1, env_count("KILLSAVE_RT_KILLS", DEFAULT_RT_KILLS), RT_KILL_WINDOW_MS);
}

int main(int argc, char **argv)
{
    if (argc == 4 && strcmp(argv[1], "--child") == 0)
        return child_main(argv[2], atoi(argv[3]), 0);
    if (argc == 4 && strcmp(argv[1], "--child-rt") == 0)
        return child_main(argv[2], atoi(argv[3]), 1);
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0)
        return 1;
    self[n] = '\0';
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_sigkill_during_persistence, remove_dir),
        cmocka_unit_test_teardown(test_sigkill_during_persistence_real_time, remove_dir),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
