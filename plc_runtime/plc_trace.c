/* plc_trace.c -- writes the Chrome trace-event JSON file of a run. */
#include "plc_runtime/plc_trace.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#define VCD_MAX_CHANGES (8u << 20)   /* 8 Mi changes (128 MiB): then the file is truncated */
/* VCD variables: per class program id (0: not running), cycle active, violation; service. */
enum { VCD_PROG = 0, VCD_ACTIVE = 1, VCD_VIOL = 2, VCD_PER_CLASS = 3 };
#define VCD_SERVICE (PLC_CLASS_COUNT * VCD_PER_CLASS)
#define VCD_VARS (VCD_SERVICE + 1)

static void vcd_change(PlcTrace *t, int64_t at, int var, int value)
{
    if (t->nchanges == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 65536;
        PlcVcdChange *n = cap <= VCD_MAX_CHANGES ? realloc(t->changes, cap * sizeof *n) : NULL;
        if (!n) {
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

static void vcd_value(FILE *f, int var, int value)
{
    char id[2];
    vcd_id(id, var);
    if (var % VCD_PER_CLASS == VCD_PROG && var != VCD_SERVICE) {
        fputc('b', f);
        for (int bit = 7; bit >= 0; bit--)
            fputc(value >> bit & 1 ? '1' : '0', f);
        fprintf(f, " %s\n", id);
    } else {
        fprintf(f, "%d%s\n", value ? 1 : 0, id);
    }
}

static void vcd_write(PlcTrace *t)
{
    FILE *f = t->f;
    char id[2], a[32];
    fprintf(f, "$comment plc_runtime timeline, config %s%s $end\n", t->cfg->source,
            t->truncated ? " (TRUNCATED: too many changes)" : "");
    fputs("$version plc_runtime $end\n$timescale 1ns $end\n$scope module plc $end\n", f);
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        if (!t->cfg->cls[c].defined)
            continue;
        plc_format_duration(t->cfg->cls[c].cycle_ns, a, sizeof a);
        vcd_id(id, c * VCD_PER_CLASS + VCD_PROG);
        fprintf(f, "$var wire 8 %s class%d_program $end\n", id, c + 1);
        vcd_id(id, c * VCD_PER_CLASS + VCD_ACTIVE);
        fprintf(f, "$var wire 1 %s class%d_cycle $end\n", id, c + 1);
        vcd_id(id, c * VCD_PER_CLASS + VCD_VIOL);
        fprintf(f, "$var wire 1 %s class%d_violation $end\n", id, c + 1);
    }
    vcd_id(id, VCD_SERVICE);
    fprintf(f, "$var wire 1 %s service_mode $end\n$upscope $end\n$enddefinitions $end\n", id);
    fputs("$comment program ids:", f);
    for (int i = 0; i < t->cfg->nprograms; i++)
        fprintf(f, " %d=%s", i + 1, t->cfg->program[i].name);
    fputs(" $end\n#0\n$dumpvars\n", f);
    int cur[VCD_VARS] = {0}, pending[VCD_VARS];
    for (int v = 0; v < VCD_VARS; v++)
        if (v == VCD_SERVICE || t->cfg->cls[v / VCD_PER_CLASS].defined)
            vcd_value(f, v, 0);
    fputs("$end\n", f);
    qsort(t->changes, t->nchanges, sizeof *t->changes, cmp_change);
    for (size_t i = 0; i < t->nchanges;) {
        int64_t at = t->changes[i].t;
        memcpy(pending, cur, sizeof cur);
        for (; i < t->nchanges && t->changes[i].t == at; i++)
            pending[t->changes[i].var] = t->changes[i].value; /* the last change wins */
        int stamped = 0;
        for (int v = 0; v < VCD_VARS; v++) {
            if (pending[v] == cur[v])
                continue;
            if (!stamped++)
                fprintf(f, "#%lld\n", (long long)at);
            vcd_value(f, v, pending[v]);
            cur[v] = pending[v];
        }
    }
}

static void put_us(FILE *f, int64_t ns)
{
    if (ns < 0) {
        fputc('-', f);
        ns = -ns;
    }
    fprintf(f, "%lld.%03lld", (long long)(ns / 1000), (long long)(ns % 1000));
}

static void comma(PlcTrace *t)
{
    if (t->events++)
        fputs(",\n", t->f);
}

int plc_trace_open(PlcTrace *t, const char *path, const PlcConfig *cfg, const char *mode_name,
                   char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    t->f = fopen(path, "w");
    if (!t->f) {
        snprintf(err, errlen, "--trace %s: cannot create: %s", path, strerror(errno));
        return -1;
    }
    t->cfg = cfg;
    size_t n = strlen(path);
    t->vcd = n > 4 && strcmp(path + n - 4, ".vcd") == 0;
    if (t->vcd)
        return 0;
    fprintf(t->f, "{\"displayTimeUnit\":\"ns\",\"otherData\":{\"mode\":\"%s\",\"config\":\"",
            mode_name);
    for (const char *s = cfg->source; *s; s++)
        if (*s != '"' && *s != '\\' && (unsigned char)*s >= 0x20)
            fputc(*s, t->f);
    fputs("\"},\n\"traceEvents\":[\n", t->f);
    comma(t);
    fprintf(t->f, "{\"name\":\"process_name\",\"ph\":\"M\",\"pid\":1,\"args\":{\"name\":\"PLC %s\"}}",
            mode_name);
    char a[32];
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        if (!cfg->cls[c].defined)
            continue;
        comma(t);
        fprintf(t->f, "{\"name\":\"thread_name\",\"ph\":\"M\",\"pid\":1,\"tid\":%d,"
                "\"args\":{\"name\":\"Cyclic #%d [%s]\"}}", c + 1, c + 1,
                plc_format_duration(cfg->cls[c].cycle_ns, a, sizeof a));
        comma(t);
        fprintf(t->f, "{\"name\":\"thread_sort_index\",\"ph\":\"M\",\"pid\":1,\"tid\":%d,"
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
    comma(t);
    fprintf(t->f, "{\"name\":\"%s\",\"cat\":\"%s\",\"ph\":\"X\",\"pid\":1,\"tid\":%d,\"ts\":",
            name, cat, class_index + 1);
    put_us(t->f, start_ns);
    fputs(",\"dur\":", t->f);
    put_us(t->f, dur_ns);
    fprintf(t->f, ",\"args\":{\"cycle\":%llu}}", (unsigned long long)cycle);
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
    comma(t);
    fprintf(t->f, "{\"name\":\"%s\",\"cat\":\"violation\",\"ph\":\"i\",\"s\":\"p\",\"pid\":1,"
            "\"tid\":%d,\"ts\":", name, class_index + 1);
    put_us(t->f, t_ns);
    fprintf(t->f, ",\"args\":{\"cycle\":%llu}}", (unsigned long long)cycle);
}

void plc_trace_close(PlcTrace *t)
{
    if (!t || !t->f)
        return;
    if (t->vcd) {
        vcd_write(t);
        free(t->changes);
        t->changes = NULL;
        fclose(t->f);
        t->f = NULL;
        return;
    }
    fputs("\n]}\n", t->f);
    fclose(t->f);
    t->f = NULL;
}
