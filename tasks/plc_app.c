/* plc_app.c -- the robot application's entry point for the runtime: registers the PLC
 * programs that tasks/tasks.cfg (thesis Figure 8.1) names, before the table is read. */
#include "plc_runtime/plc_api.h"
#include "plc_runtime/plc_app.h"
#include "tasks/Axis.h"
#include "tasks/AxisConfig.h"
#include "tasks/model_programs.h"

/* Registered: the axis layer (AxisConfig, Axis_00..Axis_03) and the model programs
 * (Jacobian1, Initial, NeWmoving, NewDynamic). Main1 and ErrorHandling come with the rest of
 * issue 9; until then `plc run` names them as not registered and exits 1 (or runs them
 * empty with --stub-missing). */
int plc_app_register(void)
{
    int rc = plc_register_program(&axis_config_program);
    for (int i = 0; i < AXIS_COUNT && rc == PLC_OK; i++)
        rc = plc_register_program(&axis_programs[i]);
    if (rc == PLC_OK && model_programs_register() != PLC_OK)
        rc = PLC_ERR_DUPLICATE;
    return rc;
}
