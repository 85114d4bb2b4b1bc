/* console_client.c -- `plc console [--socket PATH]`: a terminal or a script on a running
 * PLC's command console. Lines from stdin go to the socket, its answers to stdout; at the end
 * of stdin it says quit and prints the answers still due before the console closes. */
#define _GNU_SOURCE
#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "services/console/console.h"

static int usage(void)
{
    fprintf(stderr, "usage: plc console [--socket PATH]   (default $%s, else %s)\n",
            CONSOLE_SOCKET_ENV, CONSOLE_SOCKET_DEFAULT);
    return 1;
}

static int connect_to(const char *path)
{
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    if (strlen(path) >= sizeof a.sun_path) {
        fprintf(stderr, "plc console: socket path longer than %zu characters\n",
                sizeof a.sun_path - 1);
        return -1;
    }
    memcpy(a.sun_path, path, strlen(path) + 1);
    int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0 || connect(fd, (struct sockaddr *)&a, sizeof a) != 0) {
        fprintf(stderr, "plc console: %s: %s (is `plc run` with [service console] running?)\n",
                path, strerror(errno));
        if (fd >= 0)
            close(fd);
        return -1;
    }
    return fd;
}

/* Copy what fd has to out; 0 at its end. */
static int pump(int from, int to)
{
    char buf[4096];
    ssize_t n = read(from, buf, sizeof buf);
    if (n < 0 && errno == EINTR)
        return 1;
    if (n <= 0)
        return 0;
    for (ssize_t done = 0; done < n;) {
        ssize_t w = write(to, buf + done, (size_t)(n - done));
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return 0;
        done += w;
    }
    return 1;
}

int console_client_main(int argc, char **argv)
{
    const char *path = getenv(CONSOLE_SOCKET_ENV);
    if (!path || !*path)
        path = CONSOLE_SOCKET_DEFAULT;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--socket") == 0 && i + 1 < argc)
            path = argv[++i];
        else
            return usage();
    }
    int fd = connect_to(path);
    if (fd < 0)
        return 1;
    int in_open = 1;
    for (;;) {
        struct pollfd p[2] = {{fd, POLLIN, 0}, {STDIN_FILENO, in_open ? POLLIN : 0, 0}};
        if (poll(p, in_open ? 2 : 1, -1) < 0 && errno != EINTR)
            break;
        if (p[0].revents && !pump(fd, STDOUT_FILENO))
            break;   /* the console closed: after quit, or the PLC ended */
        if (in_open && p[1].revents && !pump(STDIN_FILENO, fd)) {
            static const char quit[] = "quit\n";
            in_open = 0;
            if (send(fd, quit, sizeof quit - 1, MSG_NOSIGNAL) < 0)
                break;
        }
    }
    close(fd);
    return 0;
}
