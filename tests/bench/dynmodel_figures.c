/* dynmodel_figures.c -- the figures of DynModel1 / DynModel2 (issue 3) as Markdown tables:
 * torque error against the exact model along the thesis reference moves at 0.4 ms and
 * 3.2 ms, the IDA reference's agreement, DynModel1's residual drift over 10 s at rest and
 * in motion (with and without Baumgarte), DynModel2's residual against CONTOL, and when
 * the default divergence bound stops an unstabilised DynModel1.
 * Run by `make figures` (BUILD=... as usual). Not a test: it prints, it does not judge. */
#include <stdio.h>
#include "tests/dynmodel/dynmodel_study.h"

static const double steps[2] = {0.4e-3, 3.2e-3};

static void torque_table(const RobotParameter *P)
{
    int m, model, j;
    printf("### Torque error against the exact model (defaults, no divergence bound)\n\n");
    printf("| move | model | step | max err [N m] | RMS err [N m] | peak [N m] | max/peak "
           "| max abs(Phi) [m^2] |\n|---|---|---|---|---|---|---|---|\n");
    for (m = DYN_MOVE_PTP80; m < DYN_MOVE_COUNT; m++)
        for (model = 1; model <= 2; model++)
            for (j = 0; j < 2; j++) {
                DynMove mv;
                DynModelConfig c;
                DynStudy s;
                dynmodel_config_default(&c, steps[j]);
                c.residual_max = 1e3;
                if (dynmodel_move_init(&mv, (DynMoveId)m, P, 0.0) ||
                    study_model(P, &mv, model, &c, &s)) {
                    printf("| %s | %d | %.1f ms | failed | | | | |\n",
                           dynmodel_move_name((DynMoveId)m), model, steps[j] * 1e3);
                    continue;
                }
                printf("| %s | DynModel%d | %.1f ms | %.3e | %.3e | %.3f | %.1e | %.2e |\n",
                       dynmodel_move_name((DynMoveId)m), model, steps[j] * 1e3, s.err_max,
                       s.err_rms, s.peak, s.err_max / s.peak, s.res_max);
            }
    printf("\n");
}

static void ida_table(const RobotParameter *P)
{
    IdaReferenceConfig c;
    int m;
    ida_reference_config_default(&c);
    printf("### SUNDIALS IDA reference (rtol %.0e, atol %.0e m) against the exact model, "
           "sampled every 0.4 ms\n\n", c.rtol, c.atol_p);
    printf("| move | max err [N m] | RMS err [N m] | max/peak | max abs(Phi) [m^2] |\n"
           "|---|---|---|---|---|\n");
    for (m = DYN_MOVE_PTP80; m < DYN_MOVE_COUNT; m++) {
        DynMove mv;
        DynStudy s;
        int rc;
        if (dynmodel_move_init(&mv, (DynMoveId)m, P, 0.0))
            continue;
        rc = study_ida(P, &mv, 0.4e-3, &c, &s);
        if (rc)
            printf("| %s | failed (%d) | | | |\n", dynmodel_move_name((DynMoveId)m), rc);
        else
            printf("| %s | %.3e | %.3e | %.1e | %.2e |\n", dynmodel_move_name((DynMoveId)m),
                   s.err_max, s.err_rms, s.err_max / s.peak, s.res_max);
    }
    printf("\n");
}

