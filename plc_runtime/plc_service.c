/* plc_service.c -- the service registry (plc_service.h) and the life of the services a task
 * table names ([service NAME]): resolved at create, declare before every init, start before
 * the first cycle, poll between cycles (emulated) or on their threads (plc_rt.c), stop. */
#include <stdio.h>
#include <string.h>

#include "plc_runtime/plc_runtime.h"

static PlcService registry[PLC_SERVICES_MAX];
static char names[PLC_SERVICES_MAX][PLC_SERVICE_NAME_MAX];
static int nregistry;

int plc_service_register(const PlcService *svc)
{
    if (!svc || !svc->name || strlen(svc->name) >= PLC_SERVICE_NAME_MAX ||
        !plc_valid_program_name(svc->name) || svc->period_ns < 0)
        return PLC_ERR_ARG;
    if (plc_service_find(svc->name))
        return PLC_ERR_DUPLICATE;
    if (nregistry >= PLC_SERVICES_MAX)
        return PLC_ERR_FULL;
    memcpy(names[nregistry], svc->name, strlen(svc->name) + 1);
    registry[nregistry] = *svc;
    registry[nregistry].name = names[nregistry];
    nregistry++;
    return PLC_OK;
}

const PlcService *plc_service_find(const char *name)
{
    for (int i = 0; name && i < nregistry; i++)
        if (strcmp(registry[i].name, name) == 0)
            return &registry[i];
    return NULL;
}

int plc_service_count(void) { return nregistry; }
const PlcService *plc_service_at(int i) { return i >= 0 && i < nregistry ? &registry[i] : NULL; }
void plc_service_registry_clear(void) { nregistry = 0; }

const char *plc_service_option(const char *const *options, const char *key)
{
    size_t n = key ? strlen(key) : 0;
    for (int i = 0; options && key && options[i]; i++)
        if (strncmp(options[i], key, n) == 0 && options[i][n] == '=')
            return options[i] + n + 1;
    return NULL;
}

/* --- the services of one run ------------------------------------------------------------ */

/* Where a section is: "FILE:LINE", or for one the command line added (line 0, plc run
 * --service) "FILE (--service NAME)". */
static void where(const PlcRuntime *rt, const PlcServiceCfg *sc, char *buf, size_t len)
{
    if (sc->line > 0)
        snprintf(buf, len, "%s:%d", rt->cfg.source, sc->line);
    else
        snprintf(buf, len, "%s (--service %s)", rt->cfg.source, sc->name);
}

int plc_services_resolve(PlcRuntime *rt, char *err, size_t errlen)
{
    for (int i = 0; i < rt->cfg.nservices; i++) {
        const PlcServiceCfg *sc = &rt->cfg.service[i];
        const PlcService *svc = plc_service_find(sc->name);
        if (!svc) {
            char known[256] = "";
            size_t used = 0;
            for (int k = 0; k < nregistry && used < sizeof known; k++)
                used += (size_t)snprintf(known + used, sizeof known - used, "%s%s",
                                         k ? ", " : "", registry[k].name);
            char at[300];
            where(rt, sc, at, sizeof at);
            snprintf(err, errlen, "%s: unknown service '%s' in [service %s] (registered: %s)",
                     at, sc->name, sc->name, nregistry ? known : "none");
            return -1;
        }
        PlcServiceInst *in = &rt->svc[i];
        memset(in, 0, sizeof *in);
        in->svc = *svc;
        in->cfg = sc;
        for (int k = 0; k < sc->noptions; k++)
            in->options[k] = sc->option[k];
        in->options[sc->noptions] = NULL;
    }
    rt->nsvc = rt->cfg.nservices;
    return 0;
}

/* "FILE:LINE: service 'NAME' refused to STEP: why" into err. */
static int refused(PlcRuntime *rt, const PlcServiceInst *in, const char *step, const char *why,
                   char *err, size_t errlen)
{
    char at[300];
    where(rt, in->cfg, at, sizeof at);
    snprintf(err, errlen, "%s: service '%s' refused to %s: %s", at, in->svc.name, step,
             why[0] ? why : "no reason given");
    return -1;
}

int plc_services_declare(PlcRuntime *rt, char *err, size_t errlen)
{
    for (int i = 0; i < rt->nsvc; i++) {
        PlcServiceInst *in = &rt->svc[i];
        char why[PLC_ERR_MAX] = "";
        if (in->declared)
            continue;
        if (in->svc.declare && in->svc.declare(rt, in->options, why, sizeof why, in->svc.user))
            return refused(rt, in, "declare", why, err, errlen);
        in->declared = 1;
    }
    return 0;
}

int plc_service_start_one(PlcRuntime *rt, int i, char *err, size_t errlen)
{
    PlcServiceInst *in = &rt->svc[i];
    char why[PLC_ERR_MAX] = "";
    if (in->started)
        return 0;
    if (in->svc.start && in->svc.start(rt, why, sizeof why, in->svc.user))
        return refused(rt, in, "start", why, err, errlen);
    in->started = 1;
    return 0;
}

int plc_services_start(PlcRuntime *rt, char *err, size_t errlen)
{
    for (int i = 0; i < rt->nsvc; i++)
        if (plc_service_start_one(rt, i, err, errlen) != 0) {
            plc_services_stop(rt); /* the ones started before it */
            return -1;
        }
    return 0;
}

void plc_services_poll(PlcRuntime *rt, int64_t t_ns)
{
    for (int i = 0; i < rt->nsvc; i++) {
        PlcServiceInst *in = &rt->svc[i];
        if (in->started && in->svc.poll)
            in->svc.poll(rt, t_ns, in->svc.user);
    }
}

void plc_service_stop_one(PlcRuntime *rt, int i)
{
    PlcServiceInst *in = &rt->svc[i];
    if (!in->started)
        return;
    if (in->svc.stop)
        in->svc.stop(rt, in->svc.user);
    in->started = 0;
}

void plc_services_stop(PlcRuntime *rt)
{
    for (int i = rt->nsvc - 1; i >= 0; i--)
        plc_service_stop_one(rt, i);
}
