/* test_path_workspace.c -- STATE_CHECK_WORKSPACE over a whole path (robot/path_workspace.h):
 * the reference moves pass and every point of them is checked, a budget bounds the work of
 * a call, an end point outside the cylinder and a sampled point outside the arm limits are
 * named (point, time, arm), the circle is held to the cylinder at every sample, bad input. */
#include "tests/path/path_check.h"
#include "tests/support/reference.h"
#include "robot/path_workspace.h"

static PathSegment ptp(const double p0[3], const double p1[3], double acc)
{
    PathSegment seg;
    seg.kind = PATH_KIND_PTP;
    assert_status(path_ptp_init(&seg.u.ptp, p0, p1, acc), PATH_OK);
    return seg;
}

/* Thesis chapter 5: tf = sqrt(10·d·√3 / (3·Acc)); the sampler gives ceil(tf/dt) + 1 rows,
 * and the check adds the two end points of the line. */
static long long ptp_points(const double p0[3], const double p1[3], double acc, double dt)
{
    double tf = sqrt(10.0 * dist3(p0, p1) * sqrt(3.0) / (3.0 * acc));
    return (long long)ceil(tf / dt) + 1 + 2;
}

static PathWsStatus run_all(PathWsCheck *c, long long budget)
{
    PathWsStatus st;
    while ((st = path_ws_run(c, budget)) == PATH_WS_PENDING)
        ;
    return st;
}

static void test_reference_moves_pass(void **state)
{
    RobotParameter P;
    PathWsCheck c;
    PathSegment s1, s2;
    double home[3];
    (void)state;
    robot_param_default(&P);
    assert_int_equal(ref_home(&P, home), 0);
    s1 = ptp(home, ref_target1, REF_ACC1_MPS2);
    s2 = ptp(home, ref_target2, REF_ACC2_MPS2);

    assert_int_equal(path_ws_begin(&c, &P, &s1, REF_CYCLE_S), PATH_WS_PENDING);
    assert_int_equal(run_all(&c, 1000), PATH_WS_OK);
    assert_int_equal(c.checked, ptp_points(home, ref_target1, REF_ACC1_MPS2, REF_CYCLE_S));
    assert_int_equal(c.fail.where, PATH_WS_NONE);

    assert_int_equal(path_ws_begin(&c, &P, &s2, REF_CYCLE_S), PATH_WS_PENDING);
    assert_int_equal(run_all(&c, 1000), PATH_WS_OK);
    assert_int_equal(c.checked, ptp_points(home, ref_target2, REF_ACC2_MPS2, REF_CYCLE_S));
}

/* A call checks at most `budget` points; the check ends after points/budget calls plus
 * the one that finds the sampler exhausted. */
static void test_budget_bounds_the_work_of_a_call(void **state)
{
    static const long long budgets[] = {1, 7, 1000};
    RobotParameter P;
    PathWsCheck c;
    PathSegment seg;
    double home[3];
    long long want, calls, before;
    size_t i;
    PathWsStatus st;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(ref_home(&P, home), 0);
    seg = ptp(home, ref_target1, REF_ACC1_MPS2);
    want = ptp_points(home, ref_target1, REF_ACC1_MPS2, REF_CYCLE_S);
    for (i = 0; i < sizeof budgets / sizeof budgets[0]; i++) {
        assert_int_equal(path_ws_begin(&c, &P, &seg, REF_CYCLE_S), PATH_WS_PENDING);
        calls = 0;
        do {
            before = c.checked;
            st = path_ws_run(&c, budgets[i]);
            calls++;
            assert_true(c.checked - before <= budgets[i]);
        } while (st == PATH_WS_PENDING);
        assert_int_equal(st, PATH_WS_OK);
        assert_int_equal(c.checked, want);
        assert_true(calls <= want / budgets[i] + 2);
    }
}

