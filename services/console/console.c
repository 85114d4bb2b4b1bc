/* console.c -- the command console service (console.h): Unix-socket connections and stdin,
 * each a client of the command queue; lines in, answers out, all non-blocking in its poll. */
#define _GNU_SOURCE
#include "services/console/console.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "plc_runtime/plc_service.h"
#include "services/command/command_queue.h"
#include "tasks/main/command_table.h"

typedef struct Conn {
    int fd;                         /* -1: free; STDIN_FILENO for stdin (answers on stdout) */
    uint32_t client;                /* in the command queue */
    uint32_t next_request;          /* a line without its own number gets this one */
    char in[CONSOLE_IN_MAX];        /* bytes read, lines not yet taken */
    size_t nin;
    int overlong;                   /* the line being read is too long: dropped at its end */
    int wait_cond;                  /* a `wait` holds the next lines back: WAIT_* */
    int64_t wait_from_ns, wait_for_ns;
    char out[CONSOLE_OUT_MAX];
    size_t nout;
    int closing;                    /* the peer went away, or it said quit and has its answers */
    int quitting;                   /* quit or the peer's end: closed once all is answered */
    int eof;                        /* the peer sent its last byte */
    uint32_t watch_request;         /* an accepted motion: its workspace check reported */
    int watching;
} Conn;

typedef struct Console {
    PlcRuntime *rt;
    CommandQueue *queue;
    char path[sizeof ((struct sockaddr_un *)0)->sun_path];
    int use_stdin;
    int listen_fd;
    int pv_status;
    Conn conn[CONSOLE_CONNECTIONS_MAX];
} Console;

static Console console;

/* `wait COND [S]`: the client's commands answered (and their workspace checks reported),
 * then COND, within S seconds of runtime time. */
enum { WAIT_NONE, WAIT_ANSWERED, WAIT_MOTORS_ON, WAIT_AT_HOME, WAIT_IDLE };
static const char *const WAIT_NAMES[] = {"", "answered", "motors_on", "at_home", "idle"};
static int64_t now_ns;   /* the poll's runtime time (a wait's clock) */

/* --- output ------------------------------------------------------------------------------ */

static void say(Conn *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void say(Conn *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(c->out + c->nout, sizeof c->out - c->nout, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof c->out - c->nout)
        c->closing = 1;   /* a client that does not read its answers is let go */
    else
        c->nout += (size_t)n;
}

static void flush(Conn *c)
{
    while (c->nout > 0) {
        ssize_t n = c->fd == STDIN_FILENO ? write(STDOUT_FILENO, c->out, c->nout)
                                          : send(c->fd, c->out, c->nout, MSG_DONTWAIT | MSG_NOSIGNAL);
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK))
            return;
        if (n <= 0) {
            c->closing = 1;
            c->nout = 0;
            return;
        }
        memmove(c->out, c->out + n, c->nout - (size_t)n);
        c->nout -= (size_t)n;
    }
}

static Conn *conn_of(uint32_t client)
{
    for (int i = 0; i < CONSOLE_CONNECTIONS_MAX; i++)
        if (console.conn[i].fd >= 0 && console.conn[i].client == client)
            return &console.conn[i];
    return NULL;
}

/* The command queue's answer to one of our clients (its lock held: only buffer it). */
static void on_answer(const CommandAnswer *a, void *user)
{
    (void)user;
    Conn *c = conn_of(a->client);
    if (!c)
        return;
    if (a->accepted)
        say(c, "answer client=%u request=%u accepted\n", a->client, a->request);
    else
        say(c, "answer client=%u request=%u refused %s: %s\n", a->client, a->request,
            main_reason_name(a->code), a->text);
    if (a->accepted && c->watching == 1 && c->watch_request == a->request)
        c->watching = 2;   /* its workspace check is reported when it ends */
    else if (c->watch_request == a->request)
        c->watching = 0;
}

/* --- the lines ----------------------------------------------------------------------- */

