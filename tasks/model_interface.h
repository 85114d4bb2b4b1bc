/* model_interface.h -- the process variables between Main1 (class #1) and the model programs
 * Jacobian1, Initial (class #1), NeWmoving (DynModel1, class #3) and NewDynamic (DynModel2,
 * class #5) of thesis 8.2, their PlcType descriptors (model_interface.c), and the few library
 * calls Main1 makes into them. Plain C99 structs; units SI, arm side unless said motor side.
 *
 * Who produces what (a variable is produced by the class whose program declares it):
 *   Main1.param       Main1     class #1  ModelParamSet: the controller's RobotParameter + generation
 *   Main1.setpoint    Main1     class #1  ModelSetpoint: one class-#1 cycle's set values, one seq
 *                                         (θ̇, θ̈ completed in place by Jacobian1, same cycle)
 *   Initial.request   Main1     class #1  ModelInitialRequest: "compute a consistent state at θ"
 *   Initial.output    Initial   class #1  ModelInitialOutput
 *   Jacobian1.output  Jacobian1 class #1  ModelJacobianOutput: status of the rates of one seq
 *   NeWmoving.output  NeWmoving class #3  ModelOutput
 *   NewDynamic.output NewDynamic class #5 ModelOutput
 * Consistency: a STRUCT variable is handed over whole at its producer's cycle end and latched
 * whole at the consumer's cycle start (plc_runtime/README.md, "Consistent copy"), so a model
 * that reads Main1.setpoint sees θ, θ̇, θ̈ of one seq, never a mix; the seq it computed from
 * travels back in ModelOutput.seq, and Main1 aligns it with the set position of that same seq
 * (tasks/delay_align.h, thesis 12.2). */
#ifndef MODEL_INTERFACE_H
#define MODEL_INTERFACE_H

#include <stdint.h>
#include "plc_runtime/plc_types.h"
#include "robot/robot_param.h"

#define MODEL_AXES 4

/* Process-variable names. */
#define MODEL_PV_PARAM "Main1.param"
#define MODEL_PV_SETPOINT "Main1.setpoint"
#define MODEL_PV_INITIAL_REQUEST "Initial.request"
#define MODEL_PV_INITIAL_OUTPUT "Initial.output"
#define MODEL_PV_JACOBIAN "Jacobian1.output"
#define MODEL_PV_DM1 "NeWmoving.output"
#define MODEL_PV_DM2 "NewDynamic.output"

/* The feed-forward source Main1 asks for (7.1/7.2, 9.5, 12.3). ENUM ModelFfSource. */
typedef enum ModelFfSource {
    MODEL_FF_NONE = 0,   /* torque_load = 0 */
    MODEL_FF_PARAM = 1,  /* the drive's parameter feed-forward of 9.5 (Fig. 6.4), no model */
    MODEL_FF_DM = 2,     /* the dynamic model of ModelSetpoint.model (DynModel1 or 2) */
    MODEL_FF_EXACT = 3   /* the closed-form exact model (robot/dynamics.h), in class #1 */
} ModelFfSource;

/* Which dynamic model runs (7.1: model 1 while moving / above switchspeed, model 2 at rest
 * away from home / below switchspeed, none at home). ENUM ModelSelect. A model that is not
 * selected idles: it publishes active = 0, no torques, and keeps its last state for the
 * hand-over. */
typedef enum ModelSelect {
    MODEL_SEL_NONE = 0,
    MODEL_SEL_DM1 = 1,   /* NeWmoving, class #3 */
    MODEL_SEL_DM2 = 2    /* NewDynamic, class #5 */
} ModelSelect;

/* Main1.param: the controller's parameter set. generation changes (Main1 increments it)
 * whenever a validated set is applied (between cycles, at rest); the models then restart
 * from Initial.output computed with that generation. */
typedef struct ModelParamSet {
    uint32_t generation;      /* 1, 2, ...; 0: no set applied yet */
    uint32_t reserved;
    RobotParameter P;         /* as robot_param_validate accepted it */
} ModelParamSet;

/* Main1.setpoint: published by class #1 every cycle (seq + 1 each cycle). */
typedef struct ModelSetpoint {
    uint64_t seq;             /* 1, 2, ... per class-#1 cycle; 0: nothing published yet */
    int64_t t_ns;             /* ns, plc_cycle_start_ns of the class-#1 cycle that made it */
    double theta[MODEL_AXES];   /* rad, arm side: the set position of the axes */
    double dtheta[MODEL_AXES];  /* rad/s    (filled by Jacobian1 when rates_valid was 0) */
    double ddtheta[MODEL_AXES]; /* rad/s²   (idem) */
    double p[3];              /* m, plate centre set value in {R} */
    double dp[3];             /* m/s */
    double ddp[3];            /* m/s² */
    int32_t ff_source;        /* ModelFfSource Main1 uses now */
    int32_t model;            /* ModelSelect: which dynamic model should run now */
    uint32_t model_epoch;     /* +1 at every change of `model`: a (re)start and hand-over */
    uint32_t param_generation;/* ModelParamSet.generation the set values belong to */
    uint8_t at_rest;          /* 1: set values constant, θ̇ = θ̈ = 0 */
    uint8_t rates_valid;      /* 1: dtheta, ddtheta hold this seq's rates (Main1 or Jacobian1) */
    uint8_t reserved[6];
} ModelSetpoint;

