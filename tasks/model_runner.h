/* model_runner.h -- the cyclic core shared by NeWmoving (DynModel1, class #3) and NewDynamic
 * (DynModel2, class #5): one model step on a consistent snapshot of Main1.setpoint, the
 * (re)start from the other model's state (8.2) or from Initial.output, and the published
 * ModelOutput. No PLC calls here (the programs do those), so the tests can drive it too. */
#ifndef MODEL_RUNNER_H
#define MODEL_RUNNER_H

#include "robot/dynmodel.h"
#include "tasks/model_interface.h"

typedef struct ModelRunner {
    int which;              /* MODEL_SEL_DM1 or MODEL_SEL_DM2 */
    DynModelConfig cfg;     /* h = the class's cycle time */
    DynModelState st;
    int running;            /* a run is in progress under epoch / param_generation */
    uint32_t epoch, param_generation;
    uint64_t last_seq;      /* setpoint seq of the last step */
    int project_first;      /* DynModel1: the first step projects the started state */
    uint8_t started_from;   /* ModelStart of this run */
    DynModelStatus reported;/* last status raised to the failure channel (edges only) */
} ModelRunner;

void model_runner_init(ModelRunner *r, int which, double h);

/* Events of one cycle the program reports (plc_fail / plc_log). */
typedef enum ModelEvent {
    MODEL_EV_NONE = 0,
    MODEL_EV_STARTED,       /* a run started (out->started_from says from what) */
    MODEL_EV_FAILED,        /* a status other than OK / NOT_CONVERGED appeared (edge) */
    MODEL_EV_NO_START       /* selected, but no hand-over and no matching Initial.output */
} ModelEvent;

/* One cycle. sp: the snapshot of Main1.setpoint; ps: Main1.param; init: Initial.output;
 * other: the other model's last output. Writes *out completely (never a NaN: on any status
 * but OK / NOT_CONVERGED tau is zero and valid = 0). Returns the event to report. */
ModelEvent model_runner_cycle(ModelRunner *r, const ModelSetpoint *sp, const ModelParamSet *ps,
                              const ModelInitialOutput *init, const ModelOutput *other,
                              ModelOutput *out);

#endif
