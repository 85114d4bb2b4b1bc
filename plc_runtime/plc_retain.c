/* plc_retain.c -- the RETAIN file. Format (host byte order, checked): magic "PLCRETN1",
 * uint32 0x01020304, uint32 number of RETAIN variables, uint64 layout signature, uint64 payload
 * bytes, the payload (each RETAIN variable's bytes in handle order), uint64 FNV-1a checksum of
 * all before it. A file is applied whole or not at all; it is replaced by rename only. */
#include "plc_runtime/plc_retain.h"

#include "common/atomic_file.h"
#include "common/regular_file.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/file.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "plc_runtime/plc_log.h"
#include "plc_runtime/plc_runtime.h"

#define MAGIC "PLCRETN1"
#define BOM 0x01020304u
#define HEADER_BYTES (8 + 4 + 4 + 8 + 8)
#define COPY_ATTEMPTS 200          /* consistent-copy tries per producer, 50 us apart */

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const uint8_t *b = p;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 1099511628211ULL;
    return h;
}

uint64_t plc_retain_signature(const PlcPvTable *t)
{
    uint64_t h = 14695981039346656037ULL;
    for (int i = 0; i < t->count; i++) {
        const PlcPvVar *v = &t->var[i];
        if (!(v->flags & PLC_PV_RETAIN))
            continue;
        uint64_t ts = plc_type_signature(v->type);
        h = fnv(h, v->name, strlen(v->name) + 1);
        h = fnv(h, v->unit, strlen(v->unit) + 1);
        h = fnv(h, &ts, sizeof ts);
        h = fnv(h, &v->size, sizeof v->size);
    }
    return h;
}

static uint32_t retained(const PlcPvTable *t, uint64_t *bytes)
{
    uint32_t n = 0;
    *bytes = 0;
    for (int i = 0; i < t->count; i++)
        if (t->var[i].flags & PLC_PV_RETAIN) {
            n++;
            *bytes += t->var[i].size;
        }
    return n;
}

/* One consistent publication of every producer that owns a RETAIN variable, into img. */
static int consistent_copy(PlcRuntime *rt, PlcArena *img, PlcArena *scratch, char *err, size_t len)
{
    PlcPvTable *t = &rt->pv;
    int need[PLC_PRODUCERS] = {0};
    for (int i = 0; i < t->count; i++)
        if (t->var[i].flags & PLC_PV_RETAIN)
            need[t->var[i].owner] = 1;
    for (int p = 0; p < PLC_PRODUCERS; p++) {
        int ok = !need[p];
        for (int a = 0; !ok && a < COPY_ATTEMPTS; a++) {
            ok = plc_pv_copy_producer(t, p, img, scratch) == 0;
            if (!ok)
                nanosleep(&(struct timespec){0, 50000}, NULL);
        }
        if (!ok) {
            snprintf(err, len, "no consistent copy of the variables of %s%d: it publishes too often",
                     p == PLC_EXTERNAL ? "the non-cyclic producer " : "task class #", p + 1);
            return -1;
        }
    }
    return 0;
}

/* The file's bytes: header, payload from img, checksum. Caller frees. */
static uint8_t *encode(const PlcPvTable *t, const PlcArena *img, size_t *out_len)
{
    uint64_t payload;
    uint32_t n = retained(t, &payload), bom = BOM;
    uint64_t sig = plc_retain_signature(t);
    size_t len = HEADER_BYTES + payload + 8;
    uint8_t *buf = malloc(len), *p = buf;
    if (!buf)
        return NULL;
    memcpy(p, MAGIC, 8);
    memcpy(p + 8, &bom, 4);
    memcpy(p + 12, &n, 4);
    memcpy(p + 16, &sig, 8);
    memcpy(p + 24, &payload, 8);
    p += HEADER_BYTES;
    for (int i = 0; i < t->count; i++)
        if (t->var[i].flags & PLC_PV_RETAIN) {
            memcpy(p, img->b + t->var[i].offset, t->var[i].size);
            p += t->var[i].size;
        }
    uint64_t sum = fnv(14695981039346656037ULL, buf, HEADER_BYTES + payload);
    memcpy(p, &sum, 8);
    *out_len = len;
    return buf;
}

