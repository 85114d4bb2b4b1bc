/* plc_types.c -- sizes, checks, names, equality and layout signatures of process-variable
 * type descriptors. Recursion is bounded by PLC_TYPE_DEPTH_MAX; everything here runs at
 * declaration time (init) or in non-cyclic clients. */
#include "plc_runtime/plc_types.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ELEMENTARY(kind_) {(kind_), NULL, 0, 0, 0, NULL, NULL, 0, NULL, 0}
const PlcType plc_type_bool = ELEMENTARY(PLC_T_BOOL), plc_type_sint = ELEMENTARY(PLC_T_SINT),
              plc_type_int = ELEMENTARY(PLC_T_INT), plc_type_dint = ELEMENTARY(PLC_T_DINT),
              plc_type_lint = ELEMENTARY(PLC_T_LINT), plc_type_usint = ELEMENTARY(PLC_T_USINT),
              plc_type_uint = ELEMENTARY(PLC_T_UINT), plc_type_udint = ELEMENTARY(PLC_T_UDINT),
              plc_type_ulint = ELEMENTARY(PLC_T_ULINT), plc_type_real = ELEMENTARY(PLC_T_REAL),
              plc_type_lreal = ELEMENTARY(PLC_T_LREAL);

/* Size and IEC name of the elementary kinds, indexed by PlcTypeKind (ENUM is a DINT). */
static const struct { size_t size; const char *name; } KIND[] = {
    [PLC_T_BOOL] = {1, "BOOL"},   [PLC_T_SINT] = {1, "SINT"},   [PLC_T_INT] = {2, "INT"},
    [PLC_T_DINT] = {4, "DINT"},   [PLC_T_LINT] = {8, "LINT"},   [PLC_T_USINT] = {1, "USINT"},
    [PLC_T_UINT] = {2, "UINT"},   [PLC_T_UDINT] = {4, "UDINT"}, [PLC_T_ULINT] = {8, "ULINT"},
    [PLC_T_REAL] = {4, "REAL"},   [PLC_T_LREAL] = {8, "LREAL"}, [PLC_T_ENUM] = {4, "ENUM"},
    [PLC_T_STRING] = {1, "STRING"}, [PLC_T_ARRAY] = {0, "ARRAY"}, [PLC_T_STRUCT] = {0, "STRUCT"},
};

static int valid_kind(const PlcType *t)
{
    return t && t->kind >= PLC_T_BOOL && t->kind <= PLC_T_STRUCT;
}

static size_t size_at(const PlcType *t, int depth)
{
    if (!valid_kind(t) || depth > PLC_TYPE_DEPTH_MAX)
        return 0;
    switch (t->kind) {
    case PLC_T_STRING:
        return t->count >= 1 && t->count <= PLC_STRING_MAX ? (size_t)t->count + 1 : 0;
    case PLC_T_ARRAY: {
        size_t e = size_at(t->elem, depth + 1);
        if (t->count == 0 || e == 0 || e > (size_t)UINT32_MAX / t->count)
            return 0;
        return e * t->count;
    }
    case PLC_T_STRUCT:
        return t->size;
    default:
        return KIND[t->kind].size;
    }
}

size_t plc_type_size(const PlcType *t) { return size_at(t, 0); }

static size_t align_at(const PlcType *t, int depth)
{
    if (!valid_kind(t) || depth > PLC_TYPE_DEPTH_MAX)
        return 1;
    if (t->kind == PLC_T_ARRAY)
        return align_at(t->elem, depth + 1);
    if (t->kind == PLC_T_STRUCT) {
        size_t a = 1;
        for (uint32_t i = 0; t->members && i < t->nmembers; i++) {
            size_t m = align_at(t->members[i].type, depth + 1);
            a = m > a ? m : a;
        }
        return a;
    }
    return t->kind == PLC_T_STRING ? 1 : KIND[t->kind].size;
}

size_t plc_type_align(const PlcType *t) { return align_at(t, 0); }

static int fail(char *why, size_t len, const char *msg, const char *name)
{
    if (why && len)
        snprintf(why, len, msg, name ? name : "?");
    return -1;
}

static int check_at(const PlcType *t, int depth, char *why, size_t len);

