/* plc_app.c -- the robot application's entry point for the runtime: registers the PLC
 * programs that tasks/tasks.cfg (thesis Figure 8.1) names, before the table is read. */
#include "plc_runtime/plc_api.h"
#include "plc_runtime/plc_app.h"
#include "tasks/Axis.h"
#include "tasks/AxisConfig.h"

/* Registered: the axis layer (AxisConfig, Axis_00..Axis_03). Main1, Jacobian1, Initial,
 * ErrorHandling and the model programs NeWmoving and NewDynamic come with issue 9; until
 * then `plc run` names them as not registered and exits 1 (or runs them empty with
 * --stub-missing). */
int plc_app_register(void)
{
    int rc = plc_register_program(&axis_config_program);
    for (int i = 0; i < AXIS_COUNT && rc == PLC_OK; i++)
        rc = plc_register_program(&axis_programs[i]);
    return rc;
}
