/* cli_common.c -- argument parsing and output helpers of build/bin/delta. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli/cli_common.h"
#include "params/param_file.h"

const char *cli_param_error_text(const ParseError *err, char *buf, size_t n)
{
    int k = 0;
    int field = err->section[0] && err->key[0] && err->code != PARSE_ERR_UNKNOWN;
    buf[0] = '\0';
    if (err->line > 0)
        k = snprintf(buf, n, "line %d: ", err->line);
    if (field && k >= 0 && (size_t)k < n)
        k += snprintf(buf + k, n - (size_t)k, "%s.%s: ", err->section, err->key);
    if (k >= 0 && (size_t)k < n)
        snprintf(buf + k, n - (size_t)k, "%s", err->reason);
    return buf;
}

void cli_usage(const char *usage)
{
    fprintf(stderr, "usage: delta %s\n", usage);
}

int cli_parse(int argc, char **argv, CliArgs *args, const char *usage)
{
    const char *param_path = NULL;
    int i, n = 0;

    memset(args, 0, sizeof(*args));
    args->argv = argv;
    for (i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--params") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "delta: --params needs a file name\n");
                cli_usage(usage);
                return CLI_EXIT_USAGE;
            }
            param_path = argv[++i];
        } else if (strcmp(argv[i], "--friction") == 0) {
            args->friction = 1;
        } else if (argv[i][0] == '-' && argv[i][1] == '-') {
            fprintf(stderr, "delta: unknown option '%s'\n", argv[i]);
            cli_usage(usage);
            return CLI_EXIT_USAGE;
        } else {
            argv[n++] = argv[i]; /* compact positionals in place */
        }
    }
    args->argc = n;
    robot_param_default(&args->param);
    if (param_path) {
        ParseError err;
        char text[PARSE_ERROR_TEXT_MAX];
        if (robot_param_load(param_path, &args->param, &err) != 0) {
            fprintf(stderr, "delta: %s: %s\n", param_path,
                    cli_param_error_text(&err, text, sizeof(text)));
            return CLI_EXIT_USAGE;
        }
    }
    return CLI_EXIT_OK;
}

int cli_no_friction(const CliArgs *args, const char *usage)
{
    if (!args->friction)
        return CLI_EXIT_OK;
    fprintf(stderr, "delta: --friction does not apply to this command\n");
    cli_usage(usage);
    return CLI_EXIT_USAGE;
}

int cli_kin_failure(const char *what, KinStatus st, const KinInfo *info)
{
    if (info->arm > 0)
        fprintf(stderr, "delta: %s: arm %d %s\n", what, info->arm, kin_status_str(st));
    else
        fprintf(stderr, "delta: %s: %s\n", what, kin_status_str(st));
    return CLI_EXIT_FAILED;
}

int cli_numbers(const CliArgs *args, int n, double *out, const char *const *names,
                const char *usage)
{
    int i;
    if (args->argc != n) {
        fprintf(stderr, "delta: expected %d numbers, got %d\n", n, args->argc);
        cli_usage(usage);
        return CLI_EXIT_USAGE;
    }
    for (i = 0; i < n; i++) {
        char *end;
        /* No errno test: strtod's ERANGE also flags underflow (1e-320 is a fine, if tiny,
         * number); overflow gives +-HUGE_VAL, which isfinite() refuses. */
        out[i] = strtod(args->argv[i], &end);
        if (end == args->argv[i] || *end != '\0' || !isfinite(out[i])) {
            fprintf(stderr, "delta: %s: '%s' is not a finite number\n", names[i],
                    args->argv[i]);
            cli_usage(usage);
            return CLI_EXIT_USAGE;
        }
    }
    return CLI_EXIT_OK;
}

void cli_print_array(FILE *f, const char *key, const double *v, int n)
{
    int i;
    fprintf(f, "\"%s\":[", key);
    for (i = 0; i < n; i++)
        fprintf(f, "%s%.17g", i ? "," : "", v[i]);
    fputc(']', f);
}
