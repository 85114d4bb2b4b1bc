/* plc_trace.c -- writes the Chrome trace-event JSON file of a run (or its VCD), every write
 * checked and the file's size bounded: at the limit the events stop and the file, still
 * well-formed, ends with an event that says so. */
#include "plc_runtime/plc_trace.h"

#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define VCD_MAX_CHANGES (8u << 20)   /* 8 Mi changes (128 MiB): then the file is truncated */
/* VCD variables: per class program id (0: not running), cycle active, violation; service. */
enum { VCD_PROG = 0, VCD_ACTIVE = 1, VCD_VIOL = 2, VCD_PER_CLASS = 3 };
#define VCD_SERVICE (PLC_CLASS_COUNT * VCD_PER_CLASS)
#define VCD_VARS (VCD_SERVICE + 1)

/* Every write of the file: counted against the limit, the first error kept. */
static void out(PlcTrace *t, const char *fmt, ...)
{
    va_list ap;
    if (t->write_errno)
        return;
    va_start(ap, fmt);
    int n = vfprintf(t->f, fmt, ap);
    va_end(ap);
    if (n < 0 || ferror(t->f)) /* a flush of the buffer inside may have failed */
        t->write_errno = errno ? errno : EIO;
    else
        t->bytes += n;
}

static void vcd_change(PlcTrace *t, int64_t at, int var, int value)
{
    if (t->nchanges == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 65536;
        PlcVcdChange *n = cap <= VCD_MAX_CHANGES ? realloc(t->changes, cap * sizeof *n) : NULL;
        if (!n) {
            if (!t->truncated)
                t->full_at_ns = at;
            t->truncated = 1;
            return;
        }
        t->changes = n;
        t->cap = cap;
    }
    t->changes[t->nchanges] = (PlcVcdChange){at, (uint32_t)t->nchanges, var, value};
    t->nchanges++;
}

static int cmp_change(const void *a, const void *b)
{
    const PlcVcdChange *x = a, *y = b;
    if (x->t != y->t)
        return x->t < y->t ? -1 : 1;
    return x->seq < y->seq ? -1 : x->seq > y->seq;
}

static void vcd_id(char *buf, int var)
{
    buf[0] = (char)('!' + var); /* 25 variables: one printable character each */
    buf[1] = '\0';
}

static void vcd_value(PlcTrace *t, int var, int value)
{
    char id[2], bits[9];
    vcd_id(id, var);
    if (var % VCD_PER_CLASS == VCD_PROG && var != VCD_SERVICE) {
        for (int bit = 7; bit >= 0; bit--)
            bits[7 - bit] = value >> bit & 1 ? '1' : '0';
        bits[8] = '\0';
        out(t, "b%s %s\n", bits, id);
    } else {
        out(t, "%d%s\n", value ? 1 : 0, id);
    }
}

/* bytes kept free below the limit for the end of the file (the marker, the closing lines) */
#define END_RESERVE 256

