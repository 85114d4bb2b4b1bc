/* test_plant_vector.c -- the plant's N_Vector operations (plant_vector.c) give the same bits
 * as SUNDIALS' serial module's own, for the coefficients ARKODE and CVODE use (h-scaled
 * Butcher weights, +-1, 0) and the special cases where the serial module changes its
 * formula (a = b, a = -b, a result aliasing an operand), on random data over 30 decades. */
#include <string.h>
#include <nvector/nvector_serial.h>
#include "tests/dynamics/tolerance.h"
#include "twin/plant_vector.h"

#define N 8
#define NVEC 4

static SUNContext ctx;
static unsigned seed = 2026u;

static double rnd(void)
{
    seed = seed * 1103515245u + 12345u;
    double u = (double)(seed >> 8) / 16777216.0;        /* [0, 1) */
    seed = seed * 1103515245u + 12345u;
    double e = -15.0 + 30.0 * (double)(seed >> 8) / 16777216.0;
    return (u - 0.5) * pow(10.0, e);
}

static void fill(N_Vector v)
{
    int i;
    for (i = 0; i < N; i++)
        NV_Ith_S(v, i) = rnd();
}

/* Same bits: memcmp, so -0 against +0 or a different NaN would fail too. */
static void assert_same(N_Vector a, N_Vector b)
{
    int i;
    for (i = 0; i < N; i++)
        if (memcmp(&NV_Ith_S(a, i), &NV_Ith_S(b, i), sizeof(double)) != 0)
            fail_msg("component %d: %.17g against the serial module's %.17g", i,
                     NV_Ith_S(a, i), NV_Ith_S(b, i));
}

static const double coef[] = {1.0, -1.0, 0.0, 2.5e-5, -5e-5, 1e-4, 8.333333333333333e-06,
                              3.3333333333333335e-05, 0.5, 3.0};
#define NCOEF (sizeof coef / sizeof coef[0])

static void test_ops_match_serial(void **state)
{
    N_Vector ref = N_VNew_Serial(N, ctx), mine, x[NVEC], z, zr;
    size_t a, b, k;
    int round, i;
    (void)state;
    assert_non_null(ref);
    assert_int_equal(N_VEnableFusedOps_Serial(ref, SUNTRUE), 0);
    assert_int_equal(plant_vector_ops(ref), 0);
    mine = ref; /* its clones carry the plant's operations */
    for (k = 0; k < NVEC; k++)
        x[k] = N_VClone(mine);
    z = N_VClone(mine);
    zr = N_VClone(mine);
    assert_ptr_not_equal(z->ops->nvlinearsum, N_VLinearSum_Serial);
    for (round = 0; round < 200; round++) {
        for (k = 0; k < NVEC; k++)
            fill(x[k]);
        for (a = 0; a < NCOEF; a++) {
            N_VScale(coef[a], x[0], z);
            N_VScale_Serial(coef[a], x[0], zr);
            assert_same(z, zr);
            N_VConst(coef[a], z);
            N_VConst_Serial(coef[a], zr);
            assert_same(z, zr);
            for (b = 0; b < NCOEF; b++) {
                double bb[3] = {coef[b], -coef[a], coef[a]}; /* general, a = -b, a = b */
                for (i = 0; i < 3; i++) {
                    N_VLinearSum(coef[a], x[0], bb[i], x[1], z);
                    N_VLinearSum_Serial(coef[a], x[0], bb[i], x[1], zr);
                    assert_same(z, zr);
                    /* in place: z = a z + b y and z = a x + b z */
                    N_VScale_Serial(1.0, x[2], z);
                    N_VScale_Serial(1.0, x[2], zr);
                    N_VLinearSum(coef[a], z, bb[i], x[1], z);
                    N_VLinearSum_Serial(coef[a], zr, bb[i], x[1], zr);
                    assert_same(z, zr);
                    N_VLinearSum(coef[a], x[0], bb[i], z, z);
                    N_VLinearSum_Serial(coef[a], x[0], bb[i], zr, zr);
                    assert_same(z, zr);
                }
            }
        }
        /* the Runge-Kutta stages and solution: 1 to 4 vectors, z apart or z = X[0] */
        for (k = 1; k <= NVEC; k++) {
            double c[NVEC];
            for (i = 0; i < (int)k; i++)
                c[i] = coef[(size_t)(round + 3 * i) % NCOEF];
            assert_int_equal(N_VLinearCombination(k, c, x, z), 0);
            assert_int_equal(N_VLinearCombination_Serial(k, c, x, zr), 0);
            assert_same(z, zr);
            N_VScale_Serial(1.0, x[0], zr);
            {
                N_Vector y[NVEC];
                memcpy(y, x, sizeof y);
                y[0] = zr;
                assert_int_equal(N_VLinearCombination_Serial(k, c, y, zr), 0);
                N_VScale_Serial(1.0, x[0], z);
                y[0] = z;
                assert_int_equal(N_VLinearCombination(k, c, y, z), 0);
            }
            assert_same(z, zr);
        }
        {
            double n1 = N_VWrmsNorm(x[0], x[1]), n2 = N_VWrmsNorm_Serial(x[0], x[1]);
            assert_memory_equal(&n1, &n2, sizeof n1);
        }
    }
    for (k = 0; k < NVEC; k++)
        N_VDestroy(x[k]);
    N_VDestroy(z);
    N_VDestroy(zr);
    N_VDestroy(ref);
}

static void test_refuses_no_vector(void **state)
{
    (void)state;
    assert_int_equal(plant_vector_ops(NULL), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ops_match_serial),
        cmocka_unit_test(test_refuses_no_vector),
    };
    int rc;
    if (SUNContext_Create(NULL, &ctx) != 0)
        return 1;
    rc = cmocka_run_group_tests(tests, NULL, NULL);
    SUNContext_Free(&ctx);
    return rc;
}
