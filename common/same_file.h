/* same_file.h -- whether two paths name one file after their symbolic links, by device and
 * inode: how an output option is kept off an input in use and off another output before
 * anything is written. A path that names no file yet is identified by its folder (device and
 * inode) and its last name. Header-only, C library and POSIX only. */
#ifndef COMMON_SAME_FILE_H
#define COMMON_SAME_FILE_H

#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "common/atomic_file.h"

typedef struct SameFileId {
    int known;        /* 0: the path could not be resolved (compares equal to nothing) */
    int exists;       /* 1: dev/ino are the file's; 0: its folder's, with name */
    dev_t dev;
    ino_t ino;
    char name[256];   /* the last name, when the file does not exist yet */
} SameFileId;

static inline SameFileId same_file_id(const char *path)
{
    SameFileId id;
    char target[ATOMIC_FILE_PATH_MAX], dir[ATOMIC_FILE_PATH_MAX];
    const char *base;
    struct stat st;
    memset(&id, 0, sizeof id);
    if (!path || !path[0])
        return id;
    if (stat(path, &st) == 0) {
        id.known = id.exists = 1;
        id.dev = st.st_dev;
        id.ino = st.st_ino;
        return id;
    }
    /* Not there yet (or a dangling link): the file it will be, in the folder it will be in. */
    if (atomic_file_resolve(path, target, sizeof target) != 0)
        return id;
    atomic_file_split(target, dir, sizeof dir, &base);
    if (stat(dir, &st) != 0 || strlen(base) >= sizeof id.name || !base[0])
        return id;
    id.known = 1;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
    memcpy(id.name, base, strlen(base) + 1);
    return id;
}

static inline int same_file(const SameFileId *a, const SameFileId *b)
{
    return a->known && b->known && a->exists == b->exists && a->dev == b->dev &&
           a->ino == b->ino && (a->exists || strcmp(a->name, b->name) == 0);
}

#endif
