/* test_demo_param_ff.c -- the 160 m/s^2 move of 9.6.2 with the drive's parameter feed-forward
 * (Fig. 6.4 with the 9.5 values, `plc demo thesis-160 --ff param`) against none: the error
 * falls by the factor the physics predicts. The prediction comes from MODEL.md alone, along
 * the commanded path: the torque the robot needs (inverse dynamics with friction) and the part
 * of it the four Fig. 6.4 terms and the constant torque_load leave over. For a linear loop
 * the position error is the loop's answer to the torque it was not given, so the error ratio
 * follows the ratio of those torques. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "robot/dynamics.h"
#include "robot/kinematics.h"
#include "robot/path.h"
#include "robot/robot_param.h"
#include "tests/support/cli_run.h"

#define T_BUS 4e-4
/* MODEL.md's test vector (vectors/model-vectors.json): the motor torque of axes 1-3 at home
 * at rest, N m: 9.5's torque_load, "the theoretically calculated torque at angle zero". */
#define HOME_TORQUE_NM (-0.13682917545109494)

static char plc[512];
static char out[1 << 15];

/* The number after "key": (index i of an array). */
static double num(const char *key, int i)
{
    return cli_json_number(out, key, i);
}

typedef struct Figures {
    double max_e, rms_e, rms_ff[3];
} Figures;

static Figures demo(const char *ff)
{
    char cmd[256];
    snprintf(cmd, sizeof cmd, "demo thesis-160 --ff %s", ff);
    int rc = cli_run(plc, cmd, out, sizeof out);
    printf("plc %s\n%s", cmd, out);
    if (rc != 0 || !strstr(out, "\"reached\": true"))
        fail_msg("plc %s: exit %d\n%s", cmd, rc, out);
    Figures f = {num("max_pos_error_m", 0), num("rms_pos_error_m", 0), {0, 0, 0}};
    for (int i = 0; i < 3; i++)
        f.rms_ff[i] = num("rms_ff_error_nm", i);
    return f;
}

/* Along home -> (0.3, -0.8, 0) at 160 m/s^2 (MODEL.md's quintic, the path Main1 commands),
 * every bus cycle: rms of the needed torque (what none leaves over) and of the needed torque
 * minus the 9.5 feed-forward, per axis, from MODEL.md's parameters:
 *   torque_load = the home torque, kv_torque = FrictionTorque1 / FrictionSpeed1,
 *   torque_pos / neg = +-FrictionCoulomb, inertia = what axis i alone accelerates at home
 *   ((tau(ddtheta = e_i) - tau(0)) / r). */
static void predict(double rms_need[3], double rms_left[3])
{
    RobotParameter P;
    robot_param_default(&P);
    const double r = P.GearRatio, z[4] = {0, 0, 0, 0};
    double J[3], t0[4], home[3], target[3] = {0.3, -0.8, 0.0};
    assert_int_equal(dyn_inverse_dynamics(&P, z, z, z, 0, t0), DYN_OK);
    for (int i = 0; i < 3; i++) {
        double e[4] = {0, 0, 0, 0}, t1[4];
        e[i] = 1.0;
        assert_int_equal(dyn_inverse_dynamics(&P, z, z, e, 0, t1), DYN_OK);
        J[i] = (t1[i] - t0[i]) / r;
    }
    assert_int_equal(kin_forward(&P, z, home, NULL), KIN_OK);
    PathPtp m;
    assert_int_equal(path_ptp_init(&m, home, target, 160.0), PATH_OK);
    double d = 0, tf;
    for (int k = 0; k < 3; k++)
        d += (target[k] - home[k]) * (target[k] - home[k]);
    assert_int_equal(path_ptp_end_time(sqrt(d), 160.0, &tf), PATH_OK);
    double s_need[3] = {0, 0, 0}, s_left[3] = {0, 0, 0};
    long n = 0;
    for (long j = 0; j * T_BUS <= tf; j++, n++) {
        PathSample s;
        double th[4] = {0, 0, 0, 0}, dth[4] = {0, 0, 0, 0}, ddth[4] = {0, 0, 0, 0}, need[4];
        assert_int_equal(path_ptp_eval(&m, j * T_BUS, &s), PATH_OK);
        assert_int_equal(kin_joint_acceleration(&P, s.p, s.v, s.a, th, dth, ddth, NULL), KIN_OK);
        assert_int_equal(dyn_inverse_dynamics(&P, th, dth, ddth, 1, need), DYN_OK);
        for (int i = 0; i < 3; i++) {
            double w = r * dth[i], a = r * ddth[i];
            double ff = HOME_TORQUE_NM + P.FrictionTorque1 / P.FrictionSpeed1 * w + J[i] * a +
                        (w > 0 ? P.FrictionCoulomb : w < 0 ? -P.FrictionCoulomb : 0.0);
            s_need[i] += need[i] * need[i];
            s_left[i] += (need[i] - ff) * (need[i] - ff);
        }
    }
    for (int i = 0; i < 3; i++) {
        rms_need[i] = sqrt(s_need[i] / (double)n);
        rms_left[i] = sqrt(s_left[i] / (double)n);
    }
}

static double pooled(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

static void test_param_reduces_the_error(void **state)
{
    (void)state;
    double need[3], left[3];
    predict(need, left);
    double R = pooled(need) / pooled(left);
    printf("predicted: rms torque needed %.3f %.3f %.3f N m, left by the param feed-forward "
           "%.3f %.3f %.3f N m: factor %.2f\n", need[0], need[1], need[2], left[0], left[1],
           left[2], R);
    Figures none = demo("none"), param = demo("param");
    /* The drives' feed-forward is the one predicted: rms_ff_error is torque_feed (Fig. 6.4's
     * output) against the plant's need, the same difference measured in the loop. 10 %: the
     * drive differentiates s_set by backward differences (its a_feed is half a position
     * sample late: at the 160 move's jerk, ~2 % of the inertial torque), the demo the need by
     * central differences, against the analytic rates here. */
    for (int i = 0; i < 3; i++) {
        if (fabs(param.rms_ff[i] - left[i]) > 0.1 * left[i] ||
            fabs(none.rms_ff[i] - need[i]) > 0.1 * need[i])
            fail_msg("axis %d: rms_ff_error none %g (predicted %g), param %g (predicted %g)",
                     i + 1, none.rms_ff[i], need[i], param.rms_ff[i], left[i]);
    }
    /* The error falls with the torque left over: R = 3.4 with MODEL.md's parameters. The
     * measured ratio is the loop's, whose response weights the residual's spectrum (the
     * inertial torque is smooth, the Coulomb steps at a speed reversal are not) and whose TCP
     * error weights the axes through the Jacobian: within a factor 1.5 of R. A feed-forward
     * that lost its inertia term (the largest share) leaves R ~ 1 and fails. */
    double measured = none.rms_e / param.rms_e;
    printf("rms position error none %.3g m, param %.3g m: x%.2f (max %.3g / %.3g m: x%.2f)\n",
           none.rms_e, param.rms_e, measured, none.max_e, param.max_e, none.max_e / param.max_e);
    assert_true(R > 3.0);
    assert_true(measured >= R / 1.5);
    /* The peak is one instant of the same response (the end of the acceleration phase): at
     * least 2x, R / 1.5 rounded down. */
    assert_true(none.max_e >= 2.0 * param.max_e);
}

static int setup(void **state)
{
    (void)state;
    return cli_binary("plc", plc, sizeof plc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_param_reduces_the_error),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
