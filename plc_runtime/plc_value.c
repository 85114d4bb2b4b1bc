/* plc_value.c -- a process variable's value from text, its range check and its text form
 * (plc_value.h). Recursion over ARRAY and STRUCT is bounded by PLC_TYPE_DEPTH_MAX, the text
 * by its buffer. */
#include "plc_runtime/plc_value.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "plc_runtime/plc_api.h"

static int say(char *why, size_t len, int rc, const char *fmt, ...) PLC_PRINTF(4, 5);
static int say(char *why, size_t len, int rc, const char *fmt, ...)
{
    if (why && len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(why, len, fmt, ap);
        va_end(ap);
    }
    return rc;
}

/* Range of the integer kinds (ENUM: its DINT storage). */
static int int_range(PlcTypeKind k, long long *lo, unsigned long long *hi)
{
    switch (k) {
    case PLC_T_SINT: *lo = INT8_MIN; *hi = INT8_MAX; return 1;
    case PLC_T_INT: *lo = INT16_MIN; *hi = INT16_MAX; return 1;
    case PLC_T_DINT: case PLC_T_ENUM: *lo = INT32_MIN; *hi = INT32_MAX; return 1;
    case PLC_T_LINT: *lo = INT64_MIN; *hi = INT64_MAX; return 1;
    case PLC_T_USINT: *lo = 0; *hi = UINT8_MAX; return 1;
    case PLC_T_UINT: *lo = 0; *hi = UINT16_MAX; return 1;
    case PLC_T_UDINT: *lo = 0; *hi = UINT32_MAX; return 1;
    case PLC_T_ULINT: *lo = 0; *hi = UINT64_MAX; return 1;
    default: return 0;
    }
}

/* An integer in decimal (with sign) or IEC based (16#FF, 8#17, 2#101, no sign) into a sign
 * and magnitude. 0, -1 malformed, -2 beyond 64 bits. */
static int parse_integer(const char *s, int *neg, unsigned long long *mag)
{
    int base = 10;
    *neg = 0;
    if ((s[0] == '2' || s[0] == '8') && s[1] == '#') {
        base = s[0] - '0';
        s += 2;
    } else if (s[0] == '1' && s[1] == '6' && s[2] == '#') {
        base = 16;
        s += 3;
    } else if (*s == '-' || *s == '+') {
        *neg = *s == '-';
        s++;
    }
    if (!isalnum((unsigned char)*s))
        return -1; /* strtoull would take blanks and a second sign */
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, base);
    if (end == s || *end != '\0')
        return -1;
    if (errno == ERANGE)
        return -2;
    *mag = v;
    return 0;
}

static void store_int(PlcTypeKind k, long long sv, unsigned long long uv, void *out)
{
    switch (k) {
    case PLC_T_SINT: { int8_t x = (int8_t)sv; memcpy(out, &x, 1); break; }
    case PLC_T_INT: { int16_t x = (int16_t)sv; memcpy(out, &x, 2); break; }
    case PLC_T_DINT: case PLC_T_ENUM: { int32_t x = (int32_t)sv; memcpy(out, &x, 4); break; }
    case PLC_T_LINT: { int64_t x = (int64_t)sv; memcpy(out, &x, 8); break; }
    case PLC_T_USINT: { uint8_t x = (uint8_t)uv; memcpy(out, &x, 1); break; }
    case PLC_T_UINT: { uint16_t x = (uint16_t)uv; memcpy(out, &x, 2); break; }
    case PLC_T_UDINT: { uint32_t x = (uint32_t)uv; memcpy(out, &x, 4); break; }
    default: { uint64_t x = (uint64_t)uv; memcpy(out, &x, 8); break; }
    }
}

static int parse_int_kind(const PlcType *t, const char *text, void *out, char *why, size_t len)
{
    char tn[PLC_TYPE_NAME_MAX];
    long long lo;
    unsigned long long hi, mag;
    int neg;
    int_range(t->kind, &lo, &hi);
    plc_type_name(t, tn, sizeof tn);
    int rc = parse_integer(text, &neg, &mag);
    if (rc == -1)
        return say(why, len, PLC_ERR_ARG, "'%s' is not an integer (decimal, or 16#, 8#, 2#)", text);
    /* The magnitude a negative value may have: -lo (as unsigned, also for INT64_MIN). */
    unsigned long long neg_max = lo < 0 ? (unsigned long long)(-(lo + 1)) + 1 : 0;
    if (rc == -2 || (!neg && mag > hi) || (neg && mag > neg_max))
        return say(why, len, PLC_ERR_RANGE, "%s is out of the range of %s (%lld..%llu)", text, tn,
                   lo, hi);
    long long sv = neg ? (mag == neg_max ? lo : -(long long)mag) : (long long)mag;
    store_int(t->kind, sv, mag, out);
    return PLC_OK;
}