static int check_struct(const PlcType *t, int depth, char *why, size_t len)
{
    if (!t->members || t->nmembers == 0 || t->size == 0)
        return fail(why, len, "STRUCT %s has no members or size 0", t->name);
    for (uint32_t i = 0; i < t->nmembers; i++) {
        const PlcMember *m = &t->members[i];
        if (!m->name || !m->name[0])
            return fail(why, len, "STRUCT %s: a member has no name", t->name);
        for (uint32_t j = 0; j < i; j++)
            if (strcmp(t->members[j].name, m->name) == 0)
                return fail(why, len, "STRUCT member '%s' appears twice", m->name);
        if (check_at(m->type, depth + 1, why, len) != 0)
            return -1;
        size_t sz = size_at(m->type, depth + 1), al = align_at(m->type, depth + 1);
        if (m->offset % al != 0 || m->offset > t->size || sz > t->size - m->offset)
            return fail(why, len, "STRUCT member '%s' lies outside the struct or is misaligned",
                        m->name);
    }
    if (t->size % align_at(t, depth) != 0)
        return fail(why, len, "STRUCT %s: size is not a multiple of its alignment", t->name);
    return 0;
}

static int check_enum(const PlcType *t, char *why, size_t len)
{
    if (!t->values || t->nvalues == 0)
        return fail(why, len, "enumeration %s has no values", t->name);
    for (uint32_t i = 0; i < t->nvalues; i++) {
        if (!t->values[i].name || !t->values[i].name[0])
            return fail(why, len, "enumeration %s: a value has no name", t->name);
        for (uint32_t j = 0; j < i; j++)
            if (strcmp(t->values[j].name, t->values[i].name) == 0 ||
                t->values[j].value == t->values[i].value)
                return fail(why, len, "enumeration value '%s' repeats a name or a value",
                            t->values[i].name);
    }
    return 0;
}

static int check_at(const PlcType *t, int depth, char *why, size_t len)
{
    if (!valid_kind(t))
        return fail(why, len, "%s", t ? "unknown type kind" : "no type descriptor");
    if (depth > PLC_TYPE_DEPTH_MAX)
        return fail(why, len, "types nested deeper than %s levels", "8");
    switch (t->kind) {
    case PLC_T_STRING:
        return size_at(t, depth) ? 0 : fail(why, len, "STRING length must be 1..%s", "1024");
    case PLC_T_ARRAY:
        if (check_at(t->elem, depth + 1, why, len) != 0)
            return -1;
        return size_at(t, depth) ? 0 : fail(why, len, "ARRAY has %s elements or is too large",
                                            t->count ? "too many" : "no");
    case PLC_T_STRUCT:
        return check_struct(t, depth, why, len);
    case PLC_T_ENUM:
        return check_enum(t, why, len);
    default:
        return 0;
    }
}

int plc_type_check(const PlcType *t, char *why, size_t len) { return check_at(t, 0, why, len); }

static int streq(const char *a, const char *b)
{
    return strcmp(a ? a : "", b ? b : "") == 0;
}

static int equal_at(const PlcType *a, const PlcType *b, int depth)
{
    if (a == b)
        return 1;
    if (!a || !b || a->kind != b->kind || depth > PLC_TYPE_DEPTH_MAX ||
        size_at(a, depth) != size_at(b, depth))
        return 0;
    switch (a->kind) {
    case PLC_T_ARRAY:
        return a->count == b->count && a->lower == b->lower && equal_at(a->elem, b->elem, depth + 1);
    case PLC_T_STRING:
        return a->count == b->count;
    case PLC_T_STRUCT:
        if (a->nmembers != b->nmembers || !streq(a->name, b->name))
            return 0;
        for (uint32_t i = 0; i < a->nmembers; i++) {
            const PlcMember *x = &a->members[i], *y = &b->members[i];
            if (!streq(x->name, y->name) || x->offset != y->offset || !streq(x->unit, y->unit) ||
                !equal_at(x->type, y->type, depth + 1))
                return 0;
        }
        return 1;
    case PLC_T_ENUM:
        if (a->nvalues != b->nvalues || !streq(a->name, b->name))
            return 0;
        for (uint32_t i = 0; i < a->nvalues; i++)
            if (!streq(a->values[i].name, b->values[i].name) ||
                a->values[i].value != b->values[i].value)
                return 0;
        return 1;
    default:
        return 1;
    }
}

int plc_type_equal(const PlcType *a, const PlcType *b) { return equal_at(a, b, 0); }

