/* plc_app.h -- the one function the application (tasks/) gives the runtime: plc_main calls
 * it once at start-up, before the task table is read, to register the application's
 * programs (plc_register_program). Exactly one definition is linked into `plc`. */
#ifndef PLC_APP_H
#define PLC_APP_H

/* Register every program of the application; 0 on success, non-zero to refuse the start. */
int plc_app_register(void);

#endif
