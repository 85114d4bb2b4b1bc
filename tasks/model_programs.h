/* model_programs.h -- the model programs of thesis Figure 8.1 for plc_app.c: Jacobian1 and
 * Initial (class #1), NeWmoving (DynModel1, class #3), NewDynamic (DynModel2, class #5). */
#ifndef MODEL_PROGRAMS_H
#define MODEL_PROGRAMS_H

#include "plc_runtime/plc_api.h"

extern const PlcProgram jacobian1_program, initial_program, newmoving_program,
    newdynamic_program;

/* Registers the four (plc_register_program); PLC_OK or the first error. */
int model_programs_register(void);

#endif
