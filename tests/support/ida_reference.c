/* ida_reference.c -- SUNDIALS IDA (6.4) on the index-1 formulation of ida_reference.h:
 * a 9-unknown dense DAE whose residual comes from the same generated kernel as
 * DynModel1/2 (generated/delta_dynmodel1.c), so model and reference solve one and the same DAE
 * and differ only in the integration. */
#include <stdlib.h>
#include <string.h>
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunlinsol/sunlinsol_dense.h>
#include "tests/support/ida_reference.h"
#include "generated/delta_dynmodel1.h"

#define NY 9

struct IdaReference {
    const RobotParameter *P;
    IdaJointFn joint;
    void *ctx;
    IdaReferenceConfig cfg;
    SUNContext sun;
    void *mem;
    N_Vector y, yp, id, atol;
    SUNMatrix A;
    SUNLinearSolver LS;
    double t;
    long residual_calls;
};

void ida_reference_config_default(IdaReferenceConfig *cfg)
{
    cfg->rtol = 1e-11;
    cfg->atol_p = 1e-12;
    cfg->alpha = 20.0;
    cfg->beta = 20.0;
    cfg->hmax = 0.0;
}

static int residual(sunrealtype t, N_Vector yy, N_Vector yd, N_Vector rr, void *user)
{
    IdaReference *r = user;
    double th[4], dth[4], ddth[4], stab[2];
    const double *y = N_VGetArrayPointer(yy), *yp = N_VGetArrayPointer(yd);
    double *F = N_VGetArrayPointer(rr);
    int i;

    r->residual_calls++;
    if (r->joint(r->ctx, t, th, dth, ddth))
        return 1; /* recoverable: IDA retries with a smaller step */
    stab[0] = r->cfg.alpha;
    stab[1] = r->cfg.beta;
    for (i = 0; i < 3; i++)
        F[i] = yp[i] - y[3 + i];
    delta_dynmodel1_residual(r->P, th, dth, ddth, y, y + 3, yp + 3, y + 6, stab, F + 3);
    return 0;
}

/* The consistent y' at the start: v, and p̈ of the same algebraic solve. */
static int start_values(IdaReference *r, double t0, const double p0[3], const double v0[3])
{
    double th[4], dth[4], ddth[4], *y = N_VGetArrayPointer(r->y);
    double *yp = N_VGetArrayPointer(r->yp);
    DynModelOutput o;
    int i;

    if (r->joint(r->ctx, t0, th, dth, ddth))
        return -1;
    if (dynmodel_evaluate(r->P, r->cfg.alpha, r->cfg.beta, th, dth, ddth, p0, v0, &o) != DYNMODEL_OK)
        return -1;
    for (i = 0; i < 3; i++) {
        y[i] = p0[i];
        y[3 + i] = v0[i];
        y[6 + i] = o.lambda[i];
        yp[i] = v0[i];
        yp[3 + i] = o.ddp[i];
        yp[6 + i] = 0.0;
    }
    return 0;
}

static void fill_vectors(IdaReference *r)
{
    double *id = N_VGetArrayPointer(r->id), *at = N_VGetArrayPointer(r->atol);
    int i;
    for (i = 0; i < 3; i++) {
        id[i] = id[3 + i] = 1.0;
        id[6 + i] = 0.0;
        at[i] = r->cfg.atol_p;
        at[3 + i] = r->cfg.atol_p; /* per second */
        at[6 + i] = r->cfg.atol_p * 1e3;
    }
}

/* λ is left out of the error test (IDASetSuppressAlg): as an algebraic unknown its
 * "local error" is only the Newton tolerance of the corrector, which does not shrink with
 * the step and would fail the test at any h; p and v carry the accuracy, and the output
 * re-solves λ exactly (ida_reference_advance). */
