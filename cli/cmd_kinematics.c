/* cmd_kinematics.c -- `delta fk`, `delta ik` and `delta jac`: one line of JSON each,
 * numbers with 17 significant digits so the output can be checked as tightly as the
 * library. No solution: exit status 2 and one line on stderr naming the arm. */
#include <stdio.h>
#include "cli/cli_common.h"
#include "cli/delta_commands.h"
#include "robot/kinematics.h"

int cmd_fk(int argc, char **argv)
{
    static const char *usage = "fk T1 T2 T3 [--params FILE]";
    static const char *const names[] = {"T1", "T2", "T3"};
    CliArgs a;
    double theta[3], p[3];
    KinInfo info;
    KinStatus st;
    int rc;

    if ((rc = cli_parse(argc, argv, &a, usage)) != 0 ||
        (rc = cli_no_friction(&a, usage)) != 0 ||
        (rc = cli_numbers(&a, 3, theta, names, usage)) != 0)
        return rc;
    st = kin_forward(&a.param, theta, p, &info);
    if (st != KIN_OK)
        return cli_kin_failure("forward kinematics", st, &info);
    printf("{");
    cli_print_array(stdout, "p", p, 3);
    printf("}\n");
    return CLI_EXIT_OK;
}

int cmd_ik(int argc, char **argv)
{
    static const char *usage = "ik X Y Z [--params FILE]";
    static const char *const names[] = {"X", "Y", "Z"};
    CliArgs a;
    double p[3], theta[3];
    KinInfo info;
    KinStatus st;
    int rc;

    if ((rc = cli_parse(argc, argv, &a, usage)) != 0 ||
        (rc = cli_no_friction(&a, usage)) != 0 ||
        (rc = cli_numbers(&a, 3, p, names, usage)) != 0)
        return rc;
    st = kin_inverse(&a.param, p, theta, &info);
    if (st != KIN_OK)
        return cli_kin_failure("inverse kinematics", st, &info);
    printf("{");
    cli_print_array(stdout, "theta", theta, 3);
    printf("}\n");
    return CLI_EXIT_OK;
}

int cmd_jac(int argc, char **argv)
{
    static const char *usage = "jac X Y Z VX VY VZ AX AY AZ [--params FILE]";
    static const char *const names[] = {"X", "Y", "Z", "VX", "VY", "VZ", "AX", "AY", "AZ"};
    CliArgs a;
    double in[9], theta[3], dtheta[3], ddtheta[3];
    KinInfo info;
    KinStatus st;
    int rc;

    if ((rc = cli_parse(argc, argv, &a, usage)) != 0 ||
        (rc = cli_no_friction(&a, usage)) != 0 ||
        (rc = cli_numbers(&a, 9, in, names, usage)) != 0)
        return rc;
    st = kin_inverse(&a.param, in, theta, &info);
    if (st == KIN_OK)
        st = kin_joint_acceleration(&a.param, in, in + 3, in + 6, theta, dtheta, ddtheta,
                                    &info);
    if (st != KIN_OK)
        return cli_kin_failure("acceleration kinematics", st, &info);
    printf("{");
    cli_print_array(stdout, "theta", theta, 3);
    printf(",");
    cli_print_array(stdout, "dtheta", dtheta, 3);
    printf(",");
    cli_print_array(stdout, "ddtheta", ddtheta, 3);
    printf("}\n");
    return CLI_EXIT_OK;
}
