/* test_experiments.c -- the chapter-9 experiments (twin/experiments/exper.h) on the
 * default plant and on the mismatched example plants: each recovers the plant's true value
 * (read from the plant file only for the comparison) within a tolerance argued from how the
 * experiment measures. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "twin/experiments/exper.h"

static ExperSetup setup_for(const char *plant)
{
    ExperSetup s;
    ParseError err;
    char text[PARSE_ERROR_TEXT_MAX];
    if (drive_params_load("twin/acopos.params", &s.dp, &err) != 0)
        fail_msg("%s", parse_error_text(&err, text, sizeof text));
    plant_params_default(&s.pp);
    if (plant && plant_params_load(plant, &s.pp, &err) != 0)
        fail_msg("%s", parse_error_text(&err, text, sizeof text));
    robot_param_default(&s.ctrl);
    return s;
}

static const char *const plants[] = {NULL, "twin/examples/plant-kt3.params",
                                     "twin/examples/plant-payload.params"};

static void expect(const ExperResult *r, const char *key, double rel_tol, const char *plant)
{
    double m = exper_measured(r, key), t = exper_true(r, key);
    printf("  %-14s %-22s measured %-10.6g true %-10.6g (%+.2f %%)\n", r->experiment, key, m, t,
           100 * (m - t) / t);
    if (!(fabs(m - t) <= rel_tol * fabs(t)))
        fail_msg("%s on %s: %s = %g, the plant's %g (tolerance %g %%)", r->experiment,
                 plant ? plant : "default", key, m, t, 100 * rel_tol);
}

static void run(const char *name, const char *plant, ExperResult *r)
{
    static ExperSetup s;
    s = setup_for(plant);
    if (exper_run(name, &s, r) != 0)
        fail_msg("%s on %s: %s", name, plant ? plant : "default", r->why);
}

/* 9.1: the band of torque_load that leaves the arm at rest is found to 3.4e-5 N m per edge
 * (3 counts in 100 ms, balance_trial); the 1 kg weight shifts its middle by ~0.05/f N m, so
 * the factor is good to ~0.2 %: 1 % allowed. The holding torque is the factor times the
 * unloaded middle: the same 1 %. With the kt3 plant it must find the 3 (thesis 10.1). */
static void test_torque_constant(void **state)
{
    (void)state;
    static ExperResult r;
    for (size_t i = 0; i < 3; i++) {
        run("torque-constant", plants[i], &r);
        expect(&r, "torque_constant_factor", 0.01, plants[i]);
        expect(&r, "holding_torque", 0.01, plants[i]);
    }
    run("torque-constant", plants[1], &r);
    assert_true(fabs(exper_measured(&r, "torque_constant_factor") - 3.0) < 0.03);
}

/* 9.2: the mean drive torque over windows of +-0.5 motor rad at six slow speeds (4..15 rad/s),
 * up and down, and a least-squares line to zero speed. Each pass scatters by +-0.002 N m (the
 * speed loop turns the resolver's count noise, one count in 200 us = 0.48 rad/s, into torque
 * ripple that a window does not average out exactly), with a bias of about +0.001 N m seen on
 * every plant: the intercept lands within ~2 % of 0.17 N m: 3 % allowed (the
 * issue: "within a few per cent"). Gravity (0.137 N m), the mean of the same passes: 2 %. */
static void test_coulomb(void **state)
{
    (void)state;
    static ExperResult r;
    for (size_t i = 0; i < 3; i++) {
        run("coulomb", plants[i], &r);
        expect(&r, "FrictionCoulomb", 0.03, plants[i]);
        expect(&r, "tau_g", 0.02, plants[i]);
    }
}

/* 9.3: tau_sp = (down - up)/2 - tau_c, from four up/down pairs at each speed. The Coulomb
 * fit's error (up to 3 % of 0.17 = 0.005 N m) carries into both. The pairs' own scatter was
 * measured (12 pairs on the three plants, two integrators): sd 0.0033 N m at 200 rad/s and
 * 0.0099 N m at 400 rad/s, so the mean of four scatters by 0.0017 and 0.005 N m. Three of
 * those plus the fit's error: 0.010 N m of 0.155 (6 %) and 0.020 N m of 0.265 (8 %). */
static void test_speed_friction(void **state)
{
    (void)state;
    static ExperResult r;
    for (size_t i = 0; i < 3; i++) {
        run("speed-friction", plants[i], &r);
        expect(&r, "tau_sp1", 0.06, plants[i]);
        expect(&r, "tau_sp2", 0.08, plants[i]);
    }
}

/* 9.4.1: the mean drive torque of the acceleration phases against the torque the plant
 * needed along the same reference: the drive follows with the acceleration feed-forward, so
 * they agree to the loop's small transient: 2 % ("within a few per cent"). The inertia fit
 * J = sum a y / sum a^2 keeps the centrifugal torque of the whole robot (1/2 dM11/dtheta
 * theta_dot^2, up to 0.6 N m at 400 rad/s, unmodelled by eq. 50) and M11's variation over the
 * sweep: 5 %. */
