/* Axis.h -- the four axis programs Axis_00 .. Axis_03 (Figure 8.1 + the 4th axis), one
 * implementation: registered by plc_app.c, placed after AxisConfig in class #1. */
#ifndef AXIS_H
#define AXIS_H

#include "plc_runtime/plc_api.h"
#include "tasks/axis_interface.h"

extern const PlcProgram axis_programs[AXIS_COUNT];   /* "Axis_00" .. "Axis_03" */

#endif
