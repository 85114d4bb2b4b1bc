/* fuzz_task_config.c -- fuzz target of the task configuration reader
 * (plc_config_parse_string): the input as the text of a configuration file. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "plc_runtime/plc_config.h"
#include "tests/fuzz/fuzz_harness.h"

static PlcConfig cfg, again; /* large: not on the stack */

static int same_load(const PlcLoadSpec *a, const PlcLoadSpec *b)
{
    return a->defined == b->defined && a->busy_ns == b->busy_ns && a->jitter_ns == b->jitter_ns &&
           a->spike_ns == b->spike_ns && a->spike_every == b->spike_every && a->seed == b->seed;
}

static int same_class(const PlcConfig *a, const PlcConfig *b, int c)
{
    const PlcClassCfg *x = &a->cls[c], *y = &b->cls[c];
    if (x->defined != y->defined || x->cycle_ns != y->cycle_ns ||
        x->tolerance_ns != y->tolerance_ns || x->nprograms != y->nprograms ||
        x->cpu != y->cpu || x->priority != y->priority)
        return 0;
    for (int s = 0; s < x->nprograms; s++)
        if (strcmp(a->program[x->program[s]].name, b->program[y->program[s]].name) != 0)
            return 0;
    return 1;
}

/* The same configuration: system keys, every class with its programs by name in run order,
 * every program's cost and load (found by name: the order of the instances is not part of
 * the configuration), every fault. */
static int same_config(const PlcConfig *a, const PlcConfig *b)
{
    if (a->tick_ns != b->tick_ns || a->reaction != b->reaction ||
        a->cost_model != b->cost_model || a->default_cost_ns != b->default_cost_ns ||
        a->cpu_factor != b->cpu_factor || a->ns_per_instruction != b->ns_per_instruction ||
        a->cpu != b->cpu || a->nonrt_cpu != b->nonrt_cpu || a->priority != b->priority ||
        a->nprograms != b->nprograms || a->nfaults != b->nfaults)
        return 0;
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        if (!same_class(a, b, c))
            return 0;
    for (int i = 0; i < a->nprograms; i++) {
        int j = plc_config_find_program(b, a->program[i].name);
        if (j < 0 || a->program[i].cost_ns != b->program[j].cost_ns ||
            !same_load(&a->program[i].load, &b->program[j].load))
            return 0;
    }
    for (int i = 0; i < a->nfaults; i++) {
        const PlcFault *x = &a->fault[i], *y = &b->fault[i];
        if (strcmp(a->program[x->program].name, b->program[y->program].name) != 0 ||
            x->extra_ns != y->extra_ns || x->first != y->first || x->last != y->last)
            return 0;
    }
    return 1;
}

/* cfg in the file format, as a malloc'd string. */
static char *written(const PlcConfig *c)
{
    char *out = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&out, &len);
    FUZZ_CHECK(f != NULL);
    plc_config_write(f, c);
    FUZZ_CHECK(fclose(f) == 0);
    return out;
}

int fuzz_task_config(const uint8_t *data, size_t size)
{
    ParseError err;
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    memset(&err, 0, sizeof err);
    if (plc_config_parse_string(&cfg, text, "fuzz.cfg", &err) != 0) {
        FUZZ_CHECK(err.code != PARSE_OK && err.reason[0] != '\0' &&
                   memchr(err.reason, '\0', sizeof err.reason) != NULL);
        /* What the error quotes of the input reaches a terminal: no control byte raw. */
        FUZZ_CHECK(fuzz_printable(err.reason) && fuzz_printable(err.section) &&
                   fuzz_printable(err.key));
        free(text);
        return 0;
    }
    /* What is accepted is written so that it reads back as the same configuration, and
     * from then on the writer's text is a fixed point. (Not already the first text: the
     * [program] sections come in the order the source first named the programs, which a
     * file with its classes out of order changes -- corpus/task_config/
     * classes_out_of_order.cfg; the order is not part of the configuration.) */
    char *out = written(&cfg);
    if (plc_config_parse_string(&again, out, "fuzz.cfg", &err) != 0) {
        fprintf(stderr, "fuzz: written configuration refused: line %d: %s\n%s", err.line,
                err.reason, out);
        FUZZ_CHECK(!"the written configuration reads back");
    }
    FUZZ_CHECK(same_config(&cfg, &again));
    char *out2 = written(&again);
    FUZZ_CHECK(plc_config_parse_string(&cfg, out2, "fuzz.cfg", &err) == 0);
    char *out3 = written(&cfg);
    FUZZ_CHECK(strcmp(out2, out3) == 0);
    free(out3);
    free(out2);
    free(out);
    free(text);
    return 0;
}