static void test_end_points_outside_the_cylinder(void **state)
{
    const double out_radius[3] = {0.5, -0.7, 0.0}, above[3] = {0.0, -0.55, 0.0};
    RobotParameter P;
    PathWsCheck c;
    PathSegment seg;
    double home[3];
    (void)state;
    robot_param_default(&P);
    assert_int_equal(ref_home(&P, home), 0);

    /* 0.5 m from the axis against WorkspaceRadius 0.45 m: the end point, at tf. */
    seg = ptp(home, out_radius, REF_ACC1_MPS2);
    assert_int_equal(path_ws_begin(&c, &P, &seg, REF_CYCLE_S), PATH_WS_PENDING);
    assert_int_equal(run_all(&c, 1000), PATH_WS_FAILED);
    assert_int_equal(c.fail.where, PATH_WS_END);
    assert_int_equal(c.fail.reason, KIN_OUTSIDE_WORKSPACE);
    assert_int_equal(c.fail.arm, 0);
    assert_true(memcmp(c.fail.p, out_radius, sizeof out_radius) == 0);
    assert_true(c.fail.t == seg.u.ptp.tf);
    assert_int_equal(c.checked, 2);

    /* y = -0.55 m above WorkspaceYMax = -0.6 m: the start point, first of all. */
    seg = ptp(above, ref_target1, REF_ACC1_MPS2);
    assert_int_equal(path_ws_begin(&c, &P, &seg, REF_CYCLE_S), PATH_WS_PENDING);
    assert_int_equal(run_all(&c, 1000), PATH_WS_FAILED);
    assert_int_equal(c.fail.where, PATH_WS_START);
    assert_int_equal(c.fail.reason, KIN_OUTSIDE_WORKSPACE);
    assert_true(c.fail.t == 0.0 && c.fail.p[1] == -0.55);
    assert_int_equal(c.checked, 1);
}

/* Reachability within the arm limits is not convex: in a cylinder wider than the default
 * set (not one the validator accepts), a line between two points reachable within the
 * limits leaves them on the way. The check names the first sampled point whose inverse
 * kinematics is outside [ThetaMin, ThetaMax], with its arm. */
static void test_sampled_point_outside_the_limits(void **state)
{
    const double p0[3] = {0.52, -0.48, 0.18}, p1[3] = {-0.43, -0.61, 0.14};
    RobotParameter P;
    PathWsCheck c;
    PathSegment seg;
    PathSampler smp;
    PathSample s;
    double th[3];
    KinInfo info = {0};
    long long k = 0, first = -1;
    (void)state;
    robot_param_default(&P);
    P.WorkspaceRadius = 0.8;
    P.WorkspaceYMin = -1.1;
    P.WorkspaceYMax = -0.3;
    assert_int_equal(kin_inverse(&P, p0, th, NULL), KIN_OK);
    assert_int_equal(kin_inverse(&P, p1, th, NULL), KIN_OK);
    seg = ptp(p0, p1, REF_ACC1_MPS2);
    assert_status(path_sampler_init(&smp, &seg, REF_CYCLE_S), PATH_OK);
    for (; first < 0 && path_sampler_next(&smp, &s); k++)
        if (kin_inverse(&P, s.p, th, &info) != KIN_OK)
            first = k;
    assert_true(first > 0); /* the premise: some inner point leaves the limits */

    assert_int_equal(path_ws_begin(&c, &P, &seg, REF_CYCLE_S), PATH_WS_PENDING);
    assert_int_equal(run_all(&c, 1000), PATH_WS_FAILED);
    assert_int_equal(c.fail.where, PATH_WS_SAMPLE);
    assert_int_equal(c.fail.reason, KIN_OUTSIDE_LIMITS);
    assert_int_equal(c.fail.arm, info.arm);
    assert_true(c.fail.arm >= 1 && c.fail.arm <= 3);
    assert_true(c.fail.t == s.t && memcmp(c.fail.p, s.p, sizeof s.p) == 0);
    assert_int_equal(c.checked, 2 + first + 1);
    assert_int_equal(kin_inverse_raw(&P, c.fail.p, th, NULL), KIN_OK);
    assert_true(th[c.fail.arm - 1] < P.ThetaMin || th[c.fail.arm - 1] > P.ThetaMax);
}

/* Not a line: the cylinder test at every sample. The reference circle (radius 0.2 m)
 * passes in the default cylinder (0.45 m) and fails at its first point, (0, -0.7, 0.2),
 * in one of radius 0.15 m. */
static void test_circle_held_to_the_cylinder(void **state)
{
    RobotParameter P;
    PathWsCheck c;
    PathSegment seg;
    (void)state;
    robot_param_default(&P);
    seg.kind = PATH_KIND_CIRCLE_JOG;
    assert_status(path_circle_jog_init(&seg.u.circle, ref_circle_centre, REF_CIRCLE_RADIUS_M,
                                       0.0, 0.0, REF_CIRCLE_SPEED_RADPS,
                                       REF_CIRCLE_ACC_RADPS2, PATH_PROFILE_CUBIC),
                  PATH_OK);
    assert_int_equal(path_ws_begin(&c, &P, &seg, REF_CYCLE_S), PATH_WS_PENDING);
    assert_int_equal(run_all(&c, 1000), PATH_WS_OK);
    assert_int_equal(c.checked, path_sampler_count(&c.smp));

    P.WorkspaceRadius = 0.15;
    assert_int_equal(path_ws_begin(&c, &P, &seg, REF_CYCLE_S), PATH_WS_PENDING);
    assert_int_equal(run_all(&c, 1000), PATH_WS_FAILED);
    assert_int_equal(c.fail.where, PATH_WS_SAMPLE);
    assert_int_equal(c.fail.reason, KIN_OUTSIDE_WORKSPACE);
    assert_true(c.fail.t == 0.0);
    assert_close(c.fail.p[0], 0.0, EPS);
    assert_close(c.fail.p[1], -0.7, EPS);
    assert_close(c.fail.p[2], REF_CIRCLE_RADIUS_M, EPS);
}

