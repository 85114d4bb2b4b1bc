/* drive_frame_types.h -- the drive frame (drive_frame.h) as process variables: the one STRUCT
 * descriptor of DriveCommand and of DriveStatus, and the names of the bus variables of each
 * axis, which the I/O driver declares and the axis layer (tasks/AxisConfig.c) binds to. */
#ifndef DRIVE_FRAME_TYPES_H
#define DRIVE_FRAME_TYPES_H

#include "drive/drive_frame.h"
#include "plc_runtime/plc_types.h"

extern const PlcType drive_command_type;   /* STRUCT DriveCommand, member by member, SI units */
extern const PlcType drive_status_type;    /* STRUCT DriveStatus */

/* Axis index i (0..DRIVE_AXES-1, thesis axis i+1) <-> gAxis0(i+1): "gAxis01.command" (the
 * frame class #1 writes, DriveCommand) and "gAxis01.status" (the frame the driver delivers,
 * DriveStatus). The one place these names are written. */
extern const char *const drive_command_pv[DRIVE_AXES];
extern const char *const drive_status_pv[DRIVE_AXES];

#endif