static void test_acceleration(void **state)
{
    (void)state;
    static ExperResult r;
    for (size_t i = 0; i < 3; i++) {
        run("acceleration", plants[i], &r);
        expect(&r, "torque_acc1", 0.02, plants[i]);
        expect(&r, "inertia", 0.05, plants[i]);
        /* The payload plant needs 7.76 N m at acc2: with the feedback's share the drive sits
         * at its 8 N m torque_max, and its torque reads the limit, as a real drive's would. */
        if (i == 2)
            assert_true(fabs(exper_measured(&r, "torque_acc2") + 8.0) < 1e-9);
        else
            expect(&r, "torque_acc2", 0.02, plants[i]);
    }
}

/* Issue 8, "what must be shown": the 80 m/s^2 move's axis 1 with the exact model as
 * torque_load: the drive's torque matches the plant's needed torque (rms within 3 %, the
 * rms of the difference under 15 % of the rms: current lag, 400 us set-value steps, resolver
 * noise) and the lag error is at least 5x smaller than without feed-forward. The kt3 plant
 * after 9.1's correction is the same axis; the payload plant's model is not exact (0.25 kg
 * unknown): there the torque still matches (the feedback adds what the model lacks) and the
 * lag ratio is only asked to show a gain (> 2). */
static void test_feedforward(void **state)
{
    (void)state;
    static ExperResult r;
    for (size_t i = 0; i < 3; i++) {
        run("feedforward", plants[i], &r);
        expect(&r, "torque_rms", 0.03, plants[i]);
        double ratio = exper_figure(&r, "lag_ratio");
        printf("  feedforward lag ratio %.2f, torque rms error %.4f N m\n", ratio,
               exper_figure(&r, "torque_rms_error"));
        assert_true(ratio >= (i == 2 ? 2.0 : 5.0));
        assert_true(exper_figure(&r, "torque_rms_error") < 0.15 * exper_measured(&r, "torque_rms"));
    }
}

/* 9.4.2: rms torque of the two moves with the engineer's one-axis model as torque_load
 * against the plant's needed torque along the same reference: 3 % (the drive follows; the
 * loop adds what the model lacks on the payload plant); the peaks 5 % (a single sample
 * carries the current lag and the resolver's speed noise). */
static void test_varying_acceleration(void **state)
{
    (void)state;
    static ExperResult r;
    for (size_t i = 0; i < 3; i++) {
        run("varying-acceleration", plants[i], &r);
        expect(&r, "torque_rms1", 0.03, plants[i]);
        expect(&r, "torque_rms2", 0.03, plants[i]);
        expect(&r, "torque_peak1", 0.05, plants[i]);
        expect(&r, "torque_peak2", 0.05, plants[i]);
    }
}

/* 9.5: the step seen by the resolver against the true angle: the final value within one
 * count (9.6e-5 rad: the counter floors) of the true one, the rise time within two bus
 * cycles. */
static void test_step(void **state)
{
    (void)state;
    static ExperResult r;
    run("step", NULL, &r);
    double q = 6.283185307179586 / 65536;
    assert_true(fabs(exper_measured(&r, "final") - exper_true(&r, "final")) <= q);
    assert_true(fabs(exper_measured(&r, "rise_time") - exper_true(&r, "rise_time")) <= 8e-4);
    assert_true(fabs(exper_true(&r, "final") - 0.0009) <= q);
}

/* identify: the least-squares friction law through twelve speeds (4..400 rad/s) at once: the
 * Coulomb level within 2 % (the line's intercept now rests on the fast passes too), the
 * speed-dependent torques within 6 % and 8 % (as 9.3: the measured scatter of the fast
 * pairs); the inertia from the oscillation about theta = 0, where the centrifugal torque and
 * friction are orthogonal to the acceleration: 2 % (what is left is the speed loop's torque
 * ripple over 10 periods). */
static void test_identify(void **state)
{
    (void)state;
    static ExperResult r;
    for (size_t i = 0; i < 3; i++) {
        run("identify", plants[i], &r);
        expect(&r, "torque_constant_factor", 0.01, plants[i]);
        expect(&r, "FrictionCoulomb", 0.02, plants[i]);
        expect(&r, "FrictionTorque1", 0.06, plants[i]);
        expect(&r, "FrictionTorque2", 0.08, plants[i]);
        expect(&r, "inertia", 0.02, plants[i]);
    }
}

/* The twin is deterministic, so is an experiment: two runs give the same numbers bit for bit. */
static void test_deterministic(void **state)
{
    (void)state;
    static ExperResult a, b;
    run("step", plants[1], &a);
    run("step", plants[1], &b);
    assert_int_equal(a.n, b.n);
    assert_memory_equal(a.measured, b.measured, sizeof a.measured);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torque_constant), cmocka_unit_test(test_coulomb),
        cmocka_unit_test(test_speed_friction), cmocka_unit_test(test_acceleration),
        cmocka_unit_test(test_feedforward), cmocka_unit_test(test_varying_acceleration),
        cmocka_unit_test(test_step), cmocka_unit_test(test_identify),
        cmocka_unit_test(test_deterministic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