static int parse_real(const PlcType *t, const char *text, void *out, char *why, size_t len)
{
    char *end;
    double v = strtod(text, &end);
    if (end == text || *end != '\0')
        return say(why, len, PLC_ERR_ARG, "'%s' is not a number", text);
    int single = t->kind == PLC_T_REAL;
    if (!isfinite(v) || (single && fabs(v) > FLT_MAX))
        return say(why, len, PLC_ERR_RANGE, "%s is not a finite %s", text, single ? "REAL" : "LREAL");
    if (single) {
        float f = (float)v;
        memcpy(out, &f, 4);
    } else {
        memcpy(out, &v, 8);
    }
    return PLC_OK;
}

static int parse_enum(const PlcType *t, const char *text, void *out, char *why, size_t len)
{
    for (uint32_t i = 0; i < t->nvalues; i++)
        if (strcmp(t->values[i].name, text) == 0) {
            memcpy(out, &t->values[i].value, 4);
            return PLC_OK;
        }
    int32_t v;
    int rc = parse_int_kind(&plc_type_dint, text, &v, why, len);
    if (rc == PLC_ERR_ARG)
        return say(why, len, PLC_ERR_ARG, "'%s' is no value of the enumeration %s", text,
                   t->name ? t->name : "");
    if (rc != PLC_OK || !plc_enum_name(t, v))
        return say(why, len, PLC_ERR_RANGE, "%s is out of the range of the enumeration %s (it "
                   "names %u values)", text, t->name ? t->name : "", (unsigned)t->nvalues);
    memcpy(out, &v, 4);
    return PLC_OK;
}

int plc_value_parse(const PlcType *t, const char *text, void *out, char *why, size_t len)
{
    if (!t || !text || !out || plc_type_check(t, NULL, 0) != 0)
        return say(why, len, PLC_ERR_ARG, "no value or no valid type");
    long long lo;
    unsigned long long hi;
    switch (t->kind) {
    case PLC_T_BOOL: {
        uint8_t b;
        if (strcasecmp(text, "TRUE") == 0 || strcmp(text, "1") == 0)
            b = 1;
        else if (strcasecmp(text, "FALSE") == 0 || strcmp(text, "0") == 0)
            b = 0;
        else
            return say(why, len, PLC_ERR_ARG, "'%s' is not a BOOL (TRUE, FALSE, 1 or 0)", text);
        memcpy(out, &b, 1);
        return PLC_OK;
    }
    case PLC_T_REAL:
    case PLC_T_LREAL:
        return parse_real(t, text, out, why, len);
    case PLC_T_ENUM:
        return parse_enum(t, text, out, why, len);
    case PLC_T_STRING: {
        size_t n = strlen(text);
        if (n > t->count)
            return say(why, len, PLC_ERR_RANGE, "text of %zu characters is longer than STRING[%u]",
                       n, (unsigned)t->count);
        memset(out, 0, (size_t)t->count + 1);
        memcpy(out, text, n);
        return PLC_OK;
    }
    case PLC_T_ARRAY:
    case PLC_T_STRUCT: {
        char tn[PLC_TYPE_NAME_MAX];
        return say(why, len, PLC_ERR_TYPE, "%s has no text form: give a member or an element",
                   plc_type_name(t, tn, sizeof tn));
    }
    default:
        if (!int_range(t->kind, &lo, &hi))
            return say(why, len, PLC_ERR_ARG, "unknown type kind");
        return parse_int_kind(t, text, out, why, len);
    }
}

/* --- the check --------------------------------------------------------------------------- */

static int check_at(const PlcType *t, const uint8_t *v, int depth, char *at, size_t atlen,
                    char *why, size_t len)
{
    size_t used = strlen(at);
    if (depth > PLC_TYPE_DEPTH_MAX)
        return say(why, len, PLC_ERR_RANGE, "types nested too deep");
    switch (t->kind) {
    case PLC_T_BOOL:
        return v[0] <= 1 ? PLC_OK
                         : say(why, len, PLC_ERR_RANGE, "BOOL%s%s is %u, not 0 or 1", used ? " " : "",
                               at, (unsigned)v[0]);
    case PLC_T_REAL: {
        float f;
        memcpy(&f, v, 4);
        return isfinite(f) ? PLC_OK
                           : say(why, len, PLC_ERR_RANGE, "REAL%s%s is not finite", used ? " " : "", at);
    }
    case PLC_T_LREAL: {
        double d;
        memcpy(&d, v, 8);
        return isfinite(d) ? PLC_OK
                           : say(why, len, PLC_ERR_RANGE, "LREAL%s%s is not finite", used ? " " : "", at);
    }
    case PLC_T_ENUM: {
        int32_t e;
        memcpy(&e, v, 4);
        return plc_enum_name(t, e) ? PLC_OK
               : say(why, len, PLC_ERR_RANGE, "%s%s%s is %ld, not a value of the enumeration",
                     t->name ? t->name : "ENUM", used ? " " : "", at, (long)e);
    }
    case PLC_T_STRING:
        return memchr(v, '\0', (size_t)t->count + 1) ? PLC_OK
               : say(why, len, PLC_ERR_RANGE, "STRING[%u]%s%s has no end within its %u bytes",
                     (unsigned)t->count, used ? " " : "", at, (unsigned)t->count + 1);
    case PLC_T_ARRAY: {
        size_t es = plc_type_size(t->elem);
        for (uint32_t i = 0; i < t->count; i++) {
            snprintf(at + used, atlen - used, "[%ld]", (long)t->lower + (long)i);
            int rc = check_at(t->elem, v + i * es, depth + 1, at, atlen, why, len);
            if (rc != PLC_OK)
                return rc;
        }
        at[used] = '\0';
        return PLC_OK;
    }
    case PLC_T_STRUCT:
        for (uint32_t i = 0; i < t->nmembers; i++) {
            const PlcMember *m = &t->members[i];
            snprintf(at + used, atlen - used, ".%s", m->name);
            int rc = check_at(m->type, v + m->offset, depth + 1, at, atlen, why, len);
            if (rc != PLC_OK)
                return rc;
        }
        at[used] = '\0';
        return PLC_OK;
    default:
        return PLC_OK; /* every bit pattern of an integer is one of its values */
    }
}

