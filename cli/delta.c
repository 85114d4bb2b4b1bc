/* delta.c -- build/bin/delta, the engineers' command-line tool: kinematics, paths and
 * dynamics of the Delta robot on the same C code the PLC tasks run. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include "cli/cli_common.h"
#include "cli/delta_commands.h"

typedef struct DeltaCommand {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *synopsis;
} DeltaCommand;

static const DeltaCommand commands[] = {
    {"fk", cmd_fk, "fk T1 T2 T3                 plate position from arm angles [rad]"},
    {"ik", cmd_ik, "ik X Y Z                    arm angles from plate position [m]"},
    {"jac", cmd_jac, "jac X Y Z VX VY VZ AX AY AZ joint velocities and accelerations"},
    {"path", cmd_path, "path X0 Y0 Z0 X1 Y1 Z1 ACC DT  quintic point-to-point move as CSV"},
    {"params", cmd_params, "params write FILE | params check FILE  parameter file"},
    {"id", cmd_id, "id T1..T4 W1..W4 A1..A4 [--friction]  motor torques, exact model"},
    {"demo", cmd_demo, "demo                        headless demo: home, reference moves"},
};

static void usage(void)
{
    size_t i;
    fprintf(stderr, "usage: delta COMMAND [ARGS] [--params FILE]\n");
    for (i = 0; i < sizeof(commands) / sizeof(commands[0]); i++)
        fprintf(stderr, "  delta %s\n", commands[i].synopsis);
}

/* Every command's standard output, checked once at its end: a full disk, a closed pipe or an
 * I/O error is a message and exit 2, never a cut output with status 0 (a command that
 * reported its own failure is not reported twice). */
static int checked_output(const char *name, int rc)
{
    int e = fflush(stdout) != 0 ? errno : 0;
    if (!ferror(stdout) || rc != CLI_EXIT_OK)
        return rc;
    fprintf(stderr, "delta: %s: writing the output failed: %s\n", name,
            e ? strerror(e) : "a write error");
    return CLI_EXIT_FAILED;
}

int main(int argc, char **argv)
{
    size_t i;
    /* A closed output pipe (`delta path ... | head -1`) makes writes fail with EPIPE, which
     * the commands report (exit 2), instead of killing the tool (status 141). */
    signal(SIGPIPE, SIG_IGN);
    if (argc < 2) {
        usage();
        return CLI_EXIT_USAGE;
    }
    for (i = 0; i < sizeof(commands) / sizeof(commands[0]); i++)
        if (strcmp(argv[1], commands[i].name) == 0)
            return checked_output(commands[i].name, commands[i].run(argc - 2, argv + 2));
    fprintf(stderr, "delta: unknown command '%s'\n", argv[1]);
    usage();
    return CLI_EXIT_USAGE;
}
