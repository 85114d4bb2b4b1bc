/* plc_iodriver.c -- the I/O (fieldbus) driver: a registry of drivers by name, the [io]
 * driver resolved at create and started before the programs, its declarations, and one bus
 * cycle (class #1's outputs latched, the driver's cycle, its inputs published as one
 * generation). The schedulers decide when a bus cycle runs (plc_emulate.c, plc_rt.c). */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "plc_runtime/plc_iodriver.h"
#include "plc_runtime/plc_runtime.h"

/* --- registry (start-up work, like the programs' registry) ------------------------------- */

static PlcIoDriver drivers[PLC_IO_DRIVERS_MAX];
static char driver_names[PLC_IO_DRIVERS_MAX][PLC_IO_DRIVER_NAME_MAX];
static int ndrivers;

int plc_io_register_driver(const PlcIoDriver *drv)
{
    if (!drv || !drv->name || !drv->cycle || strlen(drv->name) >= PLC_IO_DRIVER_NAME_MAX ||
        !plc_valid_program_name(drv->name))
        return PLC_ERR_ARG;
    if (plc_io_find_driver(drv->name))
        return PLC_ERR_DUPLICATE;
    if (ndrivers >= PLC_IO_DRIVERS_MAX)
        return PLC_ERR_FULL;
    memcpy(driver_names[ndrivers], drv->name, strlen(drv->name) + 1);
    drivers[ndrivers] = *drv;
    drivers[ndrivers].name = driver_names[ndrivers];
    ndrivers++;
    return PLC_OK;
}

const PlcIoDriver *plc_io_find_driver(const char *name)
{
    for (int i = 0; name && i < ndrivers; i++)
        if (strcmp(drivers[i].name, name) == 0)
            return &drivers[i];
    return NULL;
}

int plc_io_driver_count(void) { return ndrivers; }
const PlcIoDriver *plc_io_driver_at(int i) { return i >= 0 && i < ndrivers ? &drivers[i] : NULL; }
void plc_io_registry_clear(void) { ndrivers = 0; }

/* --- resolve, start, stop ---------------------------------------------------------------- */

int plc_io_resolve(PlcRuntime *rt, char *err, size_t errlen)
{
    const PlcIoCfg *io = &rt->cfg.io;
    if (!io->defined)
        return 0;
    if (!rt->cfg.cls[0].defined) {
        snprintf(err, errlen, "%s:%d: [io] needs [class 1]: the bus cycle is task class #1's",
                 rt->cfg.source, io->line);
        return -1;
    }
    const PlcIoDriver *drv = plc_io_find_driver(io->driver);
    if (!drv) {
        char known[256] = "";
        size_t used = 0;
        for (int i = 0; i < ndrivers && used < sizeof known; i++)
            used += (size_t)snprintf(known + used, sizeof known - used, "%s%s", i ? ", " : "",
                                     drivers[i].name);
        snprintf(err, errlen, "%s:%d: unknown I/O driver '%s' in [io] (registered: %s)",
                 rt->cfg.source, io->line, io->driver, ndrivers ? known : "none");
        return -1;
    }
    rt->io = calloc(1, sizeof *rt->io);
    if (!rt->io) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    rt->io->rt = rt;
    rt->io->drv = *drv;
    return 0;
}

int plc_io_start(PlcRuntime *rt, char *err, size_t errlen)
{
    PlcIoBus *bus = rt->io;
    if (!bus || bus->initialised)
        return 0;
    const char *opts[PLC_IO_OPTIONS_MAX + 1];
    for (int i = 0; i < rt->cfg.io.noptions; i++)
        opts[i] = rt->cfg.io.option[i];
    opts[rt->cfg.io.noptions] = NULL;
    PlcIoSetup *setup = &bus->setup;
    *setup = (PlcIoSetup){rt, 1, ""};
    int rc = bus->drv.init ? bus->drv.init(setup, opts, bus->drv.user) : 0;
    setup->open = 0; /* a declaration through a kept pointer is refused from now on */
    if (rc != 0) {
        snprintf(err, errlen, "%s:%d: I/O driver '%s' refused to start (status %d): %s",
                 rt->cfg.source, rt->cfg.io.line, bus->drv.name, rc,
                 setup->why[0] ? setup->why : "no reason given");
        if (bus->drv.exit)
            bus->drv.exit(bus->drv.user); /* what init allocated before it refused */
        return -1;
    }
    bus->initialised = 1;
    return 0;
}

