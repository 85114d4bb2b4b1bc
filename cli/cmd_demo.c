/* cmd_demo.c -- `delta demo`, what `make run` shows until the PLC runtime runs the robot
 * application: home, the inverse kinematics of the MODEL.md reference targets, and the
 * thesis' reference moves (chapter 9.6) as the 0.4 ms task class would sample them, with
 * their peak acceleration and joint speeds. Human-readable text, not for parsing. */
#include <math.h>
#include <stdio.h>
#include "cli/cli_common.h"
#include "cli/delta_commands.h"
#include "robot/kinematics.h"
#include "robot/path.h"

#define DEMO_DT 4e-4 /* s, task class #1 of the thesis (8.2) */

/* For display: round-off below a picometre (home x = -5.6e-17) shows as 0. */
static double clean(double x)
{
    return fabs(x) < 1e-12 ? 0.0 : x;
}

/* One point-to-point move, sampled at DEMO_DT: end time, cycles, peaks. */
static int demo_move(const RobotParameter *P, const double p0[3], const double p1[3],
                     double acc)
{
    PathSegment seg;
    PathSampler smp;
    PathSample s;
    PathStatus st;
    double peak_a = 0.0, peak_v = 0.0, peak_w = 0.0, theta[3], dtheta[3];
    int peak_arm = 0, i;
    KinInfo info = {0};
    KinStatus ks;

    printf("move (%.4f, %.4f, %.4f) -> (%.4f, %.4f, %.4f) m at %g m/s^2, sampled at %g ms:\n",
           clean(p0[0]), clean(p0[1]), clean(p0[2]), clean(p1[0]), clean(p1[1]),
           clean(p1[2]), acc, DEMO_DT * 1e3);
    seg.kind = PATH_KIND_PTP;
    if ((st = path_ptp_init(&seg.u.ptp, p0, p1, acc)) != PATH_OK ||
        (st = path_sampler_init(&smp, &seg, DEMO_DT)) != PATH_OK) {
        fprintf(stderr, "delta: demo: path: %s\n", path_status_str(st));
        return CLI_EXIT_FAILED;
    }
    if ((ks = kin_workspace_check(P, p0)) != KIN_OK ||
        (ks = kin_workspace_check(P, p1)) != KIN_OK)
        return cli_kin_failure("demo: move", ks, &info);
    while (path_sampler_next(&smp, &s)) {
        double w;
        if ((ks = kin_inverse(P, s.p, theta, &info)) != KIN_OK ||
            (ks = kin_joint_velocity(P, s.p, s.v, theta, dtheta, &info)) != KIN_OK)
            return cli_kin_failure("demo: move", ks, &info);
        peak_a = fmax(peak_a, sqrt(s.a[0] * s.a[0] + s.a[1] * s.a[1] + s.a[2] * s.a[2]));
        peak_v = fmax(peak_v, sqrt(s.v[0] * s.v[0] + s.v[1] * s.v[1] + s.v[2] * s.v[2]));
        for (i = 0; i < 3; i++) {
            w = fabs(dtheta[i]);
            if (w > peak_w) {
                peak_w = w;
                peak_arm = i + 1;
            }
        }
    }
    printf("  distance %.4f m, end time %.6f s = %lld cycles of %g ms (%lld samples with "
           "t = 0)\n",
           seg.u.ptp.d, seg.u.ptp.tf, path_sampler_count(&smp) - 1, DEMO_DT * 1e3,
           path_sampler_count(&smp));
    printf("  peak |a| %.3f m/s^2 (limit %g), peak |v| %.3f m/s\n", peak_a, acc, peak_v);
    printf("  peak joint speed %.3f rad/s (arm %d), motor side %.1f rad/s (limit %g)\n",
           peak_w, peak_arm, peak_w * P->GearRatio, P->MotorSpeedMax);
    return CLI_EXIT_OK;
}

int cmd_demo(int argc, char **argv)
{
    static const char *usage = "demo [--params FILE]";
    static const double targets[2][3] = {{-0.1, -0.75, 0.3}, {0.3, -0.8, 0.0}};
    static const double accs[2] = {80.0, 160.0};
    const double zero[3] = {0.0, 0.0, 0.0};
    double home[3], theta[3];
    CliArgs a;
    KinInfo info = {0};
    KinStatus st;
    int rc, k;

    if ((rc = cli_parse(argc, argv, &a, usage)) != 0 ||
        (rc = cli_no_friction(&a, usage)) != 0)
        return rc;
    if (a.argc != 0) {
        cli_usage(usage);
        return CLI_EXIT_USAGE;
    }
    printf("Delta robot (IRB340 class), headless demo of kinematics and path generation\n");
    if ((st = kin_forward(&a.param, zero, home, &info)) != KIN_OK)
        return cli_kin_failure("demo: home", st, &info);
    printf("home (forward kinematics of theta = 0): p = (%.6f, %.6f, %.6f) m\n",
           clean(home[0]), clean(home[1]), clean(home[2]));
    printf("inverse kinematics of the reference targets:\n");
    for (k = 0; k < 2; k++) {
        if ((st = kin_inverse(&a.param, targets[k], theta, &info)) != KIN_OK)
            return cli_kin_failure("demo: inverse kinematics", st, &info);
        printf("  p = (%.4f, %.4f, %.4f) m -> theta = (%.6f, %.6f, %.6f) rad\n",
               targets[k][0], targets[k][1], targets[k][2], clean(theta[0]),
               clean(theta[1]), clean(theta[2]));
    }
    for (k = 0; k < 2; k++)
        if ((rc = demo_move(&a.param, home, targets[k], accs[k])) != 0)
            return rc;
    return CLI_EXIT_OK;
}
