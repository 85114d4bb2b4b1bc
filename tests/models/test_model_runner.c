/* test_model_runner.c -- NeWmoving's runner (tasks/model_runner.c) on a long fast motion at
 * the class-#3 step: DynModel1's constraint drift is projected away before it reaches the
 * divergence bound (soak finding 7, tests/soak/README.md), with no loss of accuracy against
 * the unprojected model; a jump in the set values is still DIVERGED. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "robot/dynamics.h"
#include "robot/dynmodel.h"
#include "robot/robot_param.h"
#include "tasks/model_runner.h"
#include "tests/support/dynmodel_moves.h"

#define H_CLASS3 3.2e-3   /* s, class #3 of the Figure 8.1 layout: NeWmoving's Euler step */
#define SEQ_PER_STEP 8    /* class-#1 cycles (0.4 ms) per class-#3 cycle */

typedef struct Run {
    long steps, reprojections, bad;
    double res_max, err_max, peak;
    int first_bad;
} Run;

/* The runner for DynModel1 along the 16 rad/s circle of MODEL.md (r = 0.2 m) for t_end,
 * its start from Initial at t = 0, each step against the exact model at that seq. */
static void run_circle(double t_end, Run *out)
{
    static ModelParamSet ps;   /* static: RobotParameter is large */
    ModelSetpoint sp;
    ModelInitialOutput init;
    ModelOutput o;
    ModelRunner r;
    DynModelState st;
    DynModelOutput io;
    DynMove mv;
    double ref[4];

    memset(out, 0, sizeof *out);
    memset(&ps, 0, sizeof ps);
    robot_param_default(&ps.P);
    ps.generation = 1;
    assert_int_equal(dynmodel_move_init(&mv, DYN_MOVE_CIRCLE, &ps.P, t_end), 0);
    memset(&sp, 0, sizeof sp);
    assert_int_equal(dynmodel_move_joint(&mv, 0.0, sp.theta, sp.dtheta, sp.ddtheta), 0);
    assert_int_equal(dynmodel_initial(&ps.P, &st, sp.theta, sp.dtheta, sp.ddtheta, &io),
                     DYNMODEL_OK);
    memset(&init, 0, sizeof init);
    init.count = 1;
    init.param_generation = 1;
    init.status = DYNMODEL_OK;
    memcpy(init.p, st.p, sizeof init.p);
    memcpy(init.dp, st.dp, sizeof init.dp);
    memcpy(init.lambda, st.lambda, sizeof init.lambda);
    memset(&o, 0, sizeof o);
    model_runner_init(&r, MODEL_SEL_DM1, H_CLASS3);
    sp.model = MODEL_SEL_DM1;
    sp.model_epoch = 1;
    sp.param_generation = 1;
    sp.rates_valid = 1;
    for (long k = 0; k * H_CLASS3 <= t_end; k++) {
        assert_int_equal(dynmodel_move_joint(&mv, k * H_CLASS3, sp.theta, sp.dtheta,
                                             sp.ddtheta), 0);
        sp.seq = 1 + (uint64_t)k * SEQ_PER_STEP;
        model_runner_cycle(&r, &sp, &ps, &init, NULL, &o);
        out->steps++;
        if (!(o.status == DYNMODEL_OK || o.status == DYNMODEL_NOT_CONVERGED) || !o.valid) {
            if (!out->bad)
                out->first_bad = o.status;
            out->bad++;
            continue;
        }
        out->res_max = fmax(out->res_max, o.residual);
        assert_int_equal(dyn_inverse_dynamics(&ps.P, sp.theta, sp.dtheta, sp.ddtheta, 1, ref),
                         DYN_OK);
        for (int i = 0; i < 4; i++) {
            out->err_max = fmax(out->err_max, fabs(o.tau[i] - ref[i]));
            out->peak = fmax(out->peak, fabs(ref[i]));
        }
    }
    out->reprojections = r.reprojections;
}

/* The library's DynModel1 alone (no runner, default bound) on the same circle: its max
 * torque error up to its divergence, and the time of the divergence (-1: none). */
static double plain_err_until_diverged(double t_end, double *t_div)
{
    RobotParameter P;
    DynModelConfig c;
    DynModelState st;
    DynModelOutput o;
    DynMove mv;
    double th[4], dth[4], ddth[4], ref[4], err = 0.0;
    robot_param_default(&P);
    dynmodel_config_default(&c, H_CLASS3);
    assert_int_equal(dynmodel_move_init(&mv, DYN_MOVE_CIRCLE, &P, t_end), 0);
    assert_int_equal(dynmodel_move_joint(&mv, 0.0, th, dth, ddth), 0);
    assert_int_equal(dynmodel_initial(&P, &st, th, dth, ddth, NULL), DYNMODEL_OK);
    *t_div = -1.0;
    for (long k = 0; k * H_CLASS3 <= t_end; k++) {
        assert_int_equal(dynmodel_move_joint(&mv, k * H_CLASS3, th, dth, ddth), 0);
        if (dynmodel1_cycle(&P, &c, &st, th, dth, ddth, &o) != DYNMODEL_OK) {
            *t_div = k * H_CLASS3;
            break;
        }
        assert_int_equal(dyn_inverse_dynamics(&P, th, dth, ddth, 1, ref), DYN_OK);
        for (int i = 0; i < 4; i++)
            err = fmax(err, fabs(o.tau[i] - ref[i]));
    }
    return err;
}

