/* twin_commands.c -- the plc binary's subcommands that run on the twin (plc_command.h):
 * `plc demo` (twin/demo/) and `plc experiment` (twin/experiments/). */
#include "plc_runtime/plc_command.h"

int plc_demo_main(int argc, char **argv);        /* twin/demo/demo_cli.c */
int plc_experiment_main(int argc, char **argv);  /* twin/experiments/exper_cli.c */

int plc_command_app_register(void)
{
    if (plc_command_register("experiment", plc_experiment_main,
                             "plc experiment NAME [--plant FILE] [--drive FILE]   a chapter-9 "
                             "experiment on the twin") != 0)
        return -1;
    return plc_command_register("demo", plc_demo_main,
                                "plc demo MOVE [--ff SOURCE] [--plant FILE]   a reference move "
                                "on the twin (emulated)");
}
