/* model_program.h -- the PLC side shared by NeWmoving and NewDynamic: the process variables
 * a dynamic-model program reads (Main1.param, Main1.setpoint, Initial.output, the other
 * model's output) and publishes (its own output), and the reporting of its events. */
#ifndef MODEL_PROGRAM_H
#define MODEL_PROGRAM_H

#include "plc_runtime/plc_api.h"
#include "tasks/model_runner.h"

typedef struct ModelProgram {
    const char *out_name;    /* MODEL_PV_DM1 or MODEL_PV_DM2 */
    const char *other_name;  /* the other model's output */
    int which;               /* MODEL_SEL_DM1 / MODEL_SEL_DM2 */
    ModelRunner runner;
    int pv_param, pv_setpoint, pv_initial, pv_other, pv_out;
    const ModelParamSet *param;
    const ModelSetpoint *setpoint;
    const ModelInitialOutput *initial;
    const ModelOutput *other;   /* NULL until the other model's program declared it */
    ModelOutput *out;
} ModelProgram;

/* init: declares out_name, finds Main1.param, Main1.setpoint, Initial.output (class #1,
 * declared before: init runs class #1 first); the other output may come later (cycle). */
int model_program_init(PlcContext *ctx, ModelProgram *m);
void model_program_cyclic(PlcContext *ctx, ModelProgram *m);

#endif