static int setup(IdaReference *r, double t0)
{
    r->mem = IDACreate(r->sun);
    if (!r->mem)
        return -1;
    if (IDAInit(r->mem, residual, t0, r->y, r->yp) != IDA_SUCCESS ||
        IDASVtolerances(r->mem, r->cfg.rtol, r->atol) != IDA_SUCCESS ||
        IDASetUserData(r->mem, r) != IDA_SUCCESS || IDASetId(r->mem, r->id) != IDA_SUCCESS ||
        IDASetSuppressAlg(r->mem, SUNTRUE) != IDA_SUCCESS ||
        IDASetMaxNumSteps(r->mem, 100000) != IDA_SUCCESS)
        return -1;
    if (r->cfg.hmax > 0.0 && IDASetMaxStep(r->mem, r->cfg.hmax) != IDA_SUCCESS)
        return -1;
    r->A = SUNDenseMatrix(NY, NY, r->sun);
    if (!r->A)
        return -1;
    r->LS = SUNLinSol_Dense(r->y, r->A, r->sun);
    if (!r->LS || IDASetLinearSolver(r->mem, r->LS, r->A) != IDA_SUCCESS)
        return -1;
    return 0;
}

IdaReference *ida_reference_create(const RobotParameter *P, IdaJointFn joint, void *ctx,
                                   double t0, const double p0[3], const double v0[3],
                                   const IdaReferenceConfig *cfg)
{
    IdaReference *r = calloc(1, sizeof(*r));
    if (!r)
        return NULL;
    r->P = P;
    r->joint = joint;
    r->ctx = ctx;
    r->cfg = *cfg;
    r->t = t0;
    if (SUNContext_Create(NULL, &r->sun) != 0) {
        free(r);
        return NULL;
    }
    r->y = N_VNew_Serial(NY, r->sun);
    r->yp = N_VNew_Serial(NY, r->sun);
    r->id = N_VNew_Serial(NY, r->sun);
    r->atol = N_VNew_Serial(NY, r->sun);
    if (!r->y || !r->yp || !r->id || !r->atol || start_values(r, t0, p0, v0) != 0) {
        ida_reference_destroy(r);
        return NULL;
    }
    fill_vectors(r);
    if (setup(r, t0) != 0) {
        ida_reference_destroy(r);
        return NULL;
    }
    return r;
}

int ida_reference_advance(IdaReference *r, double tout, DynModelOutput *out, double p[3],
                          double v[3])
{
    double th[4], dth[4], ddth[4], tret = r->t;
    const double *y;
    DynModelOutput o;
    DynModelStatus st;
    int flag = IDASolve(r->mem, tout, &tret, r->y, r->yp, IDA_NORMAL);

    if (flag < 0)
        return flag;
    r->t = tret;
    y = N_VGetArrayPointer(r->y);
    if (p)
        memcpy(p, y, 3 * sizeof(double));
    if (v)
        memcpy(v, y + 3, 3 * sizeof(double));
    if (!out)
        return 0;
    /* The algebraic variables of the interpolated state, solved exactly at tout. */
    if (r->joint(r->ctx, tret, th, dth, ddth))
        return (int)DYNMODEL_BAD_INPUT;
    st = dynmodel_evaluate(r->P, r->cfg.alpha, r->cfg.beta, th, dth, ddth, y, y + 3, &o);
    if (st != DYNMODEL_OK)
        return (int)st;
    *out = o;
    return 0;
}

long ida_reference_steps(const IdaReference *r)
{
    long n = 0;
    IDAGetNumSteps(r->mem, &n);
    return n;
}

long ida_reference_residual_calls(const IdaReference *r)
{
    return r->residual_calls;
}

void ida_reference_destroy(IdaReference *r)
{
    if (!r)
        return;
    if (r->mem)
        IDAFree(&r->mem);
    if (r->LS)
        SUNLinSolFree(r->LS);
    if (r->A)
        SUNMatDestroy(r->A);
    if (r->y)
        N_VDestroy(r->y);
    if (r->yp)
        N_VDestroy(r->yp);
    if (r->id)
        N_VDestroy(r->id);
    if (r->atol)
        N_VDestroy(r->atol);
    SUNContext_Free(&r->sun);
    free(r);
}