int plc_value_check(const PlcType *t, const void *value, char *why, size_t len)
{
    char at[PLC_VALUE_TEXT_MAX] = "";
    if (!t || !value || plc_type_check(t, NULL, 0) != 0)
        return say(why, len, PLC_ERR_ARG, "no value or no valid type");
    return check_at(t, value, 0, at, sizeof at, why, len);
}

/* --- the text form ------------------------------------------------------------------------ */

typedef struct Text { char *buf; size_t len, used; int full; } Text;

static void put(Text *w, const char *fmt, ...) PLC_PRINTF(2, 3);
static void put(Text *w, const char *fmt, ...)
{
    if (w->full)
        return;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(w->buf + w->used, w->len - w->used, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= w->len - w->used) {
        w->full = 1;
        if (w->len >= 4)
            memcpy(w->buf + w->len - 4, "...", 4);
        return;
    }
    w->used += (size_t)n;
}

/* The shortest %g that reads back as the same number. */
static void put_real(Text *w, double v, int max_digits, int single)
{
    char s[40];
    for (int d = 1; d <= max_digits; d++) {
        snprintf(s, sizeof s, "%.*g", d, v);
        double back = strtod(s, NULL);
        if (single ? (float)back == (float)v : back == v)
            break;
    }
    put(w, "%s", s);
}

static void format_at(Text *w, const PlcType *t, const uint8_t *v, int depth)
{
    if (depth > PLC_TYPE_DEPTH_MAX || w->full)
        return;
    switch (t->kind) {
    case PLC_T_BOOL: put(w, "%s", v[0] ? "TRUE" : "FALSE"); return;
    case PLC_T_SINT: { int8_t x; memcpy(&x, v, 1); put(w, "%d", x); return; }
    case PLC_T_INT: { int16_t x; memcpy(&x, v, 2); put(w, "%d", x); return; }
    case PLC_T_DINT: { int32_t x; memcpy(&x, v, 4); put(w, "%ld", (long)x); return; }
    case PLC_T_LINT: { int64_t x; memcpy(&x, v, 8); put(w, "%lld", (long long)x); return; }
    case PLC_T_USINT: put(w, "%u", (unsigned)v[0]); return;
    case PLC_T_UINT: { uint16_t x; memcpy(&x, v, 2); put(w, "%u", (unsigned)x); return; }
    case PLC_T_UDINT: { uint32_t x; memcpy(&x, v, 4); put(w, "%lu", (unsigned long)x); return; }
    case PLC_T_ULINT: { uint64_t x; memcpy(&x, v, 8); put(w, "%llu", (unsigned long long)x); return; }
    case PLC_T_REAL: { float x; memcpy(&x, v, 4); put_real(w, x, 9, 1); return; }
    case PLC_T_LREAL: { double x; memcpy(&x, v, 8); put_real(w, x, 17, 0); return; }
    case PLC_T_ENUM: {
        int32_t x;
        memcpy(&x, v, 4);
        const char *name = plc_enum_name(t, x);
        if (name)
            put(w, "%s", name);
        else
            put(w, "%ld", (long)x);
        return;
    }
    case PLC_T_STRING: put(w, "%.*s", (int)strnlen((const char *)v, t->count), (const char *)v); return;
    case PLC_T_ARRAY: {
        size_t es = plc_type_size(t->elem);
        put(w, "[");
        for (uint32_t i = 0; i < t->count && !w->full; i++) {
            if (i)
                put(w, ", ");
            format_at(w, t->elem, v + i * es, depth + 1);
        }
        put(w, "]");
        return;
    }
    case PLC_T_STRUCT:
        put(w, "(");
        for (uint32_t i = 0; i < t->nmembers && !w->full; i++) {
            put(w, "%s%s := ", i ? ", " : "", t->members[i].name);
            format_at(w, t->members[i].type, v + t->members[i].offset, depth + 1);
        }
        put(w, ")");
        return;
    }
}

const char *plc_value_format(const PlcType *t, const void *value, char *buf, size_t len)
{
    if (!buf || !len)
        return buf;
    buf[0] = '\0';
    if (!t || !value || plc_type_check(t, NULL, 0) != 0)
        return buf;
    Text w = {buf, len, 0, 0};
    format_at(&w, t, value, 0);
    return buf;
}
