/* plant_vector.c -- the plant's per-step N_Vector operations (linear sum and combination,
 * scale, constant, weighted RMS norm) for SUNDIALS' serial vector, with the arithmetic of
 * the serial module's own: every result the same bits, in fewer instructions. */
#include <math.h>
#include <nvector/nvector_serial.h>
#include "twin/plant_vector.h"

static void vscale(sunrealtype c, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    sunindextype i, n = NV_LENGTH_S(z);
    /* c = 1 (a copy) and c = -1 are exact, so one formula serves the serial module's
     * special cases */
    for (i = 0; i < n; i++)
        zd[i] = c * xd[i];
}

static void vconst(sunrealtype c, N_Vector z)
{
    sunrealtype *zd = NV_DATA_S(z);
    sunindextype i, n = NV_LENGTH_S(z);
    for (i = 0; i < n; i++)
        zd[i] = c;
}

/* z = a x + b y. The serial module's special cases with a or b = +-1 equal this formula
 * exactly (1 x = x, -1 x = -x, addition commutes); its two others round differently and
 * are kept: a = b is a (x + y), a = -b is a (x - y). */
static void vlinearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    sunrealtype *zd = NV_DATA_S(z);
    sunindextype i, n = NV_LENGTH_S(z);
    int unit = a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0;
    if (!unit && a == b) {
        for (i = 0; i < n; i++)
            zd[i] = a * (xd[i] + yd[i]);
    } else if (!unit && a == -b) {
        for (i = 0; i < n; i++)
            zd[i] = a * (xd[i] - yd[i]);
    } else {
        for (i = 0; i < n; i++)
            zd[i] = a * xd[i] + b * yd[i];
    }
}

/* z = sum c_k X_k, accumulated in k order; one vector is a scale, two a linear sum (as the
 * serial module delegates them). z may be X_0. */
static int vlinearcombination(int nvec, sunrealtype *c, N_Vector *X, N_Vector z)
{
    sunrealtype *zd = NV_DATA_S(z);
    sunindextype i, n = NV_LENGTH_S(z);
    int k;
    if (nvec < 1)
        return -1;
    if (nvec == 1) {
        vscale(c[0], X[0], z);
        return 0;
    }
    if (nvec == 2) {
        vlinearsum(c[0], X[0], c[1], X[1], z);
        return 0;
    }
    if (!(X[0] == z && c[0] == 1.0)) {
        const sunrealtype *xd = NV_DATA_S(X[0]);
        for (i = 0; i < n; i++)
            zd[i] = c[0] * xd[i];
    }
    for (k = 1; k < nvec; k++) {
        const sunrealtype *xd = NV_DATA_S(X[k]);
        for (i = 0; i < n; i++)
            zd[i] += c[k] * xd[i];
    }
    return 0;
}

static sunrealtype vwrmsnorm(N_Vector x, N_Vector w)
{
    const sunrealtype *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
    sunindextype i, n = NV_LENGTH_S(x);
    sunrealtype sum = 0.0;
    for (i = 0; i < n; i++) {
        sunrealtype p = xd[i] * wd[i];
        sum += p * p;
    }
    return sqrt(sum / (sunrealtype)n);
}

int plant_vector_ops(N_Vector v)
{
    if (!v || !v->ops || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL)
        return -1;
    v->ops->nvscale = vscale;
    v->ops->nvconst = vconst;
    v->ops->nvlinearsum = vlinearsum;
    v->ops->nvlinearcombination = vlinearcombination;
    v->ops->nvwrmsnorm = vwrmsnorm;
    return 0;
}