int plc_retain_save(PlcRuntime *rt, const char *path, char *err, size_t len)
{
    if (!rt || !path || !path[0]) {
        snprintf(err, len, "no retain file given");
        return -1;
    }
    if (!rt->started) {
        snprintf(err, len, "%s: not saved: the runtime has not started", path);
        return -1;
    }
    pthread_mutex_lock(&rt->retain.lock);
    int rc = consistent_copy(rt, &rt->retain.img, &rt->retain.scratch, err, len);
    size_t n = 0;
    uint8_t *buf = rc == 0 ? encode(&rt->pv, &rt->retain.img, &n) : NULL;
    if (rc == 0 && !buf) {
        snprintf(err, len, "%s: out of memory", path);
        rc = -1;
    }
    if (rc == 0)
        rc = atomic_file_replace(path, buf, n, err, len); /* common/atomic_file.h */
    if (rc == 0)
        rt->retain.saves++;
    free(buf);
    pthread_mutex_unlock(&rt->retain.lock);
    return rc;
}

#define FILE_MAX ((size_t)64 << 20)   /* bytes: far above any RETAIN layout */

/* The whole file in a buffer (caller frees); NULL with errno, or with *kind naming what
 * path is when it is no regular file (a FIFO would block the start for ever: not opened
 * for blocking reads, common/regular_file.h). */
static uint8_t *slurp(const char *path, size_t *len, const char **kind)
{
    int fd = regular_file_open(path, kind);
    if (fd < 0)
        return NULL;
    size_t cap = 4096, n = 0;
    uint8_t *buf = malloc(cap);
    while (buf) {
        if (n == cap) {
            uint8_t *b = cap >= FILE_MAX ? NULL : realloc(buf, cap * 2);
            if (!b) {
                free(buf);
                buf = NULL;
                errno = cap >= FILE_MAX ? EFBIG : ENOMEM;
                break;
            }
            buf = b;
            cap *= 2;
        }
        ssize_t r = read(fd, buf + n, cap - n);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0) {
            int e = errno;
            free(buf);
            buf = NULL;
            errno = e;
        }
        if (r <= 0)
            break;
        n += (size_t)r;
    }
    close(fd);
    *len = n;
    return buf;
}

/* 0 if buf is a complete retain file for these declarations, else -1 with err. */
static int validate(const PlcPvTable *t, const char *path, const uint8_t *buf, size_t n,
                    char *err, size_t len)
{
    uint64_t payload, want_payload, sig, sum;
    uint32_t bom, nvars, want_n = retained(t, &want_payload);
    if (n < HEADER_BYTES + 8 || memcmp(buf, MAGIC, 8) != 0) {
        snprintf(err, len, "%s is not a retain file", path);
        return -1;
    }
    memcpy(&bom, buf + 8, 4);
    memcpy(&nvars, buf + 12, 4);
    memcpy(&sig, buf + 16, 8);
    memcpy(&payload, buf + 24, 8);
    if (bom != BOM || payload != n - HEADER_BYTES - 8) {
        snprintf(err, len, "%s is truncated or from a host of another byte order", path);
        return -1;
    }
    memcpy(&sum, buf + n - 8, 8);
    if (sum != fnv(14695981039346656037ULL, buf, n - 8)) {
        snprintf(err, len, "%s is corrupt (checksum)", path);
        return -1;
    }
    if (sig != plc_retain_signature(t) || nvars != want_n || payload != want_payload) {
        snprintf(err, len, "%s was saved for another layout of the RETAIN variables (%lu "
                 "variables, %llu bytes, signature %016llx; declared now: %lu, %llu bytes, "
                 "%016llx)", path,
                 (unsigned long)nvars, (unsigned long long)payload, (unsigned long long)sig,
                 (unsigned long)want_n, (unsigned long long)want_payload,
                 (unsigned long long)plc_retain_signature(t));
        return -1;
    }
    return 0;
}

