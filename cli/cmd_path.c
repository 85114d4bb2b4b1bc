/* cmd_path.c -- `delta path X0 Y0 Z0 X1 Y1 Z1 ACC DT`: the quintic point-to-point move of
 * the PLC (robot/path.h) from p0 to p1 at maximum acceleration ACC [m/s^2], sampled at
 * the cycle time DT [s], as CSV: header t,x,y,z,vx,vy,vz,ax,ay,az, one row per cycle
 * (t = 0, DT, 2DT, ...) and the last row exactly at the end time, numbers with 17
 * significant digits.
 *
 * Before a row is printed the move is checked as in the thesis' STATE_CHECK_WORKSPACE
 * (robot/path_workspace.h, what Main1 calls): both end points must lie in the workspace
 * and be reachable within the arm limits, and so must every sampled point of the line
 * between them. With --stop-decel A (rad/s^2, motor side: the drives' quick-stop
 * deceleration) also the safe stop from every sampled point, the bus master's common ramp,
 * must end inside the cylinder, as Main1 checks it (tasks/README.md, "The safe stop stays
 * inside"). Refused: exit status 2 and one line on stderr naming the point and the reason. */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include "cli/cli_common.h"
#include "common/finite_number.h"
#include "cli/delta_commands.h"
#include "robot/kinematics.h"
#include "robot/path.h"
#include "robot/path_workspace.h"

static const char *usage = "path X0 Y0 Z0 X1 Y1 Z1 ACC DT [--params FILE] [--stop-decel A]";

static int refuse(const char *what, const double p[3], const char *why, int arm)
{
    if (arm > 0)
        fprintf(stderr, "delta: path: %s (%g, %g, %g): arm %d %s\n", what, p[0], p[1], p[2],
                arm, why);
    else
        fprintf(stderr, "delta: path: %s (%g, %g, %g): %s\n", what, p[0], p[1], p[2], why);
    return CLI_EXIT_FAILED;
}

/* The failure of the check as one line: which point, and why (the cylinder's size when
 * the point lies outside it). */
static int refuse_failure(const RobotParameter *P, const PathWsFailure *f)
{
    char what[64], why[160];

    if (f->where == PATH_WS_START)
        snprintf(what, sizeof what, "start point");
    else if (f->where == PATH_WS_END)
        snprintf(what, sizeof what, "end point");
    else
        snprintf(what, sizeof what, "point at t = %.6g s", f->t);
    if (f->where == PATH_WS_STOP && f->reason == KIN_OUTSIDE_WORKSPACE)
        snprintf(why, sizeof why, "the safe stop from it ends %.1f mm outside the workspace "
                 "(radius %g m, y in [%g, %g] m)", f->excess * 1e3, P->WorkspaceRadius,
                 P->WorkspaceYMin, P->WorkspaceYMax);
    else if (f->where == PATH_WS_STOP)
        snprintf(why, sizeof why, "the safe stop from it ends at no pose: %s",
                 kin_status_str(f->reason));
    else if (f->reason == KIN_OUTSIDE_WORKSPACE)
        snprintf(why, sizeof why, "%s (radius %g m, y in [%g, %g] m)",
                 kin_status_str(f->reason), P->WorkspaceRadius, P->WorkspaceYMin,
                 P->WorkspaceYMax);
    else
        snprintf(why, sizeof why, "%s", kin_status_str(f->reason));
    /* a safe stop's end is no arm's failure: its point passed the arm limits */
    return refuse(what, f->p, why, f->where == PATH_WS_STOP ? 0 : f->arm);
}

/* x + 0.0 turns a negative zero (e.g. -0.0·velocity at rest) into 0: "0", not "-0". */
static void print_row(const PathSample *s)
{
    printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s->t + 0.0,
           s->p[0] + 0.0, s->p[1] + 0.0, s->p[2] + 0.0, s->v[0] + 0.0, s->v[1] + 0.0,
           s->v[2] + 0.0, s->a[0] + 0.0, s->a[1] + 0.0, s->a[2] + 0.0);
}

/* STATE_CHECK_WORKSPACE (robot/path_workspace.h), run to its end at once: here the whole
 * move is checked before its first row is printed. */
static int check_move(const RobotParameter *P, const PathSegment *seg, double dt,
                      double stop_decel)
{
    PathWsCheck chk;
    /* seg, dt accepted by the caller; stop_decel 0: the path alone */
    PathWsStatus st = path_ws_begin_stop(&chk, P, seg, dt, stop_decel);

    while (st == PATH_WS_PENDING)
        st = path_ws_run(&chk, 4096);
    if (st == PATH_WS_FAILED)
        return refuse_failure(P, &chk.fail);
    if (st != PATH_WS_OK) {
        fprintf(stderr, "delta: path: workspace check: %s\n", path_ws_status_str(st));
        return CLI_EXIT_FAILED;
    }
    return CLI_EXIT_OK;
}

