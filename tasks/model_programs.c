/* model_programs.c -- registers the model programs of thesis Figure 8.1 (Jacobian1, Initial,
 * NeWmoving, NewDynamic) for plc_app_register. */
#include "tasks/model_programs.h"

int model_programs_register(void)
{
    const PlcProgram *progs[] = {&jacobian1_program, &initial_program, &newmoving_program,
                                 &newdynamic_program};
    for (unsigned i = 0; i < sizeof progs / sizeof progs[0]; i++) {
        int rc = plc_register_program(progs[i]);
        if (rc != PLC_OK)
            return rc;
    }
    return PLC_OK;
}