/* Jacobian1.output: the result of completing Main1.setpoint's rates of seq. */
typedef struct ModelJacobianOutput {
    uint64_t seq;             /* the setpoint seq these rates belong to */
    int32_t status;           /* KinStatus (0 = OK); on an error the rates are zero */
    int32_t reserved;
} ModelJacobianOutput;

/* Initial.request (Main1): a new count asks Initial for a consistent state at theta with
 * zero rates (at home, after a model switch without a hand-over, after a parameter change). */
typedef struct ModelInitialRequest {
    uint32_t count;           /* +1 per request */
    uint32_t reserved;
    double theta[MODEL_AXES]; /* rad, arm side: the rest pose */
} ModelInitialRequest;

/* Initial.output: answered in the same class-#1 cycle as the request. */
typedef struct ModelInitialOutput {
    uint32_t count;           /* = the request's count it answers */
    uint32_t param_generation;/* the parameter set it was computed with */
    int32_t status;           /* DynModelStatus: 0 = OK, else the state below is zero */
    int32_t reserved;
    double theta[MODEL_AXES]; /* rad, the pose */
    double p[3];              /* m */
    double dp[3];             /* m/s (0 at rest) */
    double lambda[3];         /* N/m */
    double tau[MODEL_AXES];   /* N m, motor side: the static torques at that pose */
} ModelInitialOutput;

/* NeWmoving.output / NewDynamic.output. */
typedef struct ModelOutput {
    uint64_t seq;             /* setpoint seq the torques were computed from; 0: none yet */
    int64_t t_ns;             /* that setpoint's t_ns */
    double tau[MODEL_AXES];   /* N m, motor side; zero unless valid */
    double residual;          /* m², |Φ| at the state the torques came from */
    /* The model's state after this step, for the other model's start (8.2): p, ṗ belong to
     * the next set value (seq + the model's cycle in class-#1 cycles), λ to seq. */
    double p[3];              /* m */
    double dp[3];             /* m/s */
    double lambda[3];         /* N/m */
    int32_t status;           /* DynModelStatus of the last step */
    int32_t iterations;       /* DynModel2: Newton iterations of the last step */
    uint32_t model_epoch;     /* ModelSetpoint.model_epoch it ran under */
    uint32_t param_generation;/* the parameter set it used */
    uint32_t steps;           /* steps since its (re)start */
    uint8_t active;           /* 1: selected and running */
    uint8_t valid;            /* 1: tau may be used as feed-forward */
    uint8_t diverged;         /* 1: DIVERGED (sticky until the next restart) */
    uint8_t started_from;     /* ModelStart: where the state of this run came from */
    uint8_t reserved[4];
    int64_t cycle_ns;         /* ns: the configured cycle of the class the model runs in
                                 (Main1's delay compensation, 12.2); 0 before its first cycle */
} ModelOutput;

/* ModelOutput.started_from. */
typedef enum ModelStart {
    MODEL_START_NONE = 0,
    MODEL_START_INITIAL = 1,  /* Initial.output */
    MODEL_START_HANDOVER = 2, /* the other model's p, ṗ, λ (8.2) */
    MODEL_START_OWN = 3       /* Initial's computation (dynmodel_initial) made by the model
                                 at its first seq: Initial.output was of another pose */
} ModelStart;

/* The descriptors (static, model_interface.c). */
extern const PlcType model_type_ff_source, model_type_select;
extern const PlcType model_type_param_set, model_type_setpoint, model_type_jacobian_output,
    model_type_initial_request, model_type_initial_output, model_type_output;

/* Jacobian1 as a library call (tasks/Jacobian1.c): θ̇, θ̈ [4] from the plate's ṗ, p̈ at p
 * (kin_joint_velocity / kin_joint_acceleration), θ̇4, θ̈4 are taken as given (the 4th axis
 * is commanded in joint space). Main1 may call it itself (then set rates_valid = 1 and the
 * Jacobian1 program leaves the set values alone). Returns a KinStatus (0 = OK); on an error
 * dtheta[0..2], ddtheta[0..2] are zero. */
int jacobian1_rates(const RobotParameter *P, const double p[3], const double dp[3],
                    const double ddp[3], double dtheta[MODEL_AXES], double ddtheta[MODEL_AXES]);

#endif
