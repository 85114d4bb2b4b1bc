/* plc_image.c -- process variables in a byte arena and their consistent hand-over between task
 * classes. Single writer per producer buffer, so a preempted writer never blocks a reader: the
 * reader always finds one complete buffer. Retries are bounded (cyclic code has no unbounded
 * loop); nothing here allocates. */
#include "plc_runtime/plc_image.h"

#include <stdio.h>
#include <string.h>

/* A STRING[n] variable's initial value is a C string, shorter than n + 1 bytes as a rule:
 * read it only up to its NUL (at most n characters), the rest of the variable stays zero. */
static void copy_string(unsigned char *dst, const char *src, uint32_t n)
{
    uint32_t k = 0;
    while (k < n && src[k] != '\0') {
        dst[k] = (unsigned char)src[k];
        k++;
    }
    dst[k] = '\0';
}

int plc_pv_table_declare(PlcPvTable *t, const char *name, const PlcType *type, const char *unit,
                         unsigned flags, int owner, const void *initial)
{
    if (!name || !name[0] || strlen(name) >= PLC_PV_NAME_MAX || owner < 0 ||
        owner >= PLC_PRODUCERS || (unit && strlen(unit) >= PLC_PV_UNIT_MAX) ||
        (flags & ~(unsigned)PLC_PV_RETAIN))
        return PLC_ERR_ARG;
    if (plc_type_check(type, NULL, 0) != 0)
        return PLC_ERR_TYPE;
    if (plc_pv_table_find(t, name) >= 0)
        return PLC_ERR_DUPLICATE;
    size_t size = plc_type_size(type);
    uint32_t off = (t->used + PLC_IMAGE_ALIGN - 1) / PLC_IMAGE_ALIGN * PLC_IMAGE_ALIGN;
    if (t->count >= PLC_PV_MAX || size > PLC_IMAGE_BYTES - off || off > PLC_IMAGE_BYTES)
        return PLC_ERR_FULL;
    int id = t->count++;
    PlcPvVar *v = &t->var[id];
    snprintf(v->name, sizeof v->name, "%s", name);
    snprintf(v->unit, sizeof v->unit, "%s", unit ? unit : "");
    v->type = type;
    v->offset = off;
    v->size = (uint32_t)size;
    v->owner = owner;
    v->flags = flags;
    t->used = off + (uint32_t)size;
    if (initial && type->kind == PLC_T_STRING)
        copy_string(t->initial.b + off, initial, type->count);
    else if (initial)
        memcpy(t->initial.b + off, initial, size);
    return id;
}

int plc_pv_table_find(const PlcPvTable *t, const char *name)
{
    if (!name)
        return PLC_ERR_ARG;
    for (int i = 0; i < t->count; i++)
        if (strcmp(t->var[i].name, name) == 0)
            return i;
    return PLC_ERR_NOT_FOUND;
}

const PlcPvVar *plc_pv_table_var(const PlcPvTable *t, int pv)
{
    return t && pv >= 0 && pv < t->count ? &t->var[pv] : NULL;
}

void plc_pv_table_seal(PlcPvTable *t)
{
    for (int p = 0; p < PLC_PRODUCERS; p++)
        t->producer[p].nvars = t->producer[p].nranges = 0;
    for (int i = 0; i < t->count; i++) {
        const PlcPvVar *v = &t->var[i];
        PlcProducer *pr = &t->producer[v->owner];
        PlcRange *last = pr->nranges ? &pr->range[pr->nranges - 1] : NULL;
        /* Offsets grow with the handle: a variable that starts (padding aside) where the
         * producer's last range ends extends it, so a block of declarations is one memcpy. */
        uint32_t end = last ? last->offset + last->size : 0;
        if (last && v->offset - end < PLC_IMAGE_ALIGN && t->var[i - 1].owner == v->owner)
            last->size = v->offset + v->size - last->offset;
        else
            pr->range[pr->nranges++] = (PlcRange){v->offset, v->size};
        pr->nvars++;
        memcpy(pr->buf[0].b + v->offset, t->initial.b + v->offset, v->size);
        memcpy(pr->buf[1].b + v->offset, t->initial.b + v->offset, v->size);
    }
    /* Whole words: every variable starts on a word boundary, so the bytes between a range's
     * end and the next boundary are padding that no variable owns. */
    for (int p = 0; p < PLC_PRODUCERS; p++)
        for (int k = 0; k < t->producer[p].nranges; k++) {
            PlcRange *r = &t->producer[p].range[k];
            r->size = (r->size + PLC_IMAGE_ALIGN - 1) / PLC_IMAGE_ALIGN * PLC_IMAGE_ALIGN;
        }
}

