/* plc_iodriver.h -- the I/O (fieldbus) driver interface of the runtime: a driver is plugged
 * in by name ([io] driver = NAME in the task table), declares its process variables, and runs
 * one bus cycle per class-#1 cycle. It knows no robot; a twin, EtherCAT or POWERLINK driver
 * implements the same interface. */
#ifndef PLC_IODRIVER_H
#define PLC_IODRIVER_H

#include <stdint.h>

#include "plc_runtime/plc_types.h"

typedef struct PlcIoSetup PlcIoSetup;   /* handed to init: declarations */
typedef struct PlcIoBus PlcIoBus;       /* handed to cycle: the bus image */

typedef struct PlcIoDriver {
    const char *name;                   /* selected by the task table: [io] driver = NAME */
    /* Declare the I/O; options are the table's other [io] keys as "key=value" strings,
     * NULL-terminated. 0, or non-zero to refuse the start (say why with plc_io_fail). */
    int  (*init)(PlcIoSetup *io, const char *const *options, void *user);
    /* One bus cycle at runtime time t_ns (the class-#1 release it feeds). Bounded, no heap,
     * no blocking I/O: in real time it must keep up with the bus cycle. */
    void (*cycle)(PlcIoBus *bus, int64_t t_ns, void *user);
    void (*exit)(void *user);           /* may be NULL */
    void *user;
} PlcIoDriver;

#define PLC_IO_DRIVER_NAME_MAX 32
#define PLC_IO_DRIVERS_MAX 8

/* Before the runtime starts, like programs (the registry copies *drv and its name).
 * PLC_OK, PLC_ERR_ARG (NULL, no name or cycle, bad name), PLC_ERR_DUPLICATE, PLC_ERR_FULL. */
int plc_io_register_driver(const PlcIoDriver *drv);
const PlcIoDriver *plc_io_find_driver(const char *name);
/* Defined by the binary's drivers (like plc_app_register, plc_app.h): registers every I/O
 * driver it links; `plc` calls it at start-up. 0, or non-zero on a failed registration. */
int plc_io_app_register(void);
int plc_io_driver_count(void);
const PlcIoDriver *plc_io_driver_at(int i);
void plc_io_registry_clear(void);        /* tests */

/* In init only (PLC_ERR_STATE after it returned). An input is produced by the driver (a
 * producer of its own in the process image) and latched by every class at its cycle start;
 * an output is a class-#1 variable (written by class-#1 programs, PLC_ERR_OWNER for any
 * other class) that the driver reads as class #1 handed it over at its last cycle end.
 * Starts all zero. Returns the process-variable handle (>= 0) or PLC_ERR_*. */
int plc_io_declare_input(PlcIoSetup *io, const char *name, const PlcType *t, const char *unit);
int plc_io_declare_output(PlcIoSetup *io, const char *name, const PlcType *t, const char *unit);
/* The bus cycle (= task class #1's cycle) [ns], and whether the timeline is emulated. */
int64_t plc_io_cycle_ns(const PlcIoSetup *io);
int plc_io_is_emulated(const PlcIoSetup *io);
/* Why init refuses: printed with the refusal of the start ("I/O driver 'twin': ..."). */
void plc_io_fail(PlcIoSetup *io, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* The value of option KEY in options ("key=value" strings), or NULL. */
const char *plc_io_option(const char *const *options, const char *key);

/* In cycle: an output as class #1 handed it over at its last cycle end (read only), and an
 * input to fill in place (it keeps its last value otherwise); the inputs are published as
 * one consistent generation when cycle returns. NULL when h is not an output / input of
 * this driver. */
const void *plc_io_output(PlcIoBus *bus, int h);
void *plc_io_input(PlcIoBus *bus, int h);
/* In cycle: 1 while the runtime is in service mode (the cyclic classes stopped, the outputs
 * frozen at class #1's last hand-over), else 0. What a fieldbus master tells its slaves when
 * the controller stops cycling: a drive driver answers it with the drives' own quick stop. */
int plc_io_service_mode(const PlcIoBus *bus);

#endif
