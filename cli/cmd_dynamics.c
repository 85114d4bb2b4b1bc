/* cmd_dynamics.c -- `delta id`: motor torques of the exact model (robot/dynamics.h) from
 * arm-side theta, dtheta, ddtheta of the four axes, as one line of JSON with 17 digits.
 * No answer (unreachable, singular, shaft out of range): exit status 2, one line on stderr. */
#include <stdio.h>
#include "cli/cli_common.h"
#include "cli/delta_commands.h"
#include "robot/dynamics.h"

int cmd_id(int argc, char **argv)
{
    static const char *usage =
        "id T1 T2 T3 T4 W1 W2 W3 W4 A1 A2 A3 A4 [--friction] [--params FILE]";
    static const char *const names[] = {"T1", "T2", "T3", "T4", "W1", "W2",
                                        "W3", "W4", "A1", "A2", "A3", "A4"};
    CliArgs a;
    double in[12], tau[4];
    DynStatus st;
    int rc;

    if ((rc = cli_parse(argc, argv, &a, usage)) != 0 ||
        (rc = cli_numbers(&a, 12, in, names, usage)) != 0)
        return rc;
    st = dyn_inverse_dynamics(&a.param, in, in + 4, in + 8, a.friction, tau);
    if (st != DYN_OK) {
        fprintf(stderr, "delta: inverse dynamics: %s\n", dyn_status_str(st));
        return CLI_EXIT_FAILED;
    }
    printf("{");
    cli_print_array(stdout, "tau", tau, 4);
    printf("}\n");
    return CLI_EXIT_OK;
}
