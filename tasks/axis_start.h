/* axis_start.h -- the motor start rules of thesis 8.3: axis 1 first (its brake signal
 * releases the brakes of axes 1-3), and a motor starts only in the home position. */
#ifndef AXIS_START_H
#define AXIS_START_H

#include <stdint.h>

#include "drive/drive_frame.h"
#include "tasks/motion/mc_axis.h"

/* May axis i (0..3) be switched on now? st[j]: the bus status of axis j, NULL for an axis
 * without a drive; par[j] its parameters. 0, MC_ERR_START_ORDER (axes 2, 3 before axis 1
 * is on with its brake open) or MC_ERR_NOT_AT_HOME (axis i, and for axis 1 every axis its
 * brake releases, neither homed nor within home_tolerance of its home position). */
uint16_t axis_start_check(int i, const DriveStatus *const st[DRIVE_AXES],
                          const MC_AxisParams par[DRIVE_AXES]);

#endif
