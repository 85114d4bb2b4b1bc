/* drive_frame_types.c -- the STRUCT descriptors of DriveCommand and DriveStatus, member by
 * member in declaration order with their SI units, and the bus variable names of the axes
 * (drive_frame_types.h). */
#include "drive/drive_frame_types.h"

#include <stddef.h>

static const PlcMember command_members[] = {
    PLC_MEMBER(DriveCommand, control, &plc_type_udint, ""),
    PLC_MEMBER(DriveCommand, mode, &plc_type_dint, ""),
    PLC_MEMBER(DriveCommand, s_set, &plc_type_lreal, "rad"),
    PLC_MEMBER(DriveCommand, torque_load, &plc_type_lreal, "N m"),
    PLC_MEMBER(DriveCommand, home_position, &plc_type_lreal, "rad"),
    PLC_MEMBER(DriveCommand, home_mode, &plc_type_dint, ""),
    PLC_MEMBER(DriveCommand, par_seq, &plc_type_udint, ""),
    PLC_MEMBER(DriveCommand, par_id, &plc_type_dint, ""),
    PLC_MEMBER(DriveCommand, par_value, &plc_type_lreal, ""),
};
const PlcType drive_command_type = PLC_STRUCT_TYPE(DriveCommand, command_members, PLC_COUNT(command_members));

static const PlcMember status_members[] = {
    PLC_MEMBER(DriveStatus, status, &plc_type_udint, ""),
    PLC_MEMBER(DriveStatus, error_id, &plc_type_dint, ""),
    PLC_MEMBER(DriveStatus, s_act, &plc_type_lreal, "rad"),
    PLC_MEMBER(DriveStatus, v_act, &plc_type_lreal, "rad/s"),
    PLC_MEMBER(DriveStatus, torque_act, &plc_type_lreal, "N m"),
    PLC_MEMBER(DriveStatus, lag_error, &plc_type_lreal, "rad"),
    PLC_MEMBER(DriveStatus, torque_feed, &plc_type_lreal, "N m"),
    PLC_MEMBER(DriveStatus, par_ack, &plc_type_udint, ""),
    PLC_MEMBER(DriveStatus, par_result, &plc_type_dint, ""),
    PLC_MEMBER(DriveStatus, par_value, &plc_type_lreal, ""),
};
const PlcType drive_status_type = PLC_STRUCT_TYPE(DriveStatus, status_members, PLC_COUNT(status_members));

const char *const drive_command_pv[DRIVE_AXES] = {"gAxis01.command", "gAxis02.command",
                                                  "gAxis03.command", "gAxis04.command"};
const char *const drive_status_pv[DRIVE_AXES] = {"gAxis01.status", "gAxis02.status",
                                                 "gAxis03.status", "gAxis04.status"};