static void status_line(Conn *c)
{
    MainStatus s;
    if (console.pv_status < 0 ||
        plc_client_read(console.rt, console.pv_status, &main_status_type, &s) != PLC_OK) {
        say(c, "status unavailable: no %s\n", MAIN1_STATUS_PV);
        return;
    }
    s.message[sizeof s.message - 1] = '\0';
    say(c, "status state=%s motors_on=%d axes_ready=%d at_home=%d refused=%d error=%d "
        "service_mode=%d p_act=%.6f,%.6f,%.6f code=%s message=%s\n", main_state_name(s.state),
        s.motors_on, s.axes_ready, s.at_home, s.refused, s.error, plc_client_service_mode(console.rt), s.p_act[0],
        s.p_act[1], s.p_act[2], main_reason_name(s.message_code), s.message);
}

static void help(Conn *c)
{
    say(c, "commands ([N] first: its request number):\n");
    for (int i = 0; i < command_table_count; i++) {
        const CommandSpec *s = &command_table[i];
        say(c, "  %s %s   [%s] in %s\n", s->words, s->args, s->units, s->accepted_in);
    }
    say(c, "  status   the state, the actual TCP, the latest message\n"
        "  force PATH VALUE, release PATH|all, forced   (what [force] allows)\n"
        "  quit\nend help\n");
}

/* force PATH VALUE / release PATH|all / forced: the commissioning engineer's forces
 * (plc_client.h; allowed by the table's [force] section), logged with this client as who.
 * 1 when the line was one of them. */
static int force_line(Conn *c, const char *p)
{
    char who[32], path[PLC_FORCE_PATH_MAX], why[256];
    int n = 0;
    snprintf(who, sizeof who, "console:%u", c->client);
    if (strncmp(p, "force ", 6) == 0) {
        if (sscanf(p + 6, "%95s %n", path, &n)   /* PLC_FORCE_PATH_MAX - 1 */ != 1 || p[6 + n] == '\0') {
            say(c, "force refused: force PATH VALUE\n");
        } else if (plc_client_force_text(console.rt, path, p + 6 + n, who, why, sizeof why) != PLC_OK) {
            say(c, "force refused: %s\n", why);
        } else {
            say(c, "forced %s\n", path);
        }
        return 1;
    }
    if (strncmp(p, "release ", 8) == 0) {
        int rc = strcmp(p + 8, "all") == 0 ? plc_client_release_all(console.rt, who)
                                           : plc_client_release(console.rt, p + 8, who);
        if (rc < 0)
            say(c, "release refused: %s is not forced\n", p + 8);
        else
            say(c, "released %s\n", p + 8);
        return 1;
    }
    if (strcmp(p, "forced") == 0) {
        PlcForceInfo f[CONSOLE_FORCES_LISTED];
        int k = plc_client_forced(console.rt, f, CONSOLE_FORCES_LISTED);
        for (int i = 0; i < k; i++)
            say(c, "forced %s := %s (%s) by %s since %.6f s\n", f[i].path, f[i].value,
                f[i].type_name, f[i].who, f[i].since_ns / 1e9);
        say(c, "end forced %d\n", k < 0 ? 0 : k);
        return 1;
    }
    return 0;
}

/* wait COND [S]: 1 when the line was one. */
static int wait_line(Conn *c, const char *p)
{
    if (strncmp(p, "wait ", 5) != 0)
        return 0;
    char cond[16] = "";
    double s = CONSOLE_WAIT_DEFAULT_S;
    char extra;
    int n = sscanf(p + 5, "%15s %lf %c", cond, &s, &extra);
    int which = WAIT_NONE;
    for (int i = WAIT_ANSWERED; i <= WAIT_IDLE; i++)
        if (strcmp(cond, WAIT_NAMES[i]) == 0)
            which = i;
    if (which == WAIT_NONE || n < 1 || n > 2 || !(s > 0 && s <= 3600)) {
        say(c, "wait refused: wait answered|motors_on|at_home|idle [SECONDS, 0..3600]\n");
        return 1;
    }
    c->wait_cond = which;
    c->wait_from_ns = now_ns;
    c->wait_for_ns = (int64_t)(s * 1e9);
    return 1;
}

/* Main1.status, read once per poll for the connections that watch or wait (*have: 0 not
 * yet read, 1 read, -1 unreadable). NULL when unreadable. */