/* The shared buffers are written and read word by word with relaxed atomic accesses: a
 * reader may copy a buffer while its writer overwrites it (the generation check then throws
 * the copy away), and in C11 that overlap is only defined for atomic objects. On x86 and ARM
 * a relaxed word access is a plain load or store, so this costs what a copy loop costs. */
static void publish_words(uint8_t *shared, const uint8_t *own, uint32_t size)
{
    uint64_t *dst = (uint64_t *)(void *)shared;
    for (uint32_t i = 0; i < size / 8; i++) {
        uint64_t w;
        memcpy(&w, own + 8 * i, 8);
        __atomic_store_n(&dst[i], w, __ATOMIC_RELAXED);
    }
}

static void copy_words(uint8_t *own, const uint8_t *shared, uint32_t size)
{
    const uint64_t *src = (const uint64_t *)(const void *)shared;
    for (uint32_t i = 0; i < size / 8; i++) {
        uint64_t w = __atomic_load_n(&src[i], __ATOMIC_RELAXED);
        memcpy(own + 8 * i, &w, 8);
    }
}

void plc_pv_publish(PlcPvTable *t, int p, const PlcArena *image)
{
    PlcProducer *pr = &t->producer[p];
    if (pr->nvars == 0)
        return;
    uint64_t g = __atomic_load_n(&pr->gen, __ATOMIC_RELAXED);
    /* The buffer written now is the one a reader may still copy from since the previous
     * publish: keep these stores after that gen store (free on x86, a barrier elsewhere),
     * so a reader that overlaps them always sees gen moved and retries. */
    __atomic_thread_fence(__ATOMIC_RELEASE);
    uint8_t *dst = pr->buf[(g + 1) & 1].b;
    for (int k = 0; k < pr->nranges; k++)
        publish_words(dst + pr->range[k].offset, image->b + pr->range[k].offset,
                      pr->range[k].size);
    __atomic_store_n(&pr->gen, g + 1, __ATOMIC_RELEASE);
}

/* Copy into scratch and take it only when no publish overtook the copy: when the retries
 * run out the class keeps its previous copy (stale but consistent, and counted). */
int plc_pv_copy_producer(PlcPvTable *t, int p, PlcArena *image, PlcArena *scratch)
{
    PlcProducer *pr = &t->producer[p];
    for (int attempt = 0; attempt < PLC_COPY_RETRIES; attempt++) {
        uint64_t g1 = __atomic_load_n(&pr->gen, __ATOMIC_ACQUIRE);
        const uint8_t *src = pr->buf[g1 & 1].b;
        for (int k = 0; k < pr->nranges; k++)
            copy_words(scratch->b + pr->range[k].offset, src + pr->range[k].offset,
                       pr->range[k].size);
        __atomic_thread_fence(__ATOMIC_ACQUIRE);
        if (__atomic_load_n(&pr->gen, __ATOMIC_RELAXED) == g1) {
            for (int k = 0; k < pr->nranges; k++)
                memcpy(image->b + pr->range[k].offset, scratch->b + pr->range[k].offset,
                       pr->range[k].size);
            return 0;
        }
    }
    return -1;
}

void plc_pv_latch(PlcPvTable *t, int self, PlcArena *image, PlcArena *scratch)
{
    for (int p = 0; p < PLC_PRODUCERS; p++) {
        if (p == self || t->producer[p].nvars == 0)
            continue;
        if (plc_pv_copy_producer(t, p, image, scratch) != 0)
            __atomic_add_fetch(&t->stale_copies, 1, __ATOMIC_RELAXED);
    }
}

