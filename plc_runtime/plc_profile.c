/* plc_profile.c -- prints the profile of a run as a table and writes it as JSON. */
#include "plc_runtime/plc_profile.h"

#include <string.h>

#include "plc_runtime/plc_runtime.h"

int64_t plc_hist_percentile_us(const PlcClassProfile *p, double q)
{
    uint64_t total = p->hist_overflow;
    for (int i = 0; i < PLC_HIST_BINS; i++)
        total += p->hist[i];
    if (total == 0)
        return -1;
    uint64_t want = (uint64_t)(q * (double)(total - 1)) + 1, seen = 0;
    for (int i = 0; i < PLC_HIST_BINS; i++) {
        seen += p->hist[i];
        if (seen >= want)
            return i;
    }
    return PLC_HIST_BINS; /* in the overflow bin */
}

static double us(int64_t ns) { return (double)ns / 1000.0; }
static double mean_us(const PlcStat *s) { return s->n ? us(s->sum_ns) / (double)s->n : 0.0; }

static const char *mode_name(const PlcRuntime *rt)
{
    return rt->emulated ? "emulated X20CP1486 (virtual time)" : "real time (host)";
}

/* Log messages dropped and writes refused (a variable of another class), over all classes. */
static void count_refusals(const PlcRuntime *rt, uint64_t *dropped, uint64_t *refused)
{
    *dropped = *refused = 0;
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        *dropped += rt->ctx[c].log.dropped;
        *refused += rt->ctx[c].owner_errors;
    }
}

void plc_profile_print(FILE *f, const PlcRuntime *rt)
{
    char a[32], b[32];
    double elapsed = (double)rt->elapsed_ns / 1e9;
    fprintf(f, "Profile: %s, %.6f s%s; config %s", mode_name(rt), elapsed,
            rt->emulated ? " virtual" : "", rt->cfg.source);
    if (rt->emulated)
        fprintf(f, "; cost model %s", plc_cost_model_name(rt->cfg.cost_model));
    fprintf(f, "\n%-6s %-9s %-9s %9s %6s %6s  %-26s %-26s %s\n", "class", "cycle", "tolerance",
            "cycles", "viol", "load%", "run time min/mean/max [us]", "start latency min/med/max [us]",
            "worst response [us] / budget %");
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        const PlcClassCfg *k = &rt->cfg.cls[c];
        const PlcClassProfile *p = &rt->prof[c];
        if (!k->defined)
            continue;
        double load = rt->elapsed_ns > 0 ? 100.0 * (double)p->busy_ns / (double)rt->elapsed_ns : 0;
        char med[24];
        int64_t m = plc_hist_percentile_us(p, 0.5);
        if (m >= PLC_HIST_BINS)
            snprintf(med, sizeof med, ">=%d", PLC_HIST_BINS);
        else
            snprintf(med, sizeof med, "%lld", (long long)m);
        double budget = (double)(k->cycle_ns + k->tolerance_ns);
        fprintf(f, "#%-5d %-9s %-9s %9llu %6llu %6.2f  %8.1f/%8.1f/%8.1f %8.1f/%6s/%8.1f %9.1f %5.1f%%\n",
                c + 1,
                plc_format_duration(k->cycle_ns, a, sizeof a),
                plc_format_duration(k->tolerance_ns, b, sizeof b), (unsigned long long)p->cycles,
                (unsigned long long)p->violations, load, us(p->run.min_ns), mean_us(&p->run),
                us(p->run.max_ns), us(p->latency.min_ns), med, us(p->latency.max_ns),
                us(p->response.max_ns), 100.0 * (double)p->response.max_ns / budget);
        for (int s = 0; s < k->nprograms; s++) {
            const PlcProgInst *in = &rt->prog[k->program[s]];
            fprintf(f, "    %-20s %9llu runs  net %8.1f/%8.1f/%8.1f us", in->prog.name,
                    (unsigned long long)in->net.n, us(in->net.min_ns), mean_us(&in->net),
                    us(in->net.max_ns));
            if (!rt->emulated)
                fprintf(f, "  gross max %8.1f us", us(in->run.max_ns));
            fputc('\n', f);
        }
    }
    if (rt->io) {
        const PlcIoBus *b = rt->io;
        fprintf(f, "I/O driver %s: %llu bus cycles, %llu inputs, %llu outputs", b->drv.name,
                (unsigned long long)b->cycles, (unsigned long long)b->nin,
                (unsigned long long)b->nout);
        if (rt->emulated)
            fprintf(f, " (the outside world: no PLC time)\n");
        else
            fprintf(f, "; late %llu, skipped %llu; driver cycle min/mean/max %.1f/%.1f/%.1f us\n",
                    (unsigned long long)b->late, (unsigned long long)b->skipped,
                    us(b->run.min_ns), mean_us(&b->run), us(b->run.max_ns));
    }
    uint64_t dropped, refused;
    count_refusals(rt, &dropped, &refused);
    if (dropped || refused || rt->pv.stale_copies)
        fprintf(f, "log messages dropped (queue full): %llu; writes refused (variable of another "
                "class): %llu; stale input copies: %llu\n", (unsigned long long)dropped,
                (unsigned long long)refused, (unsigned long long)rt->pv.stale_copies);
    fprintf(f, "cycle-time violations: %llu%s\n", (unsigned long long)rt->violations,
            rt->service_mode ? " (service mode)" : "");
}

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            fprintf(f, "\\%c", *s);
        else if ((unsigned char)*s < 0x20)
            fprintf(f, "\\u%04x", *s);
        else
            fputc(*s, f);
    }
    fputc('"', f);
}