static const MainStatus *poll_status(MainStatus *st, int *have)
{
    if (*have == 0) {
        *have = console.pv_status >= 0 &&
                plc_client_read(console.rt, console.pv_status, &main_status_type, st) == PLC_OK
                ? 1 : -1;
        st->message[sizeof st->message - 1] = '\0';
    }
    return *have > 0 ? st : NULL;
}

/* A running wait: done, timed out, or on. */
static void wait_step(Conn *c, MainStatus *buf, int *have)
{
    const MainStatus *st;
    if (!c->wait_cond || (st = poll_status(buf, have)) == NULL)
        return;
    int answered = c->watching == 0 && command_queue_unanswered(console.queue, c->client) == 0;
    int met = answered && (c->wait_cond == WAIT_ANSWERED ||
                           (c->wait_cond == WAIT_MOTORS_ON && st->motors_on) ||
                           (c->wait_cond == WAIT_AT_HOME && st->at_home) ||
                           (c->wait_cond == WAIT_IDLE && st->state == STATE_WAIT));
    double s = (double)(now_ns - c->wait_from_ns) / 1e9;
    if (met) {
        say(c, "wait %s ok after %.3f s\n", WAIT_NAMES[c->wait_cond], s);
    } else if (now_ns - c->wait_from_ns > c->wait_for_ns) {
        say(c, "wait %s timed out after %.3f s: state=%s error=%d code=%s message=%s\n",
            WAIT_NAMES[c->wait_cond], s, main_state_name(st->state), st->error,
            main_reason_name(st->message_code), st->message);
    } else {
        return;
    }
    c->wait_cond = WAIT_NONE;
}

/* One line: "[N] command ..." */
static void take_line(Conn *c, char *line)
{
    char *p = line, *end, why[160];
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p == '\0' || *p == '#')
        return;
    uint32_t request = c->next_request;
    if (*p >= '0' && *p <= '9') {
        unsigned long n = strtoul(p, &end, 10);
        if (end != p && (*end == ' ' || *end == '\t' || *end == '\0') && n <= UINT32_MAX) {
            request = (uint32_t)n;
            p = end;
            while (*p == ' ' || *p == '\t')
                p++;
        }
    }
    if (strcmp(p, "status") == 0) {
        status_line(c);
        return;
    }
    if (strcmp(p, "help") == 0) {
        help(c);
        return;
    }
    if (force_line(c, p) || wait_line(c, p))
        return;
    if (strcmp(p, "quit") == 0) {
        c->quitting = 1;   /* its commands still queued are answered first */
        return;
    }
    c->next_request = request + 1;   /* numbers go to commands, not to status or help */
    MainCommand cmd;
    if (command_parse(p, &cmd, why, sizeof why) != 0) {
        say(c, "answer client=%u request=%u refused %s: %s\n", c->client, request,
            main_reason_name(REASON_BAD_ARGUMENT), why);
        return;
    }
    int rc = command_queue_submit(console.queue, c->client, request, &cmd);
    if (rc != REASON_NONE) {
        say(c, "answer client=%u request=%u refused %s: the command queue holds %d commands\n",
            c->client, request, main_reason_name(rc), COMMAND_QUEUE_MAX);
        return;
    }
    if (command_starts_motion(cmd.code)) {
        c->watching = 1;
        c->watch_request = request;
    }
}

/* An accepted motion's workspace check, once Main1 has left STATE_CHECK_WORKSPACE. */
static void watch(Conn *c, MainStatus *buf, int *have)
{
    const MainStatus *s;
    if (c->watching != 2 || (s = poll_status(buf, have)) == NULL ||
        s->state == STATE_CHECK_WORKSPACE)
        return;
    if (s->refused)
        say(c, "workspace client=%u request=%u refused %s: %s\n", c->client, c->watch_request,
            main_reason_name(s->message_code), s->message);
    else
        say(c, "workspace client=%u request=%u ok\n", c->client, c->watch_request);
    c->watching = 0;
}

