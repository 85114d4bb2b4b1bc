/* NewDynamic.c -- the PLC program of dynamic model 2 (thesis 8.2, Figure 8.1: class #5,
 * 62.4 ms): DynModel2 (Euler with projection, CONITER / CONTOL) on each snapshot of
 * Main1.setpoint, torques published in NewDynamic.output with the seq they belong to. */
#include "tasks/model_programs.h"

#include "tasks/model_program.h"

static ModelProgram dm2 = {.out_name = MODEL_PV_DM2, .other_name = MODEL_PV_DM1,
                           .which = MODEL_SEL_DM2};

static int dm2_init(PlcContext *ctx, void *user)
{
    return model_program_init(ctx, user);
}

static void dm2_cyclic(PlcContext *ctx, void *user)
{
    model_program_cyclic(ctx, user);
}

const PlcProgram newdynamic_program = {"NewDynamic", dm2_init, dm2_cyclic, NULL, &dm2};