static void json_stat(FILE *f, const char *name, const PlcStat *s)
{
    fprintf(f, "\"%s\":{\"n\":%llu,\"min\":%.3f,\"mean\":%.3f,\"max\":%.3f}", name,
            (unsigned long long)s->n, us(s->min_ns), mean_us(s), us(s->max_ns));
}

static void json_percentile(FILE *f, int64_t v)
{
    if (v < 0 || v >= PLC_HIST_BINS)
        fputs("null", f);
    else
        fprintf(f, "%lld", (long long)v);
}

static void json_class(FILE *f, const PlcRuntime *rt, int c)
{
    const PlcClassCfg *k = &rt->cfg.cls[c];
    const PlcClassProfile *p = &rt->prof[c];
    double load = rt->elapsed_ns > 0 ? (double)p->busy_ns / (double)rt->elapsed_ns : 0;
    fprintf(f, "{\"class\":%d,\"cycle_us\":%.3f,\"tolerance_us\":%.3f,\"cycles\":%llu,"
            "\"violations\":%llu,\"cpu_load\":%.6f,", c + 1, us(k->cycle_ns), us(k->tolerance_ns),
            (unsigned long long)p->cycles, (unsigned long long)p->violations, load);
    json_stat(f, "run_us", &p->run);
    fputc(',', f);
    json_stat(f, "latency_us", &p->latency);
    fputc(',', f);
    json_stat(f, "response_us", &p->response);
    /* Percentiles from the 1 us histogram; null when they fall in the overflow (>= 1 ms). */
    int64_t med = plc_hist_percentile_us(p, 0.5), p99 = plc_hist_percentile_us(p, 0.99);
    fputs(",\"latency_median_us\":", f);
    json_percentile(f, med);
    fputs(",\"latency_p99_us\":", f);
    json_percentile(f, p99);
    fputs(",\"histogram_us\":[", f);
    int first = 1;
    for (int i = 0; i < PLC_HIST_BINS; i++)
        if (p->hist[i]) {
            fprintf(f, "%s[%d,%llu]", first ? "" : ",", i, (unsigned long long)p->hist[i]);
            first = 0;
        }
    fprintf(f, "],\"histogram_overflow\":%llu,\"programs\":[", (unsigned long long)p->hist_overflow);
    for (int s = 0; s < k->nprograms; s++) {
        const PlcProgInst *in = &rt->prog[k->program[s]];
        fprintf(f, "%s{\"name\":", s ? "," : "");
        json_str(f, in->prog.name);
        fputc(',', f);
        json_stat(f, "net_us", &in->net);
        fputc(',', f);
        json_stat(f, "gross_us", &in->run);
        fputc('}', f);
    }
    fputs("]}", f);
}

int plc_profile_write_json(const char *path, const PlcRuntime *rt)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fputs("{\"mode\":", f);
    json_str(f, rt->emulated ? "emulated" : "realtime");
    fputs(",\"config\":", f);
    json_str(f, rt->cfg.source);
    fprintf(f, ",\"cost_model\":\"%s\",\"cpu_factor\":%g,\"elapsed_s\":%.9f,"
            "\"violations\":%llu,\"service_mode\":%s,\"stale_copies\":%llu,\"classes\":[",
            plc_cost_model_name(rt->cfg.cost_model), rt->cfg.cpu_factor, (double)rt->elapsed_ns / 1e9,
            (unsigned long long)rt->violations, rt->service_mode ? "true" : "false",
            (unsigned long long)rt->pv.stale_copies);
    int first = 1;
    for (int c = 0; c < PLC_CLASS_COUNT; c++) {
        if (!rt->cfg.cls[c].defined)
            continue;
        if (!first)
            fputc(',', f);
        first = 0;
        json_class(f, rt, c);
    }
    uint64_t dropped, refused;
    count_refusals(rt, &dropped, &refused);
    if (rt->io) {
        const PlcIoBus *b = rt->io;
        fputs("],\"io\":{\"driver\":", f); /* emulated: no cycle times (free) */
        json_str(f, b->drv.name);
        fprintf(f, ",\"bus_cycles\":%llu,\"late\":%llu,\"skipped\":%llu,",
                (unsigned long long)b->cycles, (unsigned long long)b->late,
                (unsigned long long)b->skipped);
        json_stat(f, "cycle_us", &b->run);
        fputc('}', f);
    } else {
        fputc(']', f);
    }
    fprintf(f, ",\"log_dropped\":%llu,\"writes_refused\":%llu,\"violation_records\":[",
            (unsigned long long)dropped, (unsigned long long)refused);
    uint32_t n = rt->nviol_reserved < PLC_MAX_VIOLATION_RECORDS ? rt->nviol_reserved
                                                                : PLC_MAX_VIOLATION_RECORDS;
    for (uint32_t i = 0; i < n; i++) {
        const PlcViolation *v = &rt->viol[i];
        const char *prog = plc_runtime_program_name(rt, v->program);
        fprintf(f, "%s{\"class\":%d,\"cycle\":%llu,\"program\":", i ? "," : "", v->class_index + 1,
                (unsigned long long)v->cycle);
        json_str(f, prog);
        fprintf(f, ",\"release_us\":%.3f,\"start_us\":", us(v->release_ns));
        if (v->start_ns >= 0)
            fprintf(f, "%.3f", us(v->start_ns));
        else
            fputs("null", f); /* the cycle had not started at its deadline */
        fprintf(f, ",\"deadline_us\":%.3f,\"detected_us\":%.3f}", us(v->deadline_ns),
                us(v->detected_ns));
    }
    fputs("]}\n", f);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad)
        return -1;
    return 0;
}
