/* atomic_file.h -- replace a file's whole content so that a reader (or a restart after a kill)
 * finds the old or the new bytes, never a mix: a temporary created exclusively in the target's
 * own folder, fsync, rename over the target, fsync of the folder. Shared by the parameter file
 * (params/) and the RETAIN file (plc_runtime/); header-only and C-library/POSIX-only.
 *
 * Behaviour, documented in docs/hardening.md:
 * - the temporary is DIR/.NAME.tmp.PID.XXXXXX (PID of the saver, XXXXXX unique per attempt),
 *   opened O_CREAT | O_EXCL | O_CLOEXEC, so two threads or processes never share one;
 * - an existing target keeps its mode and (where permitted) its owner; a new file gets
 *   0644 less the umask;
 * - a symbolic link is written through: the file it names (followed to the end, 40 links at
 *   most) is replaced, in that file's folder, and the link stays a link;
 * - a target that exists and is not a regular file (FIFO, directory, device, socket) is refused
 *   with its kind, nothing written, nothing opened;
 * - before each save, the stale temporaries of that target (a killed save:
 *   .NAME.tmp.PID.XXXXXX, and the older naming NAME.tmp.PID) are removed: a saver holds an
 *   flock on its temporary from the create until after the rename, the kernel drops it when
 *   the saver dies; a temporary no one holds is stale when its PID has ended, or when it is
 *   older than ATOMIC_FILE_STALE_S (60 s: the PID was reused by another process). */
#ifndef COMMON_ATOMIC_FILE_H
#define COMMON_ATOMIC_FILE_H

#include <dirent.h>
#include <sys/file.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include "common/regular_file.h"

#define ATOMIC_FILE_PATH_MAX 4096
#define ATOMIC_FILE_LINKS_MAX 40 /* as the kernel's own limit on a path's symbolic links */
/* s: a temporary nobody holds locked and at least this old is stale even when its PID names
 * a live process (the PID was reused). A live saver holds its lock from a few microseconds
 * after the create until after the rename, so the age only covers that gap. */
#define ATOMIC_FILE_STALE_S 60

/* The file PATH finally names, its symbolic links followed: into out. 0, or -1 with errno. */
static inline int atomic_file_resolve(const char *path, char *out, size_t n)
{
    char link[ATOMIC_FILE_PATH_MAX], next[ATOMIC_FILE_PATH_MAX];
    struct stat st;
    if (snprintf(out, n, "%s", path) >= (int)n)
        return errno = ENAMETOOLONG, -1;
    for (int hops = 0; lstat(out, &st) == 0 && S_ISLNK(st.st_mode); hops++) {
        if (hops == ATOMIC_FILE_LINKS_MAX)
            return errno = ELOOP, -1;
        ssize_t len = readlink(out, link, sizeof link - 1);
        if (len < 0)
            return -1;
        link[len] = '\0';
        const char *slash = strrchr(out, '/');
        int w = link[0] == '/' || !slash
              ? snprintf(next, sizeof next, "%s", link)
              : snprintf(next, sizeof next, "%.*s/%s", (int)(slash - out), out, link);
        if (w >= (int)sizeof next || snprintf(out, n, "%s", next) >= (int)n)
            return errno = ENAMETOOLONG, -1;
    }
    return 0;
}

/* Folder and base name of path (no trailing slash handling needed: a target names a file). */
static inline void atomic_file_split(const char *path, char *dir, size_t n, const char **base)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, n, ".");
    else if (slash == path)
        snprintf(dir, n, "/");
    else
        snprintf(dir, n, "%.*s", (int)(slash - path), path);
    *base = slash ? slash + 1 : path;
}

/* A saver PID read from s (digits up to stop), 0 if s is not that. */
static inline long atomic_file_pid(const char *s, char stop, const char **end)
{
    long pid = 0;
    const char *p = s;
    while (*p >= '0' && *p <= '9' && pid < 100000000L)
        pid = pid * 10 + (*p++ - '0');
    *end = p;
    return p > s && *p == stop ? pid : 0;
}

