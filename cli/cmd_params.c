/* cmd_params.c -- `delta params write FILE` writes the parameter set (the defaults, or
 * the --params set) as a commented parameter file; `delta params check FILE` loads and
 * validates FILE over the defaults and prints "ok" or the error (exit status 2). */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include "cli/cli_common.h"
#include "cli/delta_commands.h"
#include "params/param_file.h"

static const char *usage = "params write FILE | params check FILE [--params FILE]";

static int params_write(const CliArgs *a, const char *path)
{
    ParseError err;
    char text[PARSE_ERROR_TEXT_MAX];
    if (robot_param_save(path, &a->param, &err) != 0) {
        fprintf(stderr, "delta: %s\n", cli_param_error_text(&err, text, sizeof(text)));
        return CLI_EXIT_FAILED;
    }
    return CLI_EXIT_OK;
}

static int params_check(const char *path)
{
    RobotParameter param;
    ParseError err;
    char text[PARSE_ERROR_TEXT_MAX];
    robot_param_default(&param);
    if (robot_param_load(path, &param, &err) != 0) {
        fprintf(stderr, "delta: %s: %s\n", path, cli_param_error_text(&err, text, sizeof(text)));
        /* Unreadable (missing, no permission, a folder, a FIFO or device): the tool's
         * convention for a bad argument, exit status 1; a readable file that is refused: 2. */
        return err.code == PARSE_ERR_IO ? CLI_EXIT_USAGE : CLI_EXIT_FAILED;
    }
    printf("ok\n");
    return CLI_EXIT_OK;
}

int cmd_params(int argc, char **argv)
{
    CliArgs a;
    int rc = cli_parse(argc, argv, &a, usage);
    if (rc != CLI_EXIT_OK || (rc = cli_no_friction(&a, usage)) != CLI_EXIT_OK)
        return rc;
    if (a.argc != 2) {
        cli_usage(usage);
        return CLI_EXIT_USAGE;
    }
    if (strcmp(a.argv[0], "write") == 0)
        return params_write(&a, a.argv[1]);
    if (strcmp(a.argv[0], "check") == 0)
        return params_check(a.argv[1]);
    fprintf(stderr, "delta: params: unknown action '%s'\n", a.argv[0]);
    cli_usage(usage);
    return CLI_EXIT_USAGE;
}