static void test_done_answers_the_same_again(void **state)
{
    const double out_radius[3] = {0.5, -0.7, 0.0};
    RobotParameter P;
    PathWsCheck c;
    PathSegment seg;
    double home[3];
    (void)state;
    robot_param_default(&P);
    assert_int_equal(ref_home(&P, home), 0);
    seg = ptp(home, out_radius, REF_ACC1_MPS2);
    assert_int_equal(path_ws_begin(&c, &P, &seg, REF_CYCLE_S), PATH_WS_PENDING);
    assert_int_equal(run_all(&c, 1), PATH_WS_FAILED);
    assert_int_equal(path_ws_run(&c, 1000), PATH_WS_FAILED);
    assert_int_equal(c.checked, 2);
    seg = ptp(home, ref_target1, REF_ACC1_MPS2);
    assert_int_equal(path_ws_begin(&c, &P, &seg, REF_CYCLE_S), PATH_WS_PENDING);
    assert_int_equal(run_all(&c, 1000), PATH_WS_OK);
    assert_int_equal(path_ws_run(&c, 1), PATH_WS_OK);
}

/* A refused begin leaves *c untouched; nothing is checked. */
static void test_bad_input(void **state)
{
    RobotParameter P;
    PathWsCheck c, zero;
    PathSegment seg, bad;
    double home[3];
    (void)state;
    robot_param_default(&P);
    assert_int_equal(ref_home(&P, home), 0);
    seg = ptp(home, ref_target1, REF_ACC1_MPS2);
    bad = seg;
    bad.kind = (PathKind)7;
    fill_marker(&c, sizeof c);
    assert_int_equal(path_ws_begin(NULL, &P, &seg, REF_CYCLE_S), PATH_WS_BAD_INPUT);
    assert_int_equal(path_ws_begin(&c, NULL, &seg, REF_CYCLE_S), PATH_WS_BAD_INPUT);
    assert_int_equal(path_ws_begin(&c, &P, NULL, REF_CYCLE_S), PATH_WS_BAD_INPUT);
    assert_int_equal(path_ws_begin(&c, &P, &bad, REF_CYCLE_S), PATH_WS_BAD_INPUT);
    assert_int_equal(path_ws_begin(&c, &P, &seg, 0.0), PATH_WS_BAD_INPUT);
    assert_int_equal(path_ws_begin(&c, &P, &seg, NAN), PATH_WS_BAD_INPUT);
    assert_true(is_marker(&c, sizeof c));

    memset(&zero, 0, sizeof zero); /* never begun */
    assert_int_equal(path_ws_run(&zero, 10), PATH_WS_BAD_INPUT);
    assert_int_equal(path_ws_run(NULL, 10), PATH_WS_BAD_INPUT);
    assert_int_equal(path_ws_begin(&c, &P, &seg, REF_CYCLE_S), PATH_WS_PENDING);
    assert_int_equal(path_ws_run(&c, 0), PATH_WS_BAD_INPUT);
    assert_int_equal(path_ws_run(&c, -1), PATH_WS_BAD_INPUT);
    assert_int_equal(c.checked, 0);
    assert_string_equal(path_ws_status_str(PATH_WS_BAD_INPUT), "bad input");
    assert_string_equal(path_ws_status_str((PathWsStatus)99), "unknown status");
}

/* One point: home passes both tests; a point outside the cylinder fails only the cylinder
 * test when asked for it (it is reachable: 0.46 m at the default's mid height). */
static void test_single_point(void **state)
{
    const double wide[3] = {0.46, -0.75, 0.0};
    RobotParameter P;
    double home[3];
    int arm = -1;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(ref_home(&P, home), 0);
    assert_int_equal(path_ws_point(&P, home, 1, &arm), KIN_OK);
    assert_int_equal(arm, 0);
    assert_int_equal(path_ws_point(&P, wide, 1, &arm), KIN_OUTSIDE_WORKSPACE);
    assert_int_equal(arm, 0);
    assert_int_equal(path_ws_point(&P, wide, 0, &arm), KIN_OK);
}

