/* ErrorHandling.h -- the error handling program of Figure 8.1 (class #1, last): watches the
 * axes, the lag errors, the dynamic models and the failures the programs raise, latches a
 * stop that Main1 carries out, and keeps the error list for the HMI. */
#ifndef ERROR_HANDLING_H
#define ERROR_HANDLING_H

#include "plc_runtime/plc_api.h"

#define ERROR_LAG_LIMIT_MOTOR 0.5   /* rad, motor side: half the drive's lag_limit (acopos.params, 1 rad): a controlled stop before the drive faults */

extern const PlcProgram error_handling_program;   /* "ErrorHandling" */

#endif
