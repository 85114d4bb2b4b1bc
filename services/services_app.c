/* services_app.c -- the plc binary's services (plc_service_app_register, plc_service.h):
 * the command console, and its client subcommand `plc console`; the LCM recorder. A
 * [service NAME] section of the task table runs a service. */
#include "plc_runtime/plc_command.h"
#include "plc_runtime/plc_service.h"
#include "services/console/console.h"
#include "services/lcm/lcm_recorder.h"

int plc_service_app_register(void)
{
    if (console_register() != 0 || lcm_recorder_register() != 0)
        return -1;
    return plc_command_register("console", console_client_main,
                                "plc console [--socket PATH]   operate a running plc: lines "
                                "to its command console, answers back");
}
