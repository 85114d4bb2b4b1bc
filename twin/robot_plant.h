/* robot_plant.h -- the simulated robot of the digital twin: the reduced model
 * M_theta(theta) ddtheta + b(theta, dtheta) = tau_arm - friction of robot/dynamics.h,
 * integrated by SUNDIALS CVODE with the motor currents held, with stick-slip Coulomb
 * friction, holding brakes and end stops (root finding). Allocates only in plant_create. */
#ifndef ROBOT_PLANT_H
#define ROBOT_PLANT_H

#include "common/parse_error.h"
#include "robot/robot_param.h"

#define PLANT_AXES 4

/* Axis 4 has no joint limit in the parameter set; the plant stops it at +-2 pi rad (arm
 * side, one turn each way from 0: the cable and hose loop of a tool axis). */
#define PLANT_THETA4_LIMIT 6.283185307179586

/* The integrator (robot_plant.c, "Solver choice"). Both are SUNDIALS and share the model,
 * the modes and the events (root finding). */
typedef enum PlantIntegrator {
    PLANT_ERK = 0,  /* ARKODE ERKStep, Kutta's 3rd-order Runge-Kutta, one fixed step per
                     * call of <= PLANT_ERK_H: the twin's (the inputs jump every 50 us) */
    PLANT_CVODE = 1 /* CVODE Adams at rtol (a re-start at every input jump): the reference
                     * for convergence tests, PLANT_REFERENCE_RTOL and tighter */
} PlantIntegrator;

#define PLANT_ERK_H 50e-6            /* s: the ERK's longest step (one current-loop sample) */
#define PLANT_CVODE_RTOL 1e-9        /* CVODE's default rtol (atol rtol/10 rad, rtol x 10 rad/s) */
#define PLANT_REFERENCE_RTOL 1e-12   /* the tight reference of the convergence tests */

typedef struct PlantParams {
    RobotParameter robot;              /* the true robot (params/ file format and validator) */
    double torque_constant[PLANT_AXES]; /* N m/A: the motors' true constants (x3 mismatch of 10.1) */
    double brake_torque[PLANT_AXES];   /* N m, motor side: holding torque of the brakes */
    PlantIntegrator integrator;        /* [solver] integrator = erk | cvode */
    double rtol;                       /* [solver] rtol, CVODE only: in [1e-13, 1e-6] */
} PlantParams;

typedef enum PlantStatus {
    PLANT_OK = 0,
    PLANT_END_STOP = 1,  /* an axis reached its end stop during this step (*axis says which) */
    PLANT_SOLVER = 2,    /* CVODE failed or the model left its range (4th-axis shaft length,
                          * singular pose): the robot stands at its pose before the call */
    PLANT_BAD_INPUT = 3  /* NULL, a non-finite current, dt not in (0, PLANT_DT_MAX] */
} PlantStatus;

#define PLANT_DT_MAX 0.01 /* s: one call integrates at most this long (bounded work) */

/* Counters since plant_create, for tests and benchmarks. */
typedef struct PlantStats {
    long steps;            /* plant_step calls that returned OK or END_STOP */
    long frozen_steps;     /* of those, steps with every axis at rest (no integration) */
    long rhs_evals;        /* right-hand side evaluations (CVODE's and the plant's own) */
    long solver_steps;     /* the integrator's internal steps */
    long max_solver_steps; /* the most internal steps of one integration (bounded work) */
    long solver_resets;    /* re-starts (ERKStepReset / CVodeReInit): input jumps, events */
    long stick_events;     /* an axis came to rest (slip -> stick) */
    long slip_events;      /* an axis at rest broke loose or turned round at zero speed */
    long end_stop_hits;    /* an axis hit an end stop */
} PlantStats;

/* MODEL.md's robot (robot_param_default), torque constants PLANT_DEFAULT_TORQUE_CONSTANT,
 * brakes PLANT_DEFAULT_BRAKE_TORQUE (axes 1-3) and PLANT_DEFAULT_BRAKE_TORQUE4, the
 * integrator PLANT_ERK (rtol PLANT_CVODE_RTOL for a switch to CVODE). */
#define PLANT_DEFAULT_TORQUE_CONSTANT 0.6 /* N m/A, = the drives' default (acopos.params) */
#define PLANT_DEFAULT_BRAKE_TORQUE 3.0    /* N m motor side: 10x gravity (~0.25 N m, 2 kg payload) */
#define PLANT_DEFAULT_BRAKE_TORQUE4 1.0   /* N m motor side */
void plant_params_default(PlantParams *pp);

/* Checks the robot part (robot_param_validate), the motors: TorqueConstant in
 * (0, 100] N m/A, BrakeTorque in [0, 1000] N m, and the solver (a known integrator, rtol
 * in [1e-13, 1e-6]). Returns 0 or -1 with *err naming the field ([motors]
 * TorqueConstantN / BrakeTorqueN, [solver] integrator / rtol). */
int plant_params_validate(const PlantParams *pp, ParseError *err);

/* Reads the plant file over a copy of *pp: the robot parameter file's sections (params/)
 * plus [motors] TorqueConstant1..4, BrakeTorque1..4 and [solver] integrator, rtol.
 * Fields the file omits keep their value. All or nothing: on error returns -1 with *err
 * (file, line, section, key) and leaves *pp untouched. */
int plant_params_load(const char *path, PlantParams *pp, ParseError *err);

typedef struct RobotPlant RobotPlant;  /* opaque: CVODE memory, allocated at create */

/* A plant at rest at arm angles theta0 [rad] (MODEL.md theta, axis 4 the tool angle),
 * t = 0. NULL with *err (may be NULL) when the parameters are invalid, theta0 is
 * outside the joint limits or not a pose of the model, or memory runs out. */
RobotPlant *plant_create(const PlantParams *pp, const double theta0[PLANT_AXES],
                         ParseError *err);

/* Advance dt [s] with the motor currents [A] held and the brakes as given (nonzero =
 * closed). PLANT_END_STOP: axis *axis (0..3, the first if several) reached its end stop
 * in this step and stands there (inelastic); reported once per hit, an axis resting
 * against its stop leaves it when the net torque pulls it away. axis may be NULL; it is
 * set to -1 when no axis is at fault. */
PlantStatus plant_step(RobotPlant *pl, const double current[PLANT_AXES],
                       const int brake_closed[PLANT_AXES], double dt, int *axis);

/* Motor side: theta_m = r_i theta_i [rad], omega_m = r_i dtheta_i [rad/s]. */
void plant_motor_state(const RobotPlant *pl, double theta_m[PLANT_AXES],
                       double omega_m[PLANT_AXES]);
/* Arm side, MODEL.md theta [rad] and dtheta [rad/s]. */
void plant_arm_state(const RobotPlant *pl, double theta[PLANT_AXES], double dtheta[PLANT_AXES]);
/* The plant's true motor torque of the last step, tau_m = k_t,true * current [N m]. */
void plant_motor_torque(const RobotPlant *pl, double tau_m[PLANT_AXES]);
/* -1 / +1 while axis rests against its lower / upper end stop, else 0. */
int plant_end_stop_contact(const RobotPlant *pl, int axis);
double plant_time(const RobotPlant *pl); /* s since create */
void plant_stats(const RobotPlant *pl, PlantStats *st);
const char *plant_status_str(PlantStatus s);
void plant_destroy(RobotPlant *pl);

#endif