/* The file at path, read and validated whole into *buf (caller frees): 1, 0 no such file, or
 * a refusal (plc_retain.h) with err. */
static int read_valid(PlcRuntime *rt, const char *path, uint8_t **buf, char *err, size_t len)
{
    size_t n = 0;
    const char *kind = NULL;
    *buf = slurp(path, &n, &kind);
    if (!*buf && kind) {
        snprintf(err, len, "%s: not a regular file (%s)", path, kind);
        return PLC_RETAIN_NOT_REGULAR;
    }
    if (!*buf) {
        if (errno == ENOENT)
            return 0;
        snprintf(err, len, "%s: cannot read: %s", path, strerror(errno));
        return PLC_RETAIN_UNREADABLE;
    }
    if (validate(&rt->pv, path, *buf, n, err, len) != 0) {
        free(*buf);
        *buf = NULL;
        return PLC_RETAIN_REFUSED;
    }
    return 1;
}

int plc_retain_check(PlcRuntime *rt, const char *path, char *err, size_t len)
{
    uint8_t *buf;
    int rc = read_valid(rt, path, &buf, err, len);
    free(buf);
    return rc;
}

int plc_retain_restore(PlcRuntime *rt, const char *path, char *err, size_t len)
{
    uint8_t *buf;
    int rc = read_valid(rt, path, &buf, err, len);
    if (rc != 1)
        return rc;
    /* Valid as a whole: each value its declarer checks must pass (a restore is a load), or
     * nothing is applied. */
    PlcPvTable *t = &rt->pv;
    const uint8_t *p = buf + HEADER_BYTES;
    for (int i = 0; i < t->count; i++) {
        const PlcPvVar *v = &t->var[i];
        if (!(v->flags & PLC_PV_RETAIN))
            continue;
        if (v->restore_check) {
            char why[256] = "";
            void *value = malloc(v->size ? v->size : 1); /* aligned for the check */
            if (!value) {
                free(buf);
                snprintf(err, len, "%s: out of memory", path);
                return PLC_RETAIN_UNREADABLE;
            }
            memcpy(value, p, v->size);
            int bad = v->restore_check(value, why, sizeof why, v->restore_user) != 0;
            free(value);
            if (bad) {
                free(buf);
                snprintf(err, len, "%s: the saved %s is refused by its check: %s", path, v->name,
                         why[0] ? why : "no reason given");
                return PLC_RETAIN_VALUE_REFUSED;
            }
        }
        p += v->size;
    }
    /* Now apply, into the initial values and the producer's own image (its init may have
     * written the variable after declaring it). */
    p = buf + HEADER_BYTES;
    for (int i = 0; i < t->count; i++) {
        const PlcPvVar *v = &t->var[i];
        if (!(v->flags & PLC_PV_RETAIN))
            continue;
        PlcContext *owner = v->owner == PLC_EXTERNAL ? &rt->ext : &rt->ctx[v->owner];
        memcpy(t->initial.b + v->offset, p, v->size);
        memcpy(owner->image.b + v->offset, p, v->size);
        p += v->size;
    }
    free(buf);
    return 1;
}

