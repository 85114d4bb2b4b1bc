/* plc_app.c -- the robot application's entry point for the runtime: registers the PLC
 * programs that tasks/tasks.cfg (thesis Figure 8.1) names, before the table is read. */
#include "plc_runtime/plc_api.h"
#include "plc_runtime/plc_app.h"
#include "tasks/Axis.h"
#include "tasks/AxisConfig.h"
#include "tasks/model_programs.h"
#include "tasks/Main1.h"
#include "tasks/ErrorHandling.h"
#include "tasks/app_params.h"

/* Registered: every program of tasks/tasks.cfg — the axis layer (AxisConfig, Axis_00..Axis_03),
 * Main1 and ErrorHandling, the model programs (Jacobian1, Initial, NeWmoving, NewDynamic) —
 * and ParamCheck (the parameter set's validation, class #8, for tables that schedule it). */
int plc_app_register(void)
{
    int rc = plc_register_program(&axis_config_program);
    for (int i = 0; i < AXIS_COUNT && rc == PLC_OK; i++)
        rc = plc_register_program(&axis_programs[i]);
    if (rc == PLC_OK && model_programs_register() != PLC_OK)
        rc = PLC_ERR_DUPLICATE;
    if (rc == PLC_OK)   /* Main1, ErrorHandling (class #1), ParamCheck (class #8) */
        rc = plc_register_program(&main1_program);
    if (rc == PLC_OK)
        rc = plc_register_program(&error_handling_program);
    if (rc == PLC_OK)
        rc = plc_register_program(&param_check_program);
    return rc;
}