const char *plc_type_name(const PlcType *t, char *buf, size_t len)
{
    if (!len)
        return buf;
    buf[0] = '\0';
    size_t used = 0;
    /* ARRAY[..] OF ARRAY[..] OF ...: iterate down the element chain (bounded). */
    for (int depth = 0; valid_kind(t) && depth <= PLC_TYPE_DEPTH_MAX; depth++) {
        int n;
        if (t->kind == PLC_T_ARRAY) {
            n = snprintf(buf + used, len - used, "ARRAY[%ld..%ld] OF ", (long)t->lower,
                         (long)t->lower + (long)t->count - 1);
        } else {
            if (t->kind == PLC_T_STRING)
                n = snprintf(buf + used, len - used, "STRING[%lu]", (unsigned long)t->count);
            else if ((t->kind == PLC_T_STRUCT || t->kind == PLC_T_ENUM) && t->name)
                n = snprintf(buf + used, len - used, "%s", t->name);
            else
                n = snprintf(buf + used, len - used, "%s", KIND[t->kind].name);
            (void)n;
            return buf;
        }
        if (n < 0 || (size_t)n >= len - used)
            return buf;
        used += (size_t)n;
        t = t->elem;
    }
    snprintf(buf + used, len - used, "?");
    return buf;
}

/* FNV-1a, 64 bit: a stable hash with no dependency. */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const uint8_t *b = p;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 1099511628211ULL;
    return h;
}

static uint64_t fnv_u64(uint64_t h, uint64_t v)
{
    uint8_t b[8];
    for (int i = 0; i < 8; i++)
        b[i] = (uint8_t)(v >> (8 * i)); /* byte order fixed: the same on every host */
    return fnv(h, b, 8);
}

static uint64_t fnv_str(uint64_t h, const char *s)
{
    s = s ? s : "";
    return fnv(h, s, strlen(s) + 1);
}

static uint64_t sig_at(uint64_t h, const PlcType *t, int depth)
{
    if (!valid_kind(t) || depth > PLC_TYPE_DEPTH_MAX)
        return fnv_u64(h, 0);
    h = fnv_u64(h, (uint64_t)t->kind);
    h = fnv_u64(h, (uint64_t)size_at(t, depth));
    switch (t->kind) {
    case PLC_T_ARRAY:
        h = fnv_u64(fnv_u64(h, t->count), (uint64_t)(int64_t)t->lower);
        return sig_at(h, t->elem, depth + 1);
    case PLC_T_STRUCT:
        h = fnv_str(h, t->name);
        for (uint32_t i = 0; i < t->nmembers; i++) {
            const PlcMember *m = &t->members[i];
            h = fnv_u64(fnv_str(fnv_str(h, m->name), m->unit), (uint64_t)m->offset);
            h = sig_at(h, m->type, depth + 1);
        }
        return h;
    case PLC_T_ENUM:
        h = fnv_str(h, t->name);
        for (uint32_t i = 0; i < t->nvalues; i++)
            h = fnv_u64(fnv_str(h, t->values[i].name), (uint64_t)(int64_t)t->values[i].value);
        return h;
    default:
        return h;
    }
}

uint64_t plc_type_signature(const PlcType *t) { return sig_at(14695981039346656037ULL, t, 0); }

/* One step of a path: ".name" / "name" into a STRUCT, "[i]" into an ARRAY. */
static int locate_step(const PlcType **t, const char **p, size_t *offset)
{
    const char *s = *p;
    if (*s == '[') {
        if ((*t)->kind != PLC_T_ARRAY)
            return -1;
        char *end;
        long i = strtol(s + 1, &end, 10);
        if (end == s + 1 || *end != ']' || i < (*t)->lower ||
            i - (*t)->lower >= (long)(*t)->count)
            return -1;
        *offset += (size_t)(i - (*t)->lower) * size_at((*t)->elem, 0);
        *t = (*t)->elem;
        *p = end + 1;
        return 0;
    }
    if (*s == '.')
        s++;
    size_t n = strcspn(s, ".[");
    if ((*t)->kind != PLC_T_STRUCT || n == 0)
        return -1;
    for (uint32_t i = 0; i < (*t)->nmembers; i++) {
        const PlcMember *m = &(*t)->members[i];
        if (strlen(m->name) == n && strncmp(m->name, s, n) == 0) {
            *offset += m->offset;
            *t = m->type;
            *p = s + n;
            return 0;
        }
    }
    return -1;
}

int plc_type_locate(const PlcType *t, const char *path, size_t *offset, const PlcType **sub)
{
    if (!t || !path || !offset || !sub)
        return -1;
    size_t off = 0;
    for (int depth = 0; *path; depth++)
        if (depth > PLC_TYPE_DEPTH_MAX || locate_step(&t, &path, &off) != 0)
            return -1;
    *offset = off;
    *sub = t;
    return 0;
}

const char *plc_enum_name(const PlcType *t, int32_t value)
{
    if (!t || t->kind != PLC_T_ENUM)
        return NULL;
    for (uint32_t i = 0; i < t->nvalues; i++)
        if (t->values[i].value == value)
            return t->values[i].name;
    return NULL;
}