int plc_retain_set_aside(const char *path, char *aside, size_t n, char *err, size_t len)
{
    char target[ATOMIC_FILE_PATH_MAX];
    if (atomic_file_resolve(path, target, sizeof target) != 0) {
        snprintf(err, len, "%s: %s", path, strerror(errno));
        return -1;
    }
    /* link, not rename: an aside name already there (an earlier refused file) is never
     * replaced; the next number is tried instead. */
    for (int k = 1; k <= PLC_RETAIN_ASIDE_MAX; k++) {
        int w = k == 1 ? snprintf(aside, n, "%s.refused", target)
                       : snprintf(aside, n, "%s.refused.%d", target, k);
        if (w < 0 || (size_t)w >= n) {
            snprintf(err, len, "%s: the name to keep it aside is too long", path);
            return -1;
        }
        if (link(target, aside) == 0) {
            if (unlink(target) != 0) {
                int e = errno;
                unlink(aside);
                snprintf(err, len, "%s: cannot move it aside: %s", path, strerror(e));
                return -1;
            }
            return 0;
        }
        if (errno != EEXIST) {
            snprintf(err, len, "%s: cannot keep it aside as %s: %s", path, aside, strerror(errno));
            return -1;
        }
    }
    snprintf(err, len, "%s: %d refused files are kept aside already (%s.refused...): remove "
             "some", path, PLC_RETAIN_ASIDE_MAX, target);
    return -1;
}

int plc_retain_lock(PlcRetain *r, char *err, size_t len)
{
    char target[ATOMIC_FILE_PATH_MAX], dir[ATOMIC_FILE_PATH_MAX], lock[2 * ATOMIC_FILE_PATH_MAX + 8];
    const char *base;
    if (r->lock_fd >= 0)
        return 0;
    if (atomic_file_resolve(r->path, target, sizeof target) != 0) {
        snprintf(err, len, "%s: %s", r->path, strerror(errno));
        return -1;
    }
    atomic_file_split(target, dir, sizeof dir, &base);
    if (snprintf(lock, sizeof lock, "%s/.%s.lock", dir, base) >= ATOMIC_FILE_PATH_MAX) {
        snprintf(err, len, "%s: the name of its lock file is too long", r->path);
        return -1;
    }
    int fd = open(lock, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
        snprintf(err, len, "%s: cannot create its lock %s: %s", r->path, lock, strerror(errno));
        return -1;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        int e = errno;
        close(fd);
        if (e == EWOULDBLOCK)
            snprintf(err, len, "%s is in use by another PLC (its lock %s is held): refused",
                     r->path, lock);
        else
            snprintf(err, len, "%s: cannot lock %s: %s", r->path, lock, strerror(e));
        return -1;
    }
    r->lock_fd = fd;
    return 0;
}

void plc_retain_unlock(PlcRetain *r)
{
    if (r->lock_fd >= 0)
        close(r->lock_fd); /* the kernel drops the flock; the lock file stays (see the header) */
    r->lock_fd = -1;
}

static void say(PlcRuntime *rt, int64_t now_ns, const char *what)
{
    if (!rt->log_file)
        return;
    plc_log_time(rt->log_file, now_ns);
    fprintf(rt->log_file, " RETAIN: %s\n", what);
    fflush(rt->log_file);
}

static int save_and_say(PlcRuntime *rt, int64_t now_ns)
{
    char err[PLC_RETAIN_PATH_MAX + 256];
    int rc = plc_retain_save(rt, rt->retain.path, err, sizeof err);
    if (rc != 0 && !rt->retain.failing)
        say(rt, now_ns, err); /* once per failing streak, not every period */
    else if (rc == 0 && rt->retain.failing)
        say(rt, now_ns, "saved again");
    rt->retain.failing = rc != 0;
    return rc;
}

void plc_retain_tick(PlcRuntime *rt, int64_t now_ns)
{
    if (!rt->retain.path[0] || now_ns < rt->retain.next_ns)
        return;
    rt->retain.next_ns = now_ns + rt->retain.period_ns;
    save_and_say(rt, now_ns);
}

int plc_retain_final(PlcRuntime *rt)
{
    if (!rt->retain.path[0] || !rt->started)
        return 0;
    return save_and_say(rt, rt->elapsed_ns);
}
