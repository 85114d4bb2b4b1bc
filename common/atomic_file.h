/* atomic_file.h -- replace a file's whole content so that a reader (or a restart after a kill)
 * finds the old or the new bytes, never a mix: a temporary created exclusively in the target's
 * own folder, fsync, rename over the target, fsync of the folder. Shared by the parameter file
 * (params/) and the RETAIN file (plc_runtime/); header-only and C-library/POSIX-only.
 *
 * Behaviour, documented in README.md (Hardening):
 * - the temporary is DIR/.NAME.tmp.PID.XXXXXX (PID of the saver, XXXXXX unique per attempt),
 *   opened O_CREAT | O_EXCL | O_CLOEXEC, so two threads or processes never share one;
 * - an existing target keeps its mode and (where permitted) its owner; a new file gets
 *   0644 less the umask;
 * - a symbolic link is written through: the file it names (followed to the end, 40 links at
 *   most) is replaced, in that file's folder, and the link stays a link;
 * - a target that exists and is not a regular file (FIFO, directory, device, socket) is refused
 *   with its kind, nothing written, nothing opened;
 * - before each save, temporaries of that target whose saver PID is no longer alive (a killed
 *   save: .NAME.tmp.PID.XXXXXX, and the older naming NAME.tmp.PID) are removed. */
#ifndef COMMON_ATOMIC_FILE_H
#define COMMON_ATOMIC_FILE_H

#include <dirent.h>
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

#define ATOMIC_FILE_PATH_MAX 4096
#define ATOMIC_FILE_LINKS_MAX 40 /* as the kernel's own limit on a path's symbolic links */

static inline const char *atomic_file_kind(mode_t m)
{
    return S_ISDIR(m) ? "a directory" : S_ISFIFO(m) ? "a FIFO" : S_ISCHR(m) ? "a character device"
         : S_ISBLK(m) ? "a block device" : S_ISSOCK(m) ? "a socket" : "not a regular file";
}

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
        long pid = 0;
        if (n[0] == '.' && strncmp(n + 1, base, bl) == 0 && strncmp(n + 1 + bl, ".tmp.", 5) == 0) {
            pid = atomic_file_pid(n + bl + 6, '.', &end);
            if (pid && strlen(end + 1) != 6)
                pid = 0;
        } else if (strncmp(n, base, bl) == 0 && strncmp(n + bl, ".tmp.", 5) == 0) {
            pid = atomic_file_pid(n + bl + 5, '\0', &end); /* the naming before issue 10 */
        }
        if (atomic_file_dead(pid)) {
            char p[ATOMIC_FILE_PATH_MAX];
            if (snprintf(p, sizeof p, "%s/%s", dir, n) < (int)sizeof p)
                (void)unlink(p);
        }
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

    if (atomic_file_resolve(path, target, sizeof target) != 0) {
        atomic_file_say(why, wn, "cannot save %s: %s", path, strerror(errno));
        return -1;
    }
    exists = stat(target, &st) == 0;
    if (exists && !S_ISREG(st.st_mode)) {
        atomic_file_say(why, wn, "%s: not a regular file (%s): not saved", path,
                 atomic_file_kind(st.st_mode));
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
    if (close(fd) != 0) {
        fd = -1;
        e = errno;
        atomic_file_say(why, wn, "cannot write %s: %s", tmp, strerror(e));
        goto fail;
    }
    fd = -1;
    if (rename(tmp, target) != 0) {
        e = errno;
        atomic_file_say(why, wn, "cannot replace %s: %s", path, strerror(e));
        goto fail;
    }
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
