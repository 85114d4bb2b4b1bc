/* services_app.c -- the plc binary's services (plc_service_app_register, plc_service.h):
 * the command console. A [service NAME] section of the task table runs one. */
#include "plc_runtime/plc_service.h"
#include "services/console/console.h"

int plc_service_app_register(void)
{
    return console_register();
}