static int print_move(const PathSegment *seg, double dt)
{
    PathSampler smp;
    PathSample s;

    path_sampler_init(&smp, seg, dt); /* accepted by the caller */
    printf("t,x,y,z,vx,vy,vz,ax,ay,az\n");
    while (!ferror(stdout) && path_sampler_next(&smp, &s)) /* stop at a closed pipe */
        print_row(&s);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "delta: path: writing the output failed: %s\n", strerror(errno));
        return CLI_EXIT_FAILED;
    }
    return CLI_EXIT_OK;
}

/* ACC and DT must be > 0 (finite already, from cli_numbers). */
static int check_positive(const char *name, double v, const char *text, const char *what)
{
    if (v > 0.0)
        return CLI_EXIT_OK;
    fprintf(stderr, "delta: %s: '%s' must be > 0 (%s)\n", name, text, what);
    cli_usage(usage);
    return CLI_EXIT_USAGE;
}

/* Before any computation: end points outside the workspace are a valid request without an
 * answer (exit 2, as the full check below would say, but also for 1e100, whose move has too
 * many cycles to sample), and a move of more than PATH_MAX_ROWS rows (a cycle time of
 * 1e-9 s, an acceleration of 1e-12 m/s^2) is refused as bad arguments instead of being
 * computed for hours: 10^6 rows are 400 s at the PLC's 0.4 ms. */
#define PATH_MAX_ROWS 1e6

static int check_request(const RobotParameter *P, const double in[8], const PathPtp *ptp)
{
    KinStatus st;
    int i;
    for (i = 0; i < 2; i++)
        if ((st = kin_workspace_check(P, in + 3 * i)) != KIN_OK) {
            char why[160];
            snprintf(why, sizeof why, "%s (radius %g m, y in [%g, %g] m)", kin_status_str(st),
                     P->WorkspaceRadius, P->WorkspaceYMin, P->WorkspaceYMax);
            return refuse(i ? "end point" : "start point", in + 3 * i, why, 0);
        }
    if (ptp && !(ptp->tf / in[7] <= PATH_MAX_ROWS)) {
        fprintf(stderr, "delta: path: the move takes %g s, %.3g rows at DT = %g s: more than "
                "%.0f (a larger DT or ACC)\n", ptp->tf, ptp->tf / in[7], in[7], PATH_MAX_ROWS);
        cli_usage(usage);
        return CLI_EXIT_USAGE;
    }
    return CLI_EXIT_OK;
}

/* Takes "--stop-decel A" out of argv (the other options are cli_parse's): *a = A, 0 when not
 * given. A must be a finite number > 0. */
static int take_stop_decel(int *argc, char **argv, double *a)
{
    int n = 0;
    *a = 0.0;
    for (int i = 0; i < *argc; i++) {
        if (strcmp(argv[i], "--stop-decel") != 0) {
            argv[n++] = argv[i];
            continue;
        }
        if (i + 1 >= *argc || parse_finite_number(argv[i + 1], a) != 0 || !(*a > 0.0)) {
            fprintf(stderr, "delta: --stop-decel needs a number > 0 (rad/s^2, motor side: the "
                    "drives' quick-stop deceleration)\n");
            cli_usage(usage);
            return CLI_EXIT_USAGE;
        }
        i++;
    }
    *argc = n;
    return CLI_EXIT_OK;
}

int cmd_path(int argc, char **argv)
{
    static const char *const names[] = {"X0", "Y0", "Z0", "X1", "Y1", "Z1", "ACC", "DT"};
    CliArgs a;
    double in[8];
    PathSegment seg;
    PathSampler smp;
    PathStatus st;
    double stop_decel;
    int rc;

    if ((rc = take_stop_decel(&argc, argv, &stop_decel)) != 0 ||
        (rc = cli_parse(argc, argv, &a, usage)) != 0 ||
        (rc = cli_no_friction(&a, usage)) != 0 ||
        (rc = cli_numbers(&a, 8, in, names, usage)) != 0 ||
        (rc = check_positive("ACC", in[6], a.argv[6], "maximum acceleration, m/s^2")) ||
        (rc = check_positive("DT", in[7], a.argv[7], "cycle time, s")) ||
        (rc = check_request(&a.param, in, NULL)))
        return rc;
    seg.kind = PATH_KIND_PTP;
    if ((st = path_ptp_init(&seg.u.ptp, in, in + 3, in[6])) == PATH_OK &&
        (rc = check_request(&a.param, in, &seg.u.ptp)))
        return rc;
    if (st != PATH_OK ||
        (st = path_sampler_init(&smp, &seg, in[7])) != PATH_OK) {
        fprintf(stderr, "delta: path: %s\n", path_status_str(st));
        cli_usage(usage);
        return CLI_EXIT_USAGE;
    }
    if ((rc = check_move(&a.param, &seg, in[7], stop_decel)) != 0)
        return rc;
    return print_move(&seg, in[7]);
}
