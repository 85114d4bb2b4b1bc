/* plc_command.c -- the table of `plc` subcommands the binary's parts register
 * (plc_command.h). */
#include <string.h>

#include "plc_runtime/plc_api.h"
#include "plc_runtime/plc_command.h"
#include "plc_runtime/plc_runtime.h"   /* plc_signal_stop */

typedef struct PlcCommand { char name[16]; PlcCommandFn fn; const char *usage; } PlcCommand;

static PlcCommand commands[PLC_COMMANDS_MAX];
static int ncommands;

static int reserved(const char *name)
{
    static const char *const own[] = {"run", "check", "vars", "config", "programs", "doctor",
                                      "drivers", "services", "help"};
    for (size_t i = 0; i < sizeof own / sizeof own[0]; i++)
        if (strcmp(name, own[i]) == 0)
            return 1;
    return 0;
}

int plc_command_register(const char *name, PlcCommandFn fn, const char *usage)
{
    size_t n = name ? strlen(name) : 0;
    if (!fn || n == 0 || n >= sizeof commands[0].name || reserved(name))
        return PLC_ERR_ARG;
    for (size_t i = 0; i < n; i++)
        if (name[i] < 'a' || name[i] > 'z')
            return PLC_ERR_ARG;
    if (plc_command_find(name))
        return PLC_ERR_DUPLICATE;
    if (ncommands >= PLC_COMMANDS_MAX)
        return PLC_ERR_FULL;
    memcpy(commands[ncommands].name, name, n + 1);
    commands[ncommands].fn = fn;
    commands[ncommands].usage = usage ? usage : "";
    ncommands++;
    return PLC_OK;
}

PlcCommandFn plc_command_find(const char *name)
{
    for (int i = 0; name && i < ncommands; i++)
        if (strcmp(commands[i].name, name) == 0)
            return commands[i].fn;
    return NULL;
}

int plc_command_count(void) { return ncommands; }
int plc_command_stopping(void) { return plc_signal_stop != 0; }
const char *plc_command_usage(int i) { return i >= 0 && i < ncommands ? commands[i].usage : NULL; }
