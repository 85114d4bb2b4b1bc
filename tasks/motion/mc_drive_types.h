/* mc_drive_types.h -- the process-variable types of the drive frame (common/drive_frame.h):
 * STRUCT descriptors of DriveCommand and DriveStatus, as the axis layer sees the bus
 * variables gAxis0N.command / gAxis0N.status. Must equal the I/O driver's (plc_type_equal). */
#ifndef MC_DRIVE_TYPES_H
#define MC_DRIVE_TYPES_H

#include "plc_runtime/plc_types.h"

extern const PlcType mc_drive_command_type;   /* STRUCT DriveCommand */
extern const PlcType mc_drive_status_type;    /* STRUCT DriveStatus */

#endif
