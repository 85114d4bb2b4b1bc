/* fuzz_task_config.c -- fuzz target of the task configuration reader
 * (plc_config_parse_string): the input as the text of a configuration file. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "plc_runtime/plc_config.h"
#include "tests/fuzz/fuzz_harness.h"

static PlcConfig cfg, again; /* large: not on the stack */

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
    char err[PLC_ERR_MAX + 64], *text = malloc(size + 1);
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
    /* What is accepted is written so that it reads back as the same configuration: the
     * text written from the re-read one is byte for byte the first text written. */
    char *out = written(&cfg);
    if (plc_config_parse_string(&again, out, "fuzz.cfg", err, sizeof err) != 0) {
        fprintf(stderr, "fuzz: written configuration refused: %s\n%s", err, out);
        FUZZ_CHECK(!"the written configuration reads back");
    }
    char *out2 = written(&again);
    FUZZ_CHECK(strcmp(out, out2) == 0);
    free(out2);
    free(out);
    free(text);
    return 0;
}