static void vcd_write(PlcTrace *t)
{
    char id[2], a[32];
    out(t, "$comment plc_runtime timeline, config %s%s $end\n", t->cfg->source,
        t->truncated ? " (TRUNCATED: too many changes)" : "");
    out(t, "$version plc_runtime $end\n$timescale 1ns $end\n$scope module plc $end\n");
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        if (!t->cfg->cls[c].defined)
            continue;
        plc_format_duration(t->cfg->cls[c].cycle_ns, a, sizeof a);
        vcd_id(id, c * VCD_PER_CLASS + VCD_PROG);
        out(t, "$var wire 8 %s class%d_program $end\n", id, c + 1);
        vcd_id(id, c * VCD_PER_CLASS + VCD_ACTIVE);
        out(t, "$var wire 1 %s class%d_cycle $end\n", id, c + 1);
        vcd_id(id, c * VCD_PER_CLASS + VCD_VIOL);
        out(t, "$var wire 1 %s class%d_violation $end\n", id, c + 1);
    }
    vcd_id(id, VCD_SERVICE);
    out(t, "$var wire 1 %s service_mode $end\n$upscope $end\n$enddefinitions $end\n", id);
    out(t, "$comment program ids:");
    for (int i = 0; i < t->cfg->nprograms; i++)
        out(t, " %d=%s", i + 1, t->cfg->program[i].name);
    out(t, " $end\n#0\n$dumpvars\n");
    int cur[VCD_VARS] = {0}, pending[VCD_VARS];
    for (int v = 0; v < VCD_VARS; v++)
        if (v == VCD_SERVICE || t->cfg->cls[v / VCD_PER_CLASS].defined)
            vcd_value(t, v, 0);
    out(t, "$end\n");
    qsort(t->changes, t->nchanges, sizeof *t->changes, cmp_change);
    for (size_t i = 0; i < t->nchanges && !t->write_errno;) {
        int64_t at = t->changes[i].t;
        if (t->bytes > t->limit - END_RESERVE - 64 * VCD_VARS) {
            t->full = 1;
            t->full_at_ns = at;
            out(t, "$comment TRUNCATED: the size limit of %lld bytes was reached; no changes "
                "from %lld ns on $end\n", (long long)t->limit, (long long)at);
            break;
        }
        memcpy(pending, cur, sizeof cur);
        for (; i < t->nchanges && t->changes[i].t == at; i++)
            pending[t->changes[i].var] = t->changes[i].value; /* the last change wins */
        int stamped = 0;
        for (int v = 0; v < VCD_VARS; v++) {
            if (pending[v] == cur[v])
                continue;
            if (!stamped++)
                out(t, "#%lld\n", (long long)at);
            vcd_value(t, v, pending[v]);
            cur[v] = pending[v];
        }
    }
}

static void put_us(PlcTrace *t, int64_t ns)
{
    const char *sign = ns < 0 ? "-" : "";
    if (ns < 0)
        ns = -ns;
    out(t, "%s%lld.%03lld", sign, (long long)(ns / 1000), (long long)(ns % 1000));
}

static void comma(PlcTrace *t)
{
    if (t->events++)
        out(t, ",\n");
}

/* Whether one more JSON event fits under the limit; at the first that does not, the file is
 * full from t_ns on. */
static int room(PlcTrace *t, int64_t t_ns)
{
    if (t->full || t->write_errno)
        return 0;
    if (t->bytes <= t->limit - END_RESERVE - 2 * PLC_PROGRAM_NAME_MAX - 160)
        return 1;
    t->full = 1;
    t->full_at_ns = t_ns;
    return 0;
}

int plc_trace_open(PlcTrace *t, const char *path, const PlcConfig *cfg, const char *mode_name,
                   int64_t limit_bytes, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    if (limit_bytes != 0 && limit_bytes < PLC_TRACE_BYTES_MIN) {
        snprintf(err, errlen, "--trace-max %lld: below the smallest trace (%lld bytes)",
                 (long long)limit_bytes, PLC_TRACE_BYTES_MIN);
        return -1;
    }
    t->limit = limit_bytes ? limit_bytes : PLC_TRACE_BYTES_DEFAULT;
    t->f = fopen(path, "w");
    if (!t->f) {
        snprintf(err, errlen, "--trace %s: cannot create: %s", path, strerror(errno));
        return -1;
    }
    snprintf(t->path, sizeof t->path, "%s", path);
    t->cfg = cfg;
    size_t n = strlen(path);
    t->vcd = n > 4 && strcmp(path + n - 4, ".vcd") == 0;
    if (t->vcd)
        return 0;
    out(t, "{\"displayTimeUnit\":\"ns\",\"otherData\":{\"mode\":\"%s\",\"config\":\"", mode_name);
    for (const char *s = cfg->source; *s; s++)
        if (*s != '"' && *s != '\\' && (unsigned char)*s >= 0x20)
            out(t, "%c", *s);
    out(t, "\"},\n\"traceEvents\":[\n");
    comma(t);
    out(t, "{\"name\":\"process_name\",\"ph\":\"M\",\"pid\":1,\"args\":{\"name\":\"PLC %s\"}}",
        mode_name);
    char a[32];
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        if (!cfg->cls[c].defined)
            continue;
        comma(t);
        out(t, "{\"name\":\"thread_name\",\"ph\":\"M\",\"pid\":1,\"tid\":%d,"
            "\"args\":{\"name\":\"Cyclic #%d [%s]\"}}", c + 1, c + 1,
            plc_format_duration(cfg->cls[c].cycle_ns, a, sizeof a));
        comma(t);
        out(t, "{\"name\":\"thread_sort_index\",\"ph\":\"M\",\"pid\":1,\"tid\":%d,"
            "\"args\":{\"sort_index\":%d}}", c + 1, c + 1);
    }
    return 0;
}

