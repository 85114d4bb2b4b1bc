/* regular_file.h -- open a file for reading only if it is a regular file: a FIFO given as a
 * file would block its reader for ever (no writer), a directory or a device is no such file.
 * Shared by the readers of the parameter file, the drive table (common/ini_lines.h) and the
 * RETAIN file (plc_runtime/plc_retain.c); header-only, C library and POSIX only. */
#ifndef COMMON_REGULAR_FILE_H
#define COMMON_REGULAR_FILE_H

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

/* What a file of mode m is, for "not a regular file (a FIFO)". */
static inline const char *regular_file_kind(mode_t m)
{
    return S_ISDIR(m) ? "a directory" : S_ISFIFO(m) ? "a FIFO" : S_ISCHR(m) ? "a character device"
         : S_ISBLK(m) ? "a block device" : S_ISSOCK(m) ? "a socket" : "not a regular file";
}

/* A read-only descriptor of path (symbolic links followed), reads blocking as usual. The open
 * itself does not block (O_NONBLOCK: a FIFO without a writer), the check is on the file
 * opened (fstat, no race with a rename of the name), then O_NONBLOCK is cleared.
 * -1 with errno when the open fails (*kind NULL), or -1 with *kind naming what path is
 * (regular_file_kind) when it is not a regular file. */
static inline int regular_file_open(const char *path, const char **kind)
{
    struct stat st;
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC), e;
    *kind = NULL;
    if (fd < 0)
        return -1;
    if (fstat(fd, &st) != 0) {
        e = errno;
        close(fd);
        errno = e;
        return -1;
    }
    if (!S_ISREG(st.st_mode)) {
        *kind = regular_file_kind(st.st_mode);
        close(fd);
        errno = EINVAL;
        return -1;
    }
    if (fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK) != 0) {
        e = errno;
        close(fd);
        errno = e;
        return -1;
    }
    return fd;
}

#endif