/* |Phi| of a model run at 1, 5 and 10 s, and its max. */
static void drift_row(const RobotParameter *P, DynMoveId id, int model, double h,
                      double alpha)
{
    DynMove mv;
    DynModelConfig c;
    DynModelState st;
    DynModelOutput o;
    double th[4], dth[4], ddth[4], ref[4], at[3] = {-1, -1, -1}, rmax = 0.0, t = 0.0;
    double emax = 0.0;
    long k, n = (long)ceil(10.0 / h - 1e-9);
    int r = DYNMODEL_OK;

    dynmodel_config_default(&c, h);
    c.residual_max = 1e3;
    c.alpha = c.beta = alpha;
    if (dynmodel_move_init(&mv, id, P, 10.0) || dynmodel_move_joint(&mv, 0.0, th, dth, ddth) ||
        dynmodel_initial(P, &st, th, dth, ddth, NULL) != DYNMODEL_OK)
        return;
    for (k = 0; k <= n; k++) {
        t = k * h;
        if (dynmodel_move_joint(&mv, t, th, dth, ddth))
            break;
        r = model == 1 ? dynmodel1_cycle(P, &c, &st, th, dth, ddth, &o)
                       : dynmodel2_cycle(P, &c, &st, th, dth, ddth, &o);
        if (r != DYNMODEL_OK && r != DYNMODEL_NOT_CONVERGED)
            break;
        rmax = fmax(rmax, o.residual);
        if (dyn_inverse_dynamics(P, th, dth, ddth, 0, ref) == DYN_OK) {
            int i;
            for (i = 0; i < 4; i++)
                emax = fmax(emax, fabs(o.tau[i] - ref[i]));
        }
        if (fabs(t - 1.0) < 0.5 * h) at[0] = o.residual;
        if (fabs(t - 5.0) < 0.5 * h) at[1] = o.residual;
        if (fabs(t - 10.0) < 0.5 * h) at[2] = o.residual;
    }
    printf("| %s | DynModel%d | %.1f ms | %s |", id == DYN_MOVE_REST ? "rest at home" :
           "circle 16 rad/s", model, h * 1e3, alpha > 0.0 ? "alpha = beta = 10/s" : "off");
    for (k = 0; k < 3; k++)
        if (at[k] >= 0.0)
            printf(" %.2e |", at[k]);
        else
            printf(" - |");
    if (r != DYNMODEL_OK && r != DYNMODEL_NOT_CONVERGED)
        printf(" %.2e | %.2e | %s at %.2f s |\n", rmax, emax, dynmodel_status_str(r), t);
    else
        printf(" %.2e | %.2e | ok |\n", rmax, emax);
}

static void drift_table(const RobotParameter *P)
{
    int j;
    printf("### Constraint residual abs(Phi) [m^2] over 10 s (CONITER %d, CONTOL %.0e m^2)\n\n",
           DYNMODEL_DEFAULT_CONITER, DYNMODEL_DEFAULT_CONTOL);
    printf("| motion | model | step | Baumgarte | 1 s | 5 s | 10 s | max | max torque err "
           "[N m] | status |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for (j = 0; j < 2; j++) {
        drift_row(P, DYN_MOVE_REST, 1, steps[j], 0.0);
        drift_row(P, DYN_MOVE_CIRCLE, 1, steps[j], 0.0);
        drift_row(P, DYN_MOVE_CIRCLE, 1, steps[j], 10.0);
        drift_row(P, DYN_MOVE_CIRCLE, 2, steps[j], 0.0);
    }
    printf("\n");
}

/* DynModel1 unstabilised on the circle with the default divergence bound: when and how it
 * stops (the figure test_dynmodel1.c's divergence test asserts). */
static void divergence_table(const RobotParameter *P)
{
    int j;
    printf("### DynModel1 on the circle with the default divergence bound (%.2f m^2)\n\n",
           DYNMODEL_DEFAULT_RESIDUAL_MAX);
    printf("| step | status | at [s] | last published abs(Phi) [m^2] |\n|---|---|---|---|\n");
    for (j = 0; j < 2; j++) {
        DynMove mv;
        DynModelConfig c;
        DynStudy s;
        dynmodel_config_default(&c, steps[j]);
        if (dynmodel_move_init(&mv, DYN_MOVE_CIRCLE, P, 10.0) ||
            study_model(P, &mv, 1, &c, &s))
            continue;
        if (s.status != DYNMODEL_OK)
            printf("| %.1f ms | %s | %.2f | %.2e |\n", steps[j] * 1e3,
                   dynmodel_status_str((DynModelStatus)s.status), s.t_fail, s.res_max);
        else
            printf("| %.1f ms | ok for 10 s | - | %.2e |\n", steps[j] * 1e3, s.res_max);
    }
    printf("\n");
}

int main(void)
{
    RobotParameter P;
    robot_param_default(&P);
    printf("## Dynamic models 1 and 2: figures (`make figures`)\n\n");
    printf("Moves: MODEL.md reference moves via robot/path.h + kin_joint_acceleration, "
           "theta4 a quintic 0 -> %.1f rad of its own (PTP: over the move; circle: over "
           "%.2f s); PTP spans end 50 ms after the move, the circle runs 0.5 s.\n\n",
           DYN_MOVE_THETA4, DYN_MOVE_CIRCLE_T4);
    torque_table(&P);
    ida_table(&P);
    drift_table(&P);
    divergence_table(&P);
    return 0;
}
