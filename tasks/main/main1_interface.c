/* main1_interface.c -- STRUCT and ENUM descriptors of Main1's process variables
 * (main1_interface.h) for the process image. */
#include "tasks/main/main1_interface.h"

#include <stddef.h>

static const PlcType vec3 = PLC_ARRAY_TYPE(&plc_type_lreal, 3);
static const PlcType vec4 = PLC_ARRAY_TYPE(&plc_type_lreal, 4);
static const PlcType text = PLC_STRING_TYPE(MAIN1_TEXT_MAX - 1);

static const PlcEnumValue state_values[] = {
    {"STATE_WAIT", STATE_WAIT}, {"STATE_CHECK_WORKSPACE", STATE_CHECK_WORKSPACE},
    {"STATE_MOVING", STATE_MOVING}, {"STATE_REF_CHANGE", STATE_REF_CHANGE},
    {"STATE_JOGGING", STATE_JOGGING}, {"STATE_STOPPING", STATE_STOPPING},
    {"STATE_ERROR", STATE_ERROR}};
static const PlcType state_enum = PLC_ENUM_TYPE("MainState", state_values, 7);

static const PlcEnumValue code_values[] = {
    {"NONE", CMD_NONE}, {"MOVE", CMD_MOVE}, {"HOME", CMD_HOME}, {"JOG_LINE", CMD_JOG_LINE},
    {"JOG_CIRCLE", CMD_JOG_CIRCLE}, {"JOG_SPEED", CMD_JOG_SPEED}, {"STOP", CMD_STOP},
    {"RESET", CMD_RESET}, {"FF_SOURCE", CMD_FF_SOURCE}, {"PARAM_SET", CMD_PARAM_SET},
    {"MOTORS_ON", CMD_MOTORS_ON}, {"MOTORS_OFF", CMD_MOTORS_OFF},
    {"AXIS_POWER", CMD_AXIS_POWER}};
static const PlcType code_enum = PLC_ENUM_TYPE("MainCommandCode", code_values,
                                               MAIN1_COMMAND_CODES);


static const PlcEnumValue model_values[] = {
    {"none", MODEL_NONE}, {"dm1", MODEL_DM1}, {"dm2", MODEL_DM2}, {"exact", MODEL_EXACT},
    {"param", MODEL_PARAM}};
static const PlcType model_enum = PLC_ENUM_TYPE("MainModel", model_values, 5);

static const PlcMember command_members[] = {
    PLC_MEMBER(MainCommand, counter, &plc_type_udint, ""),
    PLC_MEMBER(MainCommand, code, &code_enum, ""),
    PLC_MEMBER(MainCommand, target, &vec3, "m"),
    PLC_MEMBER(MainCommand, dir, &vec3, ""),
    PLC_MEMBER(MainCommand, centre, &vec3, "m"),
    PLC_MEMBER(MainCommand, speed, &plc_type_lreal, "m/s | rad/s"),
    PLC_MEMBER(MainCommand, acc, &plc_type_lreal, "m/s^2|rad/s^2"),
    PLC_MEMBER(MainCommand, profile, &plc_type_dint, ""),
    PLC_MEMBER(MainCommand, ff, &model_type_ff_source, ""),
    PLC_MEMBER(MainCommand, switchspeed, &plc_type_lreal, "m/s | rad/s"),
    PLC_MEMBER(MainCommand, client, &plc_type_udint, ""),
    PLC_MEMBER(MainCommand, request, &plc_type_udint, ""),
    PLC_MEMBER(MainCommand, axis, &plc_type_dint, ""),
};
const PlcType main_command_type = PLC_STRUCT_TYPE(MainCommand, command_members, PLC_COUNT(command_members));

static const PlcMember reply_members[] = {
    PLC_MEMBER(MainReply, ack_counter, &plc_type_udint, ""),
    PLC_MEMBER(MainReply, accepted, &plc_type_bool, ""),
    PLC_MEMBER(MainReply, reason, &text, ""),
    PLC_MEMBER(MainReply, answered, &plc_type_udint, ""),
    PLC_MEMBER(MainReply, code, &main_reason_type, ""),
    PLC_MEMBER(MainReply, client, &plc_type_udint, ""),
    PLC_MEMBER(MainReply, request, &plc_type_udint, ""),
};
const PlcType main_reply_type = PLC_STRUCT_TYPE(MainReply, reply_members, PLC_COUNT(reply_members));

static const PlcMember status_members[] = {
    PLC_MEMBER(MainStatus, state, &state_enum, ""),
    PLC_MEMBER(MainStatus, ff, &model_type_ff_source, ""),
    PLC_MEMBER(MainStatus, model, &model_enum, ""),
    PLC_MEMBER(MainStatus, motors_on, &plc_type_bool, ""),
    PLC_MEMBER(MainStatus, axes_ready, &plc_type_usint, ""),
    PLC_MEMBER(MainStatus, at_home, &plc_type_bool, ""),
    PLC_MEMBER(MainStatus, refused, &plc_type_bool, ""),
    PLC_MEMBER(MainStatus, error, &plc_type_bool, ""),
    PLC_MEMBER(MainStatus, reset_count, &plc_type_udint, ""),
    PLC_MEMBER(MainStatus, t_path, &plc_type_lreal, "s"),
    PLC_MEMBER(MainStatus, p_set, &vec3, "m"),
    PLC_MEMBER(MainStatus, v_set, &vec3, "m/s"),
    PLC_MEMBER(MainStatus, p_act, &vec3, "m"),
    PLC_MEMBER(MainStatus, pos_error, &plc_type_lreal, "m"),
    PLC_MEMBER(MainStatus, theta, &vec4, "rad"),
    PLC_MEMBER(MainStatus, dtheta, &vec4, "rad/s"),
    PLC_MEMBER(MainStatus, ddtheta, &vec4, "rad/s^2"),
    PLC_MEMBER(MainStatus, torque_ff, &vec4, "N m"),
    PLC_MEMBER(MainStatus, phi_done, &plc_type_lreal, "rad"),
    PLC_MEMBER(MainStatus, switchspeed, &plc_type_lreal, "m/s | rad/s"),
    PLC_MEMBER(MainStatus, message, &text, ""),
    PLC_MEMBER(MainStatus, message_code, &main_reason_type, ""),
};
const PlcType main_status_type = PLC_STRUCT_TYPE(MainStatus, status_members, PLC_COUNT(status_members));

const char *main_state_name(int s)
{
    return (s >= 0 && s < 7) ? state_values[s].name : "?";
}