void plc_pv_force_publish(PlcPvTable *t, const PlcForceSet *s)
{
    uint64_t g = __atomic_load_n(&t->force_gen, __ATOMIC_RELAXED);
    __atomic_thread_fence(__ATOMIC_RELEASE); /* as in plc_pv_publish */
    publish_words((uint8_t *)&t->force[(g + 1) & 1], (const uint8_t *)s, sizeof *s);
    __atomic_store_n(&t->force_gen, g + 1, __ATOMIC_RELEASE);
}

/* A new state is copied whole (4.6 kB) once per change of the forces, not per cycle. */
static void force_sync(PlcPvTable *t, PlcForceSet *local, PlcArena *scratch)
{
    PlcForceSet *tmp = (PlcForceSet *)(void *)scratch->b;
    for (int attempt = 0; attempt < PLC_COPY_RETRIES; attempt++) {
        uint64_t g1 = __atomic_load_n(&t->force_gen, __ATOMIC_ACQUIRE);
        if (g1 == local->gen)
            return;
        copy_words(scratch->b, (const uint8_t *)&t->force[g1 & 1], sizeof *tmp);
        __atomic_thread_fence(__ATOMIC_ACQUIRE);
        if (__atomic_load_n(&t->force_gen, __ATOMIC_RELAXED) == g1) {
            memcpy(local, tmp, sizeof *local);
            local->gen = g1;
            return;
        }
    }
    __atomic_add_fetch(&t->stale_copies, 1, __ATOMIC_RELAXED);
}

void plc_pv_force_apply(PlcPvTable *t, PlcForceSet *local, int self, PlcArena *image,
                        PlcArena *scratch)
{
    if (__atomic_load_n(&t->force_gen, __ATOMIC_ACQUIRE) != local->gen)
        force_sync(t, local, scratch);
    /* The state was checked when written (plc_force.c): n, at and size stay in bounds. */
    for (uint32_t i = 0; i < local->n && i < PLC_FORCE_MAX; i++)
        if (local->owner[i] != self)
            memcpy(image->b + local->offset[i], local->value + local->at[i], local->size[i]);
}

uint64_t plc_pv_generation(const PlcPvTable *t, int p)
{
    return __atomic_load_n(&t->producer[p].gen, __ATOMIC_ACQUIRE);
}

/* Word by word like copy_words, the partial words at either end cut to the part. */
void plc_pv_copy_part(const PlcPvTable *t, int p, uint64_t gen, uint32_t off, uint32_t size,
                      void *out)
{
    const uint64_t *src = (const uint64_t *)(const void *)t->producer[p].buf[gen & 1].b;
    uint8_t *dst = out;
    uint32_t done = 0;
    for (uint32_t k = off / 8; done < size; k++) {
        uint64_t w = __atomic_load_n(&src[k], __ATOMIC_RELAXED);
        uint32_t lo = done == 0 ? off % 8 : 0;
        uint32_t n = 8 - lo < size - done ? 8 - lo : size - done;
        memcpy(dst + done, (const uint8_t *)&w + lo, n);
        done += n;
    }
}

int plc_pv_unchanged(const PlcPvTable *t, int p, uint64_t gen)
{
    __atomic_thread_fence(__ATOMIC_ACQUIRE); /* the copies before the look at gen */
    return __atomic_load_n(&t->producer[p].gen, __ATOMIC_RELAXED) == gen;
}

int plc_pv_fill_info(const PlcPvTable *t, int pv, PlcPvInfo *out)
{
    const PlcPvVar *v = plc_pv_table_var(t, pv);
    if (!out)
        return PLC_ERR_ARG;
    if (!v)
        return PLC_ERR_HANDLE;
    out->name = v->name;
    out->type = v->type;
    plc_type_name(v->type, out->type_name, sizeof out->type_name);
    out->size = v->size;
    out->owner_class = v->owner == PLC_EXTERNAL   ? PLC_OWNER_EXTERNAL
                       : v->owner == PLC_IODRIVER ? PLC_OWNER_IODRIVER
                                                  : v->owner + 1;
    out->unit = v->unit;
    out->flags = v->flags;
    return PLC_OK;
}