/* The lines read so far, one by one, until a wait holds the rest back. */
static void take_lines(Conn *c)
{
    size_t at = 0;
    while (!c->wait_cond && !c->closing) {
        char *nl = memchr(c->in + at, '\n', c->nin - at);
        if (!nl)
            break;
        *nl = '\0';
        if (nl > c->in + at && nl[-1] == '\r')
            nl[-1] = '\0';
        if (nl - (c->in + at) >= CONSOLE_LINE_MAX || c->overlong) {
            say(c, "answer client=%u request=%u refused %s: line longer than %d characters\n",
                c->client, c->next_request++, main_reason_name(REASON_BAD_ARGUMENT),
                CONSOLE_LINE_MAX - 1);
            c->overlong = 0;
        } else {
            take_line(c, c->in + at);
        }
        at = (size_t)(nl - c->in) + 1;
    }
    memmove(c->in, c->in + at, c->nin - at);
    c->nin -= at;
    if (c->nin == sizeof c->in) {   /* a line that fills the buffer: dropped to its end */
        c->overlong = 1;
        c->nin = 0;
    }
}

static void read_lines(Conn *c)
{
    for (int rounds = 0; rounds < 4 && !c->closing && !c->eof && c->nin < sizeof c->in; rounds++) {
        ssize_t n;   /* bounded per poll; a full buffer waits for its lines to be taken */
        if (c->fd == STDIN_FILENO) {
            struct pollfd pf = {STDIN_FILENO, POLLIN, 0};
            if (poll(&pf, 1, 0) != 1)
                break;
            n = read(STDIN_FILENO, c->in + c->nin, sizeof c->in - c->nin);
        } else {
            n = recv(c->fd, c->in + c->nin, sizeof c->in - c->nin, MSG_DONTWAIT);
        }
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR))
            break;
        if (n <= 0) {   /* the peer's end: what it sent still runs, then the connection ends */
            c->eof = c->quitting = 1;
            if (c->nin > 0 && c->nin < sizeof c->in && c->in[c->nin - 1] != '\n')
                c->in[c->nin++] = '\n';   /* its last line without a line end */
            break;
        }
        c->nin += (size_t)n;
        take_lines(c);
    }
    take_lines(c);
}

/* --- connections ----------------------------------------------------------------------- */

static void open_conn(int fd)
{
    for (int i = 0; i < CONSOLE_CONNECTIONS_MAX; i++) {
        Conn *c = &console.conn[i];
        if (c->fd >= 0)
            continue;
        memset(c, 0, sizeof *c);
        c->fd = fd;
        c->next_request = 1;
        c->client = command_queue_open_client(console.queue, on_answer, NULL);
        if (c->client == 0)
            break;
        say(c, "plc console: client %u (help lists the commands)\n", c->client);
        return;
    }
    if (fd != STDIN_FILENO) {
        static const char full[] = "plc console: too many clients\n";
        send(fd, full, sizeof full - 1, MSG_DONTWAIT | MSG_NOSIGNAL);
        close(fd);
    }
}

static void close_conn(Conn *c)
{
    command_queue_close_client(console.queue, c->client);
    if (c->fd != STDIN_FILENO)
        close(c->fd);
    c->fd = -1;
}

static void accept_all(void)
{
    for (int k = 0; k < CONSOLE_CONNECTIONS_MAX && console.listen_fd >= 0; k++) {
        int fd = accept4(console.listen_fd, NULL, NULL, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0)
            return;
        open_conn(fd);
    }
}

/* --- the service --------------------------------------------------------------------- */

