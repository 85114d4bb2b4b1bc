/* cli_common.h -- what every subcommand of build/bin/delta shares: strict number
 * parsing that names the bad argument, the --params option, kinematics and parameter-file
 * error messages and JSON number output. */
#ifndef CLI_COMMON_H
#define CLI_COMMON_H

#include <stdio.h>
#include "common/parse_error.h"
#include "robot/kinematics.h"
#include "robot/robot_param.h"

/* Exit statuses of the tool. */
#define CLI_EXIT_OK 0
#define CLI_EXIT_USAGE 1    /* bad arguments or options, unreadable parameter file */
#define CLI_EXIT_FAILED 2   /* the request is valid but has no answer (unreachable, ...) */

typedef struct CliArgs {
    int argc;            /* positional arguments after the subcommand */
    char **argv;
    int friction;        /* --friction given */
    RobotParameter param;
} CliArgs;

/* Parses "--params FILE" and "--friction" anywhere after the subcommand and loads the
 * parameter set (defaults without --params). Returns CLI_EXIT_OK or CLI_EXIT_USAGE. */
int cli_parse(int argc, char **argv, CliArgs *args, const char *usage);

/* Parses n positional numbers; on error prints which argument is bad. */
int cli_numbers(const CliArgs *args, int n, double *out, const char *const *names,
                const char *usage);

/* --friction only applies to `delta id`: the other subcommands refuse it as a bad option
 * rather than ignore it. Returns CLI_EXIT_OK or, after the usage line, CLI_EXIT_USAGE. */
int cli_no_friction(const CliArgs *args, const char *usage);

/* One line on stderr, "delta: WHAT: arm N reason" (the arm left out when no single arm
 * is at fault); returns CLI_EXIT_FAILED. */
int cli_kin_failure(const char *what, KinStatus st, const KinInfo *info);

/* A parameter-file or validator error as delta prints it after "delta: FILE: ":
 * "line N: section.key: reason", the line left out when it has none and the field when no
 * known field is at fault (an unknown section or key quotes its name in the reason).
 * buf of PARSE_ERROR_TEXT_MAX bytes; returns buf. */
const char *cli_param_error_text(const ParseError *err, char *buf, size_t n);

void cli_usage(const char *usage);
void cli_print_array(FILE *f, const char *key, const double *v, int n);

#endif
