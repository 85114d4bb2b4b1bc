/* plc_registry.c -- programs registered by name before the runtime starts. A fixed table:
 * registration is start-up work, the cyclic path only sees the resolved instances. */
#include <string.h>

#include "plc_runtime/plc_runtime.h"

#define REGISTRY_MAX 128

static PlcProgram registry[REGISTRY_MAX];
static char names[REGISTRY_MAX][PLC_PROGRAM_NAME_MAX];
static int nregistry;

int plc_register_program(const PlcProgram *prog)
{
    if (!prog || !prog->name || !plc_valid_program_name(prog->name))
        return PLC_ERR_ARG;
    if (plc_registry_find(prog->name))
        return PLC_ERR_DUPLICATE;
    if (nregistry >= REGISTRY_MAX)
        return PLC_ERR_FULL;
    memcpy(names[nregistry], prog->name, strlen(prog->name) + 1);
    registry[nregistry] = *prog;
    registry[nregistry].name = names[nregistry];
    nregistry++;
    return PLC_OK;
}

const PlcProgram *plc_registry_find(const char *name)
{
    for (int i = 0; i < nregistry; i++)
        if (strcmp(registry[i].name, name) == 0)
            return &registry[i];
    return NULL;
}

int plc_registry_count(void) { return nregistry; }

const PlcProgram *plc_registry_at(int i)
{
    return i >= 0 && i < nregistry ? &registry[i] : NULL;
}

void plc_registry_clear(void) { nregistry = 0; }