static int console_declare(PlcRuntime *rt, const char *const *options, char *why, size_t len,
                           void *user)
{
    (void)user;
    const char *sock = getenv(CONSOLE_SOCKET_ENV);
    const char *in = plc_service_option(options, "stdin");
    if (!sock || !*sock)
        sock = plc_service_option(options, "socket");
    for (int i = 0; options[i]; i++)
        if (strncmp(options[i], "socket=", 7) != 0 && strncmp(options[i], "stdin=", 6) != 0) {
            snprintf(why, len, "unknown option '%s' (socket, stdin)", options[i]);
            return -1;
        }
    if (in && strcmp(in, "yes") != 0 && strcmp(in, "no") != 0) {
        snprintf(why, len, "stdin = '%s': yes or no", in);
        return -1;
    }
    memset(&console, 0, sizeof console);
    console.listen_fd = -1;
    console.use_stdin = in && strcmp(in, "yes") == 0;
    if (sock && strlen(sock) >= sizeof console.path) {
        snprintf(why, len, "socket path longer than %zu characters", sizeof console.path - 1);
        return -1;
    }
    if (!sock && !console.use_stdin) {
        snprintf(why, len, "neither socket = PATH nor stdin = yes: no way in");
        return -1;
    }
    snprintf(console.path, sizeof console.path, "%s", sock ? sock : "");
    for (int i = 0; i < CONSOLE_CONNECTIONS_MAX; i++)
        console.conn[i].fd = -1;
    console.rt = rt;
    console.queue = command_queue_attach(rt, why, len);
    return console.queue ? 0 : -1;
}

/* The socket: a live one (another plc answers on it) is refused, a stale file replaced. */
static int listen_socket(char *why, size_t len)
{
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    memcpy(a.sun_path, console.path, strlen(console.path) + 1);
    int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd >= 0 && connect(fd, (struct sockaddr *)&a, sizeof a) == 0) {
        close(fd);
        snprintf(why, len, "%s: another process answers on it", console.path);
        return -1;
    }
    if (fd >= 0)
        close(fd);
    struct stat st;
    if (lstat(console.path, &st) == 0 && S_ISSOCK(st.st_mode))
        unlink(console.path);
    fd = socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0 || bind(fd, (struct sockaddr *)&a, sizeof a) != 0 || listen(fd, 8) != 0 ||
        chmod(console.path, 0660) != 0) {
        snprintf(why, len, "%s: %s", console.path, strerror(errno));
        if (fd >= 0)
            close(fd);
        return -1;
    }
    console.listen_fd = fd;
    return 0;
}

static int console_start(PlcRuntime *rt, char *why, size_t len, void *user)
{
    (void)user;
    console.pv_status = plc_client_find(rt, MAIN1_STATUS_PV);
    if (console.path[0] && listen_socket(why, len) != 0)
        return -1;
    if (console.use_stdin)
        open_conn(STDIN_FILENO);
    if (console.path[0])
        fprintf(stderr, "plc: console: commands on %s (one per line; help lists them)\n",
                console.path);
    return 0;
}

static void console_poll(PlcRuntime *rt, int64_t t_ns, void *user)
{
    (void)rt;
    (void)user;
    now_ns = t_ns;
    accept_all();
    for (int i = 0; i < CONSOLE_CONNECTIONS_MAX; i++)
        if (console.conn[i].fd >= 0)
            read_lines(&console.conn[i]);
    command_queue_poll(console.queue, t_ns);
    MainStatus st;
    int have = 0;
    for (int i = 0; i < CONSOLE_CONNECTIONS_MAX; i++) {
        Conn *c = &console.conn[i];
        if (c->fd < 0)
            continue;
        watch(c, &st, &have);
        wait_step(c, &st, &have);
        if (c->quitting && !c->closing && !c->wait_cond && c->nin == 0 && c->watching == 0 &&
            command_queue_unanswered(console.queue, c->client) == 0) {
            say(c, "bye\n");
            c->closing = 1;
        }
        flush(c);
        if (c->closing && (c->nout == 0 || c->fd == STDIN_FILENO))
            close_conn(c);
    }
}

static void console_stop(PlcRuntime *rt, void *user)
{
    (void)rt;
    (void)user;
    for (int i = 0; i < CONSOLE_CONNECTIONS_MAX; i++)
        if (console.conn[i].fd >= 0) {
            flush(&console.conn[i]);
            close_conn(&console.conn[i]);
        }
    if (console.listen_fd >= 0) {
        close(console.listen_fd);
        unlink(console.path);
        console.listen_fd = -1;
    }
    command_queue_detach(console.queue);
    console.queue = NULL;
}

int console_register(void)
{
    PlcService s = {"console", console_declare, console_start, console_poll, console_stop,
                    0, NULL};
    return plc_service_register(&s);
}
