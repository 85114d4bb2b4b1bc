/* fuzz_task_config.c -- fuzz target of the task configuration reader
 * (plc_config_parse_string): the input as the text of a configuration file. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "plc_runtime/plc_config.h"
#include "tests/fuzz/fuzz_harness.h"

static PlcConfig cfg, again; /* large: not on the stack */

/* The class table of both: what a round trip through the file format must keep. */
static int same_table(const PlcConfig *a, const PlcConfig *b)
{
    if (a->tick_ns != b->tick_ns || a->nprograms != b->nprograms)
        return 0;
    for (int c = 0; c < PLC_CLASS_COUNT; c++)
        if (a->cls[c].defined != b->cls[c].defined || a->cls[c].cycle_ns != b->cls[c].cycle_ns ||
            a->cls[c].tolerance_ns != b->cls[c].tolerance_ns ||
            a->cls[c].nprograms != b->cls[c].nprograms)
            return 0;
    return 1;
}

int fuzz_task_config(const uint8_t *data, size_t size)
{
    char err[PLC_ERR_MAX + 64], *text = malloc(size + 1), *out = NULL;
    size_t outlen = 0;
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    err[0] = '\0';
    if (plc_config_parse_string(&cfg, text, "fuzz.cfg", err, sizeof err) != 0) {
        FUZZ_CHECK(err[0] != '\0' && memchr(err, '\0', sizeof err) != NULL);
        free(text);
        return 0;
    }
    FILE *f = open_memstream(&out, &outlen);
    FUZZ_CHECK(f != NULL);
    plc_config_write(f, &cfg);
    FUZZ_CHECK(fclose(f) == 0);
    if (plc_config_parse_string(&again, out, "written.cfg", err, sizeof err) != 0) {
        fprintf(stderr, "fuzz: written configuration refused: %s\n%s", err, out);
        FUZZ_CHECK(!"the written configuration reads back");
    }
    FUZZ_CHECK(same_table(&cfg, &again));
    free(out);
    free(text);
    return 0;
}