static inline int atomic_file_dead(long pid)
{
    return pid > 0 && kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

/* Whether the temporary p (of saver pid) is stale: no one holds its lock (a live saver holds
 * it, flock, released by the kernel when the saver dies), and its saver has ended or the
 * file is older than ATOMIC_FILE_STALE_S (its PID now names another process). Where the
 * file system has no flock the PID alone decides, as before. 1 stale, 0 not (or not a
 * regular file: left alone). On 1 the caller unlinks it while *fd keeps the lock. */
static inline int atomic_file_stale(const char *p, long pid, int *fd)
{
    struct stat st;
    *fd = open(p, O_RDWR | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (*fd < 0) /* a read-only mode: an exclusive flock needs no write access locally */
        *fd = open(p, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (*fd < 0)
        return 0;
    if (fstat(*fd, &st) != 0 || !S_ISREG(st.st_mode))
        return 0;
    if (flock(*fd, LOCK_EX | LOCK_NB) != 0)
        return errno == EWOULDBLOCK ? 0 : atomic_file_dead(pid);
    return atomic_file_dead(pid) || time(NULL) - st.st_mtime > ATOMIC_FILE_STALE_S;
}

/* Removes the temporaries of base in dir left by savers no longer alive (best effort). */
static inline void atomic_file_clean(const char *dir, const char *base)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    size_t bl = strlen(base);
    if (!d)
        return;
    while ((e = readdir(d)) != NULL) {
        const char *n = e->d_name, *end;
        char p[ATOMIC_FILE_PATH_MAX];
        long pid = 0;
        int fd;
        if (n[0] == '.' && strncmp(n + 1, base, bl) == 0 && strncmp(n + 1 + bl, ".tmp.", 5) == 0) {
            pid = atomic_file_pid(n + bl + 6, '.', &end);
            if (pid && strlen(end + 1) != 6)
                pid = 0;
        } else if (strncmp(n, base, bl) == 0 && strncmp(n + bl, ".tmp.", 5) == 0) {
            pid = atomic_file_pid(n + bl + 5, '\0', &end); /* the naming before issue 10 */
        }
        if (!pid || snprintf(p, sizeof p, "%s/%s", dir, n) >= (int)sizeof p)
            continue;
        if (atomic_file_stale(p, pid, &fd))
            (void)unlink(p);
        if (fd >= 0)
            close(fd);
    }
    closedir(d);
}

/* The reason into why, cut to its size if need be (a path of 4 KiB still says what failed). */
static inline void atomic_file_say(char *why, size_t wn, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static inline void atomic_file_say(char *why, size_t wn, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, wn, fmt, ap);
    va_end(ap);
}

static inline int atomic_file_write_all(int fd, const void *buf, size_t len)
{
    const unsigned char *b = buf;
    while (len > 0) {
        ssize_t w = write(fd, b, len);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0) {
            if (w == 0)
                errno = EIO;
            return -1;
        }
        b += w;
        len -= (size_t)w;
    }
    return 0;
}

/* Replaces the content of path by buf[0..len). 0, or -1 with the reason in why (naming the
 * file and what failed: "cannot create", "cannot write", "cannot replace", "not a regular
 * file (a FIFO)"). On failure the target is untouched and no temporary is left. */
static inline int atomic_file_replace(const char *path, const void *buf, size_t len, char *why,
                               size_t wn)
{
    static unsigned counter;
    char target[ATOMIC_FILE_PATH_MAX], dir[ATOMIC_FILE_PATH_MAX], tmp[ATOMIC_FILE_PATH_MAX];
    const char *base;
    struct stat st;
    int fd = -1, exists, e;

    if (!path || !path[0]) {
        atomic_file_say(why, wn, "no file name given (an empty path)");
        return -1;
    }
    if (atomic_file_resolve(path, target, sizeof target) != 0) {
        atomic_file_say(why, wn, "cannot save %s: %s", path, strerror(errno));
        return -1;
    }
    exists = stat(target, &st) == 0;
    if (exists && !S_ISREG(st.st_mode)) {
        atomic_file_say(why, wn, "%s: not a regular file (%s): not saved", path,
                 regular_file_kind(st.st_mode));
        return -1;
    }
    atomic_file_split(target, dir, sizeof dir, &base);
    atomic_file_clean(dir, base);
    for (int attempt = 0; fd < 0 && attempt < 100; attempt++) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        unsigned long x = (unsigned long)ts.tv_nsec * 2654435761UL
                        ^ (unsigned long)__atomic_add_fetch(&counter, 1, __ATOMIC_RELAXED) * 40503UL;
        char sfx[7];
        for (int i = 0; i < 6; i++, x /= 36)
            sfx[i] = "0123456789abcdefghijklmnopqrstuvwxyz"[x % 36];
        sfx[6] = '\0';
        if (snprintf(tmp, sizeof tmp, "%s/.%s.tmp.%ld.%s", dir, base, (long)getpid(), sfx)
            >= (int)sizeof tmp) {
            atomic_file_say(why, wn, "cannot save %s: path too long", path);
            return -1;
        }
        /* 0600 until it has the target's mode; a new file gets 0644 less the umask. */
        fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, exists ? 0600 : 0644);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0) {
        atomic_file_say(why, wn, "cannot create %s: %s", tmp, strerror(errno));
        return -1;
    }
    /* Held until the temporary's name is gone: a cleaner (atomic_file_clean) never removes
     * a temporary that is locked. Best effort: without flock the PID rule alone applies. */
    (void)flock(fd, LOCK_EX);
    if (exists) {
        if (fchown(fd, st.st_uid, st.st_gid) != 0) { /* only root may give a file away */
        }
        if (fchmod(fd, st.st_mode & 07777) != 0) {
            e = errno;
            atomic_file_say(why, wn, "cannot set the mode of %s: %s", tmp, strerror(e));
            goto fail;
        }
    }
    if (atomic_file_write_all(fd, buf, len) != 0 || fsync(fd) != 0) {
        e = errno;
        atomic_file_say(why, wn, "cannot write %s: %s", tmp, strerror(e));
        goto fail;
    }
    if (rename(tmp, target) != 0) {
        e = errno;
        atomic_file_say(why, wn, "cannot replace %s: %s", path, strerror(e));
        goto fail;
    }
    close(fd); /* after the fsync the bytes are on disk: close has nothing left to report */
    int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) { /* the rename itself durable; a failure here loses nothing written */
        (void)fsync(dfd);
        close(dfd);
    }
    return 0;
fail:
    if (fd >= 0)
        close(fd);
    unlink(tmp);
    return -1;
}

#endif
