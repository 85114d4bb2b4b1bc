/* plc_app.h -- the one function an application (tasks/) provides to the runtime: register its
 * programs with plc_register_program (plc_api.h); 0 on success. */
#ifndef PLC_APP_H
#define PLC_APP_H

int plc_app_register(void);

#endif
