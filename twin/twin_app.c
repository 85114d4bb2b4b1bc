/* twin_app.c -- the plc binary's I/O drivers (plc_io_app_register, plc_iodriver.h): the
 * twin. Linked into build/bin/plc by twin.mk, so the runtime core never includes twin/. */
#include "plc_runtime/plc_iodriver.h"
#include "twin/twin.h"

int plc_io_app_register(void) { return twin_register(); }
