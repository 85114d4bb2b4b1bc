/* AxisConfig.h -- what the configuration task (thesis 8.2: "only an initial part") leaves
 * for the Axis programs: per axis the handles of its bus and interface variables and its
 * parameters, motor side. Filled by AxisConfig's init, read by Axis_0i's init only. */
#ifndef AXIS_CONFIG_H
#define AXIS_CONFIG_H

#include "plc_runtime/plc_api.h"
#include "tasks/axis_interface.h"
#include "tasks/motion/mc_axis.h"

typedef struct AxisBinding {
    int configured;             /* AxisConfig's init has run */
    int bound;                  /* gAxis0N.command and .status exist */
    int pv_command, pv_status;  /* gAxis0N.command / .status (N = i + 1) */
    int pv_request, pv_state, pv_config; /* Axis_0i.request / .state / .config */
    int brake_master;           /* axis index whose brake signal holds this axis, -1: own */
    MC_AxisParams par;
} AxisBinding;

extern const PlcProgram axis_config_program;   /* "AxisConfig" */
/* The binding of axis i (0..3), or NULL. */
const AxisBinding *axis_config_binding(int i);

/* Thesis 8.3 as assumptions of this project (tasks/README.md): */
#define AXIS_HOME_TOLERANCE_ARM 0.01   /* rad, arm side: "in the home position" */
#define AXIS_STOP_DECEL_MOTOR 3141.6   /* rad/s^2: half the 6283 rad/s^2 of experiment 9.4.1 */
#define AXIS_POWER_TIMEOUT_S 0.5       /* s: enable + brake opening (brake_delay well below) */
#define AXIS_HOME_TIMEOUT_S 0.1        /* s: the SET_HOME round trip is 2 bus cycles */

#endif
