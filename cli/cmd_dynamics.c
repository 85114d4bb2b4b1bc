/* cmd_dynamics.c -- `delta id`: motor torques of the exact model (robot/dynamics.h) from
 * arm-side theta, dtheta, ddtheta of the four axes, as one line of JSON with 17 digits.
 * No answer (unreachable, singular, shaft out of range, an input beyond any motion of the
 * robot): exit status 2, one line on stderr. */
#include <math.h>
#include <stdio.h>
#include "cli/cli_common.h"
#include "cli/delta_commands.h"
#include "robot/dynamics.h"

/* Bounds of the inputs, as `delta jac` refuses input beyond what its kinematics can answer
 * (1e300 used to give torques of 8.5e297 N m): an angle within 100 rad (axis 4 may turn
 * many times; arms 1-3 stay within +-pi), a rate within 1e4 rad/s (the plausible bound of a
 * motor speed, params/param_ranges.c: the arm side is slower by the gear ratio), an
 * acceleration within 1e6 rad/s^2 (1e4 rad/s reached in 10 ms, above any servo axis). */
static const double bound[3] = {100.0, 1e4, 1e6};
static const char *const bound_unit[3] = {"rad", "rad/s", "rad/s^2"};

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
    for (int i = 0; i < 12; i++)
        if (!(fabs(in[i]) <= bound[i / 4])) {
            fprintf(stderr, "delta: inverse dynamics: %s = %g %s is outside the plausible range "
                    "[-%g, %g] %s\n", names[i], in[i], bound_unit[i / 4], bound[i / 4],
                    bound[i / 4], bound_unit[i / 4]);
            return CLI_EXIT_FAILED;
        }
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