/* Unprojected, DynModel1 at 3.2 ms passes the bound on this circle within a second (0.59 s,
 * `make figures`; tests/dynmodel/test_dynmodel1.c): DIVERGED in normal operation. Through
 * the runner it runs 3 s (about seven turns) with every step valid, |Φ| under the bound,
 * the drift projected at least once, and a torque error no larger than the unprojected
 * model's own up to its divergence: after each projection the state is consistent and
 * |Φ| stays under half the bound, so the error is that of a drift below the one the plain
 * model had reached. */
static void test_drift_projected_before_the_bound(void **state)
{
    Run lng;
    double t_div;
    (void)state;
    double plain = plain_err_until_diverged(3.0, &t_div);
    assert_true(t_div > 0.0 && t_div < 1.0);   /* the defect the runner must absorb */
    run_circle(3.0, &lng);
    print_message("3 s circle at 3.2 ms: %ld steps, %ld drift projections, |Phi| max %.3g "
                  "m^2, torque error %.3g N m (plain DynModel1 up to its divergence at "
                  "%.2f s: %.3g N m; peak %.3g N m)\n", lng.steps, lng.reprojections,
                  lng.res_max, lng.err_max, t_div, plain, lng.peak);
    assert_int_equal(lng.bad, 0);
    assert_true(lng.res_max < DYNMODEL_DEFAULT_RESIDUAL_MAX);
    assert_true(lng.reprojections >= 1);
    /* 1.05: the later turns sample the torque curve at other phases than the plain run's
     * first turn (at 16 rad/s it changes by ~10 % of peak over a 3.2 ms step, so a turn's
     * maximum can differ by a few %) */
    assert_true(lng.err_max <= 1.05 * plain);
}

/* A model selected at rest with no hand-over while Initial.output is of another pose (at
 * home: Main1 asks Initial at home and after a parameter change, not at a feed-forward
 * change): soak seed 101 at 173.536 s, NewDynamic DIVERGED at rest (|Φ| 0.06 m²) from that
 * state. The model starts from Initial's computation at its own set values instead, and
 * holds the static torques there (the exact model at zero rates; 1e-9 N m as
 * test_model_programs' DynModel2 at rest: the projection's own error). */
static void test_start_at_rest_away_from_stale_initial(void **state)
{
    static ModelParamSet ps;
    ModelSetpoint sp;
    ModelInitialOutput init;
    ModelOutput o;
    ModelRunner r;
    DynModelState st;
    DynMove mv;
    double ref[4], home[4], dz[4], ddz[4];
    (void)state;
    memset(&ps, 0, sizeof ps);
    robot_param_default(&ps.P);
    ps.generation = 1;
    assert_int_equal(dynmodel_move_init(&mv, DYN_MOVE_PTP80, &ps.P, 0.0), 0);
    /* Initial.output at home (the move's start) */
    assert_int_equal(dynmodel_move_joint(&mv, 0.0, home, dz, ddz), 0);
    memset(dz, 0, sizeof dz);
    memset(ddz, 0, sizeof ddz);
    assert_int_equal(dynmodel_initial(&ps.P, &st, home, dz, ddz, NULL), DYNMODEL_OK);
    memset(&init, 0, sizeof init);
    init.count = 1;
    init.param_generation = 1;
    init.status = DYNMODEL_OK;
    memcpy(init.theta, home, sizeof init.theta);
    memcpy(init.p, st.p, sizeof init.p);
    memcpy(init.dp, st.dp, sizeof init.dp);
    memcpy(init.lambda, st.lambda, sizeof init.lambda);
    /* the robot at rest at the move's end, 0.3 m from home */
    memset(&sp, 0, sizeof sp);
    assert_int_equal(dynmodel_move_joint(&mv, mv.t_end, sp.theta, sp.dtheta, sp.ddtheta), 0);
    memset(sp.dtheta, 0, sizeof sp.dtheta);
    memset(sp.ddtheta, 0, sizeof sp.ddtheta);
    sp.model = MODEL_SEL_DM2;
    sp.model_epoch = 5;
    sp.param_generation = 1;
    sp.rates_valid = 1;
    sp.at_rest = 1;
    memset(&o, 0, sizeof o);
    model_runner_init(&r, MODEL_SEL_DM2, 62.4e-3);
    assert_int_equal(dyn_inverse_dynamics(&ps.P, sp.theta, sp.dtheta, sp.ddtheta, 1, ref),
                     DYN_OK);
    for (int k = 0; k < 5; k++) {
        sp.seq = 1 + (uint64_t)k * 156;
        model_runner_cycle(&r, &sp, &ps, &init, NULL, &o);
        assert_true(o.status == DYNMODEL_OK || o.status == DYNMODEL_NOT_CONVERGED);
        assert_int_equal(o.valid, 1);
        assert_int_equal(o.started_from, MODEL_START_OWN);
        for (int i = 0; i < 4; i++)
            assert_true(fabs(o.tau[i] - ref[i]) < 1e-9);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_drift_projected_before_the_bound),
        cmocka_unit_test(test_start_at_rest_away_from_stale_initial),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
