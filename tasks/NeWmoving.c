/* NeWmoving.c -- the PLC program of dynamic model 1 (thesis 8.2, Figure 8.1: class #3,
 * 3.2 ms): DynModel1 (explicit Euler, robot/dynmodel.h) on each snapshot of Main1.setpoint,
 * torques published in NeWmoving.output with the seq they belong to. */
#include "tasks/model_programs.h"

#include "tasks/model_program.h"

static ModelProgram dm1 = {.out_name = MODEL_PV_DM1, .other_name = MODEL_PV_DM2,
                           .which = MODEL_SEL_DM1};

static int dm1_init(PlcContext *ctx, void *user)
{
    return model_program_init(ctx, user);
}

static void dm1_cyclic(PlcContext *ctx, void *user)
{
    model_program_cyclic(ctx, user);
}

const PlcProgram newmoving_program = {"NeWmoving", dm1_init, dm1_cyclic, NULL, &dm1};
