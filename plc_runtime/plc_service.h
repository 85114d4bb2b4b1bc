/* plc_service.h -- services: the runtime's non-cyclic plug-ins (a command console, the DDS
 * bridge, the LCM recorder). A service is linked into `plc` by its registration, selected and
 * configured by the task table's [service NAME] section, and talks to the PLC through
 * plc_client.h only. It runs beside the cyclic classes: in real time on a thread of its own on
 * nonrt_cpu, in emulation between cycles at the bus instants, at zero PLC cost. */
#ifndef PLC_SERVICE_H
#define PLC_SERVICE_H

#include <stddef.h>
#include <stdint.h>

#include "plc_runtime/plc_client.h"

#define PLC_SERVICE_NAME_MAX 32
#define PLC_SERVICES_MAX 8
#define PLC_SERVICE_PERIOD_NS 1000000LL   /* real time: poll every 1 ms unless it says */

typedef struct PlcService {
    const char *name;   /* [service NAME]; [A-Za-z0-9_], shorter than PLC_SERVICE_NAME_MAX */
    /* Before the I/O driver's and the programs' init: read its options (the section's keys as
     * "key=value" strings, NULL-terminated; plc_service_option) and declare the variables it
     * produces (plc_client_declare: e.g. the command variable it writes). 0, or non-zero to refuse the start
     * with why filled ("service 'NAME': why" is printed). May be NULL. */
    int (*declare)(PlcRuntime *rt, const char *const *options, char *why, size_t whylen,
                   void *user);
    /* After every init, before the first cycle: open what it needs (a socket, a DDS
     * participant). In real time it is called on a thread bound to nonrt_cpu, so the threads
     * a library starts here inherit that CPU. 0, or non-zero with why. May be NULL. */
    int (*start)(PlcRuntime *rt, char *why, size_t whylen, void *user);
    /* Its work, bounded and non-blocking, at runtime time t_ns. Emulated: at every bus
     * instant (every class-#1 release without an I/O driver), before the bus cycle, on the
     * emulator's thread. Real time: every period_ns on the service's own thread (SCHED_OTHER,
     * nonrt_cpu). May be NULL (a service that only runs threads of its own). */
    void (*poll)(PlcRuntime *rt, int64_t t_ns, void *user);
    /* After the last cycle, before the programs' exit: close, join its threads. May be NULL. */
    void (*stop)(PlcRuntime *rt, void *user);
    int64_t period_ns;  /* real time: poll period; 0: PLC_SERVICE_PERIOD_NS */
    void *user;
} PlcService;

/* Before the runtime starts, like programs and I/O drivers (the registry copies *svc).
 * PLC_OK, PLC_ERR_ARG (NULL, no or a bad name), PLC_ERR_DUPLICATE, PLC_ERR_FULL. */
int plc_service_register(const PlcService *svc);
const PlcService *plc_service_find(const char *name);
int plc_service_count(void);
const PlcService *plc_service_at(int i);
void plc_service_registry_clear(void);   /* tests */
/* Defined by the binary's services (like plc_io_app_register): registers every service it
 * links; `plc` calls it at start-up. 0, or non-zero on a failed registration. */
int plc_service_app_register(void);
/* The value of option KEY in options ("key=value" strings), or NULL. */
const char *plc_service_option(const char *const *options, const char *key);

#endif
