/* Main1.h -- the main program of Figure 8.1 (class #1): the state machines of chapter 7,
 * the path, inverse and forward kinematics, the workspace check, the feed-forward choice,
 * the commands of a client through a handshake (tasks/main/main1_interface.h). */
#ifndef MAIN1_H
#define MAIN1_H

#include "plc_runtime/plc_api.h"

extern const PlcProgram main1_program;   /* "Main1" */

#endif
