/* fuzz_cli_numbers.c -- fuzz target of the numeric command-line arguments: delta's
 * cli_numbers (cli/cli_common.c) over up to 8 arguments, one per input line, and
 * plc_parse_duration (the runtime's --duration / configuration durations) on each. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli/cli_common.h"
#include "plc_runtime/plc_config.h"
#include "tests/fuzz/fuzz_harness.h"

#define FUZZ_MAX_ARGS 8

int fuzz_cli_numbers(const uint8_t *data, size_t size)
{
    static const char *const names[FUZZ_MAX_ARGS] = {"A", "B", "C", "D", "E", "F", "G", "H"};
    char *text = malloc(size + 1), *argv[FUZZ_MAX_ARGS];
    int argc = 0;
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    for (char *p = text; argc < FUZZ_MAX_ARGS;) { /* split at newlines, as argv holds them */
        argv[argc++] = p;
        char *nl = strchr(p, '\n');
        if (!nl)
            break;
        *nl = '\0';
        p = nl + 1;
    }
    CliArgs args;
    memset(&args, 0, sizeof args);
    args.argc = argc;
    args.argv = argv;
    double v[FUZZ_MAX_ARGS];
    if (cli_numbers(&args, argc, v, names, "fuzz") == CLI_EXIT_OK)
        for (int i = 0; i < argc; i++)
            FUZZ_CHECK(isfinite(v[i]));
    for (int i = 0; i < argc; i++) {
        int64_t ns = -1;
        if (plc_parse_duration(argv[i], &ns) != 0)
            continue;
        FUZZ_CHECK(ns >= 0 && ns <= PLC_DURATION_MAX_NS);
        /* The configuration writer's form of it reads back exactly. */
        char buf[64];
        int64_t back = -1;
        FUZZ_CHECK(plc_parse_duration(plc_format_duration(ns, buf, sizeof buf), &back) == 0);
        FUZZ_CHECK(back == ns);
    }
    free(text);
    return 0;
}
