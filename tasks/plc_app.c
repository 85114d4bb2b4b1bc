/* plc_app.c -- the robot application's entry point for the runtime: registers the PLC
 * programs that tasks/tasks.cfg (thesis Figure 8.1) names, before the table is read. */
#include "plc_runtime/plc_api.h"
#include "plc_runtime/plc_app.h"
#include "tasks/model_programs.h"

/* No program is registered yet: the axis layer (AxisConfig, Axis_00..Axis_02), Main1,
 * Jacobian1, Initial, ErrorHandling and the model programs NeWmoving and NewDynamic come
 * with issues 8 and 9, each as plc_register_program(&ITS_PROGRAM) here. Until then
 * `plc run` names them as not registered and exits 1 (or runs them empty with
 * --stub-missing). */
int plc_app_register(void)
{
    if (model_programs_register() != PLC_OK) /* Jacobian1, Initial, NeWmoving, NewDynamic */
        return PLC_ERR_DUPLICATE;
    return PLC_OK;
}