void plc_trace_slice(PlcTrace *t, int class_index, const char *name, const char *cat,
                     uint64_t cycle, int64_t start_ns, int64_t dur_ns)
{
    if (!t || !t->f)
        return;
    if (t->vcd) {
        int prog = strcmp(cat, "program") == 0 ? plc_config_find_program(t->cfg, name) + 1 : -1;
        int var = class_index * VCD_PER_CLASS + (prog > 0 ? VCD_PROG : VCD_ACTIVE);
        vcd_change(t, start_ns, var, prog > 0 ? prog : 1);
        vcd_change(t, start_ns + dur_ns, var, 0);
        return;
    }
    if (!room(t, start_ns))
        return;
    comma(t);
    out(t, "{\"name\":\"%s\",\"cat\":\"%s\",\"ph\":\"X\",\"pid\":1,\"tid\":%d,\"ts\":",
        name, cat, class_index + 1);
    put_us(t, start_ns);
    out(t, ",\"dur\":");
    put_us(t, dur_ns);
    out(t, ",\"args\":{\"cycle\":%llu}}", (unsigned long long)cycle);
}

void plc_trace_instant(PlcTrace *t, int class_index, const char *name, uint64_t cycle,
                       int64_t t_ns)
{
    if (!t || !t->f)
        return;
    if (t->vcd) {
        int service = strcmp(name, "service mode") == 0;
        int var = service ? VCD_SERVICE : class_index * VCD_PER_CLASS + VCD_VIOL;
        vcd_change(t, t_ns, var, 1);
        if (!service)
            vcd_change(t, t_ns + 1, var, 0); /* a 1 ns pulse per violation */
        (void)cycle;
        return;
    }
    if (!room(t, t_ns))
        return;
    comma(t);
    out(t, "{\"name\":\"%s\",\"cat\":\"violation\",\"ph\":\"i\",\"s\":\"p\",\"pid\":1,"
        "\"tid\":%d,\"ts\":", name, class_index + 1);
    put_us(t, t_ns);
    out(t, ",\"args\":{\"cycle\":%llu}}", (unsigned long long)cycle);
}

int plc_trace_close(PlcTrace *t, char *err, size_t errlen)
{
    if (!t || !t->f)
        return 0;
    if (t->vcd) {
        vcd_write(t);
        free(t->changes);
        t->changes = NULL;
    } else {
        if (t->full) { /* the end marker, in the file itself: a cut trace never passes as whole */
            comma(t);
            out(t, "{\"name\":\"trace size limit reached: no events from here on\","
                "\"cat\":\"trace\",\"ph\":\"i\",\"s\":\"g\",\"pid\":1,\"ts\":");
            put_us(t, t->full_at_ns);
            out(t, ",\"args\":{\"limit_bytes\":%lld}}", (long long)t->limit);
        }
        out(t, "\n]}\n");
    }
    if (fflush(t->f) != 0 && !t->write_errno)
        t->write_errno = errno ? errno : EIO;
    if (fclose(t->f) != 0 && !t->write_errno)
        t->write_errno = errno ? errno : EIO;
    t->f = NULL;
    if (t->write_errno) {
        snprintf(err, errlen, "--trace %s: cannot write: %s: the file is incomplete", t->path,
                 strerror(t->write_errno));
        return -1;
    }
    if (t->full || t->truncated) {
        snprintf(err, errlen, "--trace %s: %s at %.6f s: the file ends there (it says so in its "
                 "last event%s); --trace-max BYTES sets the limit", t->path,
                 t->truncated ? "more VCD changes than memory holds" : "the size limit was reached",
                 (double)t->full_at_ns / 1e9, t->vcd ? ": a $comment" : "");
        return 1;
    }
    return 0;
}
