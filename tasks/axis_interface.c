/* axis_interface.c -- STRUCT descriptors of AxisRequest, AxisState and AxisConfigData, and
 * the ENUM of the PLCopen axis states, for the process image. */
#include "tasks/axis_interface.h"

#include <stddef.h>

#include "tasks/motion/mc_axis.h"

static const PlcMember request_members[] = {
    PLC_MEMBER(AxisRequest, power, &plc_type_bool, ""),
    PLC_MEMBER(AxisRequest, home, &plc_type_bool, ""),
    PLC_MEMBER(AxisRequest, stop, &plc_type_bool, ""),
    PLC_MEMBER(AxisRequest, reset, &plc_type_bool, ""),
    PLC_MEMBER(AxisRequest, cyclic, &plc_type_bool, ""),
    PLC_MEMBER(AxisRequest, s_set, &plc_type_lreal, "rad"),
    PLC_MEMBER(AxisRequest, torque_load, &plc_type_lreal, "N m"),
    PLC_MEMBER(AxisRequest, stop_decel, &plc_type_lreal, "rad/s^2"),
    PLC_MEMBER(AxisRequest, ff_kv_torque, &plc_type_lreal, "N m s/rad"),
    PLC_MEMBER(AxisRequest, ff_inertia, &plc_type_lreal, "kg m^2"),
    PLC_MEMBER(AxisRequest, ff_torque_pos, &plc_type_lreal, "N m"),
    PLC_MEMBER(AxisRequest, ff_torque_neg, &plc_type_lreal, "N m"),
};
const PlcType axis_request_type = PLC_STRUCT_TYPE(AxisRequest, request_members, PLC_COUNT(request_members));

static const PlcEnumValue state_values[] = {
    {"Disabled", MC_STATE_DISABLED}, {"Standstill", MC_STATE_STANDSTILL},
    {"Homing", MC_STATE_HOMING}, {"DiscreteMotion", MC_STATE_DISCRETE_MOTION},
    {"ContinuousMotion", MC_STATE_CONTINUOUS_MOTION},
    {"SynchronizedMotion", MC_STATE_SYNCHRONIZED_MOTION}, {"Stopping", MC_STATE_STOPPING},
    {"ErrorStop", MC_STATE_ERRORSTOP}};
const PlcType axis_state_enum_type = PLC_ENUM_TYPE("MC_AxisState", state_values, 8);

static const PlcType error_text_type = PLC_STRING_TYPE(AXIS_TEXT_MAX - 1);

static const PlcMember state_members[] = {
    PLC_MEMBER(AxisState, state, &axis_state_enum_type, ""),
    PLC_MEMBER(AxisState, bound, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, power_on, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, homed, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, restored, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, cyclic_active, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, busy, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, done, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, stopping, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, error, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, warning, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, error_id, &plc_type_uint, ""),
    PLC_MEMBER(AxisState, drive_error, &plc_type_dint, ""),
    PLC_MEMBER(AxisState, error_count, &plc_type_udint, ""),
    PLC_MEMBER(AxisState, error_text, &error_text_type, ""),
    PLC_MEMBER(AxisState, s_act, &plc_type_lreal, "rad"),
    PLC_MEMBER(AxisState, v_act, &plc_type_lreal, "rad/s"),
    PLC_MEMBER(AxisState, torque_act, &plc_type_lreal, "N m"),
    PLC_MEMBER(AxisState, lag_error, &plc_type_lreal, "rad"),
    PLC_MEMBER(AxisState, s_set, &plc_type_lreal, "rad"),
    PLC_MEMBER(AxisState, ff_synced, &plc_type_bool, ""),
    PLC_MEMBER(AxisState, ff_error_id, &plc_type_uint, ""),
    PLC_MEMBER(AxisState, ff_kv_torque, &plc_type_lreal, "N m s/rad"),
    PLC_MEMBER(AxisState, ff_inertia, &plc_type_lreal, "kg m^2"),
    PLC_MEMBER(AxisState, ff_torque_pos, &plc_type_lreal, "N m"),
    PLC_MEMBER(AxisState, ff_torque_neg, &plc_type_lreal, "N m"),
    PLC_MEMBER(AxisState, quickstop_decel, &plc_type_lreal, "rad/s^2"),
    PLC_MEMBER(AxisState, quickstop_error_id, &plc_type_uint, ""),
};
const PlcType axis_state_type = PLC_STRUCT_TYPE(AxisState, state_members, PLC_COUNT(state_members));

static const PlcMember config_members[] = {
    PLC_MEMBER(AxisConfigData, gear_ratio, &plc_type_lreal, ""),
    PLC_MEMBER(AxisConfigData, home_position, &plc_type_lreal, "rad"),
    PLC_MEMBER(AxisConfigData, home_tolerance, &plc_type_lreal, "rad"),
    PLC_MEMBER(AxisConfigData, s_min, &plc_type_lreal, "rad"),
    PLC_MEMBER(AxisConfigData, s_max, &plc_type_lreal, "rad"),
    PLC_MEMBER(AxisConfigData, speed_max, &plc_type_lreal, "rad/s"),
    PLC_MEMBER(AxisConfigData, jump_max, &plc_type_lreal, "rad"),
    PLC_MEMBER(AxisConfigData, stop_decel, &plc_type_lreal, "rad/s^2"),
    PLC_MEMBER(AxisConfigData, brake_master, &plc_type_dint, ""),
    PLC_MEMBER(AxisConfigData, bound, &plc_type_bool, ""),
};
const PlcType axis_config_type = PLC_STRUCT_TYPE(AxisConfigData, config_members, PLC_COUNT(config_members));
