/* model_runner.h -- the cyclic core shared by NeWmoving (DynModel1, class #3) and NewDynamic
 * (DynModel2, class #5): one model step on a consistent snapshot of Main1.setpoint, the
 * (re)start from the other model's state (8.2) or from Initial.output, and the published
 * ModelOutput. No PLC calls here (the programs do those), so the tests can drive it too. */
#ifndef MODEL_RUNNER_H
#define MODEL_RUNNER_H

#include "robot/dynmodel.h"
#include "tasks/model_interface.h"

/* DynModel1 integrates p, ṗ by explicit Euler at the class-#3 step with no stabilisation:
 * its constraint residual drifts, to first order in h and linearly in time in motion (at
 * 3.2 ms on the 16 rad/s circle it passes the divergence bound DYNMODEL_DEFAULT_RESIDUAL_MAX
 * = 0.05 m² after 0.59 s, `make figures`; the soak's circle jogs and long motions got
 * there in normal operation). Past half the bound the next step projects the state onto
 * the set values first (DynModel2's projection, CONITER / CONTOL, the path of a start, so
 * the worst-case cycle is the one already measured), and the drift starts again from
 * |Φ| < CONTOL; a jump in the set values (more than half the bound in one step) is still
 * DIVERGED. The thesis moves stay below it with DynModel1 alone (PTP at 80 m/s²:
 * 0.018 m²). */
#define MODEL_DM1_REPROJECT_M2 (0.5 * DYNMODEL_DEFAULT_RESIDUAL_MAX)

typedef struct ModelRunner {
    int which;              /* MODEL_SEL_DM1 or MODEL_SEL_DM2 */
    DynModelConfig cfg;     /* h = the class's cycle time */
    DynModelState st;
    int running;            /* a run is in progress under epoch / param_generation */
    uint32_t epoch, param_generation;
    uint64_t last_seq;      /* setpoint seq of the last step */
    int project_first;      /* DynModel1: the next step projects the state first (the
                             * start, or the drift past MODEL_DM1_REPROJECT_M2) */
    uint32_t reprojections; /* DynModel1: drift projections in this run */
    uint8_t started_from;   /* ModelStart of this run */
    DynModelStatus reported;/* last status raised to the failure channel (edges only) */
} ModelRunner;

void model_runner_init(ModelRunner *r, int which, double h);

/* Events of one cycle the program reports (plc_fail / plc_log). */
typedef enum ModelEvent {
    MODEL_EV_NONE = 0,
    MODEL_EV_STARTED,       /* a run started (out->started_from says from what) */
    MODEL_EV_FAILED,        /* a status other than OK appeared (edge; NOT_CONVERGED: a warning) */
    MODEL_EV_NO_START       /* selected, but no hand-over and no matching Initial.output */
} ModelEvent;

/* One cycle. sp: the snapshot of Main1.setpoint; ps: Main1.param; init: Initial.output;
 * other: the other model's last output. Writes *out completely (never a NaN: on any status
 * but OK / NOT_CONVERGED tau is zero and valid = 0). Returns the event to report. */
ModelEvent model_runner_cycle(ModelRunner *r, const ModelSetpoint *sp, const ModelParamSet *ps,
                              const ModelInitialOutput *init, const ModelOutput *other,
                              ModelOutput *out);

#endif