/* Both answers for p, cylinder and not: the fast test's status and arm are kin_inverse's
 * (path_ws_point), always. Returns 1 when the fast test needed kin_inverse. */
static int same_answer(PathWsFast *f, const RobotParameter *P, const double p[3])
{
    int used = 0;
    for (int cyl = 0; cyl < 2; cyl++) {
        int arm_s = -1, arm_f = -1, ik = -1;
        KinStatus slow = path_ws_point(P, p, cyl, &arm_s);
        KinStatus fast = path_ws_point_fast(f, p, cyl, &arm_f, &ik);
        if (slow != fast || arm_s != arm_f)
            fail_msg("(%.17g, %.17g, %.17g) cylinder %d: kin_inverse %d arm %d, fast %d arm %d",
                     p[0], p[1], p[2], cyl, slow, arm_s, fast, arm_f);
        used |= ik;
    }
    return used;
}

/* The fast point test (no atan2 / asin) gives kin_inverse's answer: on 20,000 points around
 * the workspace for the default set, for narrow limits (many points near a limit) and for
 * limits outside [-pi, pi] (the fast test unusable: every point to kin_inverse); on points
 * placed at a limit (FK of theta = ThetaMax + d, d from -1e-6 to 1e-6 rad), where the ones
 * within ~1e-9 rad must go to kin_inverse. And it decides nearly all points of the workspace
 * itself (< 2 % to kin_inverse for the default set), which is the cost path_ws_run's budget
 * is made for (path_workspace.h). */
static void test_fast_test_is_kin_inverse(void **state)
{
    static const double margins[] = {-1e-6, -1e-8, -1e-10, -1e-12, 0.0, 1e-12, 1e-10, 1e-8, 1e-6};
    RobotParameter sets[3];
    (void)state;
    robot_param_default(&sets[0]);
    sets[1] = sets[0];
    sets[1].ThetaMin = -0.2;   /* rad: a narrow range, most of the box near or over a limit */
    sets[1].ThetaMax = 0.9;
    sets[2] = sets[0];
    sets[2].ThetaMin = -4.0;   /* below -pi: the circular test would not be the interval */
    for (int k = 0; k < 3; k++) {
        const RobotParameter *P = &sets[k];
        PathWsFast f;
        unsigned long long x = 12345;
        long long ok = 0, ik_ok = 0;
        path_ws_fast_init(&f, P);
        assert_int_equal(f.usable, k != 2);
        for (int n = 0; n < 20000; n++) {
            double p[3], r[3];
            for (int i = 0; i < 3; i++) {   /* LCG (Knuth MMIX): deterministic */
                x = x * 6364136223846793005ULL + 1442695040888963407ULL;
                r[i] = (double)(x >> 11) / 9007199254740992.0;
            }
            p[0] = -0.6 + 1.2 * r[0];   /* m: the cylinder (r 0.45 m) and around it */
            p[1] = -1.1 + 0.6 * r[1];
            p[2] = -0.6 + 1.2 * r[2];
            int arm, used = same_answer(&f, P, p);
            if (path_ws_point(P, p, 0, &arm) == KIN_OK) {
                ok++;
                ik_ok += used;
            }
        }
        assert_true(ok > 1000);
        if (k == 0)
            assert_true(ik_ok * 50 < ok);
        if (k == 2)
            assert_int_equal(ik_ok, ok);
        for (size_t m = 0; m < sizeof margins / sizeof margins[0]; m++) {
            double th[3] = {P->ThetaMax + margins[m], 0.3, 0.4}, p[3];
            if (k == 2)
                th[0] = 1.0 + margins[m];   /* not a limit here: just agreement */
            assert_int_equal(kin_forward(P, th, p, NULL), KIN_OK);
            int used = same_answer(&f, P, p);
            if (k != 2 && fabs(margins[m]) <= 1e-10)
                assert_int_equal(used, 1);   /* within the margin: kin_inverse decides */
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_moves_pass),
        cmocka_unit_test(test_budget_bounds_the_work_of_a_call),
        cmocka_unit_test(test_end_points_outside_the_cylinder),
        cmocka_unit_test(test_sampled_point_outside_the_limits),
        cmocka_unit_test(test_circle_held_to_the_cylinder),
        cmocka_unit_test(test_done_answers_the_same_again),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_single_point),
        cmocka_unit_test(test_fast_test_is_kin_inverse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
