/* axis_start.c -- the start rules of thesis 8.3 as a pure check on the bus status. Axis
 * index 0 is the thesis' axis 1: its brake signal opens the brakes of indices 0-2, so it
 * goes first and only with all three arms in the home position; axis 4 (index 3) has its
 * own brake and only needs itself at home. A homed axis counts as known (see at_home). */
#include "tasks/axis_start.h"

#include <math.h>

/* The home rule exists because the first homing is direct (MC_Home sets the counter: the
 * robot must be in the home pose then). Once the drive reports homed, its position is known
 * and a restart after an error is allowed where the arm stands (it starts from s_act); so
 * after a lost reference while the drive keeps its count (REF_KEPT): the homing restores it
 * where the arm stands, or is refused and the start fails with that. */
static int at_home(const DriveStatus *st, const MC_AxisParams *par)
{
    return st && ((st->status & (DRIVE_ST_HOMED | DRIVE_ST_REF_KEPT)) ||
                  fabs(st->s_act - par->home_position) <= par->home_tolerance);
}

uint16_t axis_start_check(int i, const DriveStatus *const st[DRIVE_AXES],
                          const MC_AxisParams par[DRIVE_AXES])
{
    if (i < 0 || i >= DRIVE_AXES || !st[i])
        return MC_ERR_AXIS_INVALID;
    if (i == 1 || i == 2) {
        uint32_t on = DRIVE_ST_ENABLED | DRIVE_ST_BRAKE_OPEN;
        if (!st[0] || (st[0]->status & on) != on)
            return MC_ERR_START_ORDER;
    }
    if (i == 0) {   /* the brake opens on all three arms */
        for (int j = 0; j < 3; j++)
            if (st[j] && !at_home(st[j], &par[j]))
                return MC_ERR_NOT_AT_HOME;
        return MC_ERR_NONE;
    }
    return at_home(st[i], &par[i]) ? MC_ERR_NONE : MC_ERR_NOT_AT_HOME;
}