void plc_io_stop(PlcRuntime *rt)
{
    PlcIoBus *bus = rt->io;
    if (!bus || !bus->initialised)
        return;
    if (bus->drv.exit)
        bus->drv.exit(bus->drv.user);
    bus->initialised = 0;
}

/* --- declarations (the driver's init) ------------------------------------------------------ */

static int declare(PlcIoSetup *io, const char *name, const PlcType *t, const char *unit, int kind)
{
    if (!io || !io->rt || !io->rt->io)
        return PLC_ERR_ARG;
    PlcRuntime *rt = io->rt;
    if (!io->open || rt->started)
        return PLC_ERR_STATE;
    int owner = kind == PLC_IO_IN ? PLC_IODRIVER : 0; /* outputs: task class #1's */
    int id = plc_pv_table_declare(&rt->pv, name, t, unit, 0, owner, NULL);
    if (id < 0)
        return id;
    rt->io->kind[id] = (unsigned char)kind;
    if (kind == PLC_IO_IN)
        rt->io->nin++;
    else
        rt->io->nout++;
    return id;
}

int plc_io_declare_input(PlcIoSetup *io, const char *name, const PlcType *t, const char *unit)
{
    return declare(io, name, t, unit, PLC_IO_IN);
}

int plc_io_declare_output(PlcIoSetup *io, const char *name, const PlcType *t, const char *unit)
{
    return declare(io, name, t, unit, PLC_IO_OUT);
}

int64_t plc_io_cycle_ns(const PlcIoSetup *io) { return io && io->rt ? io->rt->cfg.cls[0].cycle_ns : 0; }
int plc_io_is_emulated(const PlcIoSetup *io) { return io && io->rt ? io->rt->emulated : 0; }

void plc_io_fail(PlcIoSetup *io, const char *fmt, ...)
{
    if (!io || !fmt)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(io->why, sizeof io->why, fmt, ap);
    va_end(ap);
}

const char *plc_io_option(const char *const *options, const char *key)
{
    size_t n = key ? strlen(key) : 0;
    for (int i = 0; options && key && options[i]; i++)
        if (strncmp(options[i], key, n) == 0 && options[i][n] == '=')
            return options[i] + n + 1;
    return NULL;
}

/* --- one bus cycle ------------------------------------------------------------------------- */

static void *bus_var(PlcIoBus *bus, int h, int kind)
{
    const PlcPvVar *v = bus ? plc_pv_table_var(&bus->rt->pv, h) : NULL;
    return v && bus->kind[h] == kind ? bus->image.b + v->offset : NULL;
}

const void *plc_io_output(PlcIoBus *bus, int h) { return bus_var(bus, h, PLC_IO_OUT); }
void *plc_io_input(PlcIoBus *bus, int h) { return bus_var(bus, h, PLC_IO_IN); }
int plc_io_service_mode(const PlcIoBus *bus)
{
    return bus && bus->rt && __atomic_load_n(&bus->rt->service_mode, __ATOMIC_ACQUIRE) ? 1 : 0;
}

void plc_io_bus_cycle(PlcRuntime *rt, int64_t t_ns)
{
    PlcIoBus *bus = rt->io;
    /* Class #1's last publication (lock free, bounded); when every retry is overtaken the
     * driver keeps the outputs of the cycle before (counted like any stale copy). */
    if (bus->nout && plc_pv_copy_producer(&rt->pv, 0, &bus->image, &bus->scratch) != 0)
        __atomic_add_fetch(&rt->pv.stale_copies, 1, __ATOMIC_RELAXED);
    plc_pv_force_apply(&rt->pv, &bus->force, PLC_IODRIVER, &bus->image, &bus->scratch);
    bus->drv.cycle(bus, t_ns, bus->drv.user);
    plc_pv_publish(&rt->pv, PLC_IODRIVER, &bus->image);
    __atomic_add_fetch(&bus->cycles, 1, __ATOMIC_RELEASE);
}
