/* main1_reason.c -- the names of the MainReason codes (main1_reason.h) and their ENUM
 * descriptor for Main1.reply.code and Main1.status.message_code. */
#include "tasks/main/main1_reason.h"

static const PlcEnumValue reason_values[REASON_COUNT] = {
    {"NONE", REASON_NONE}, {"UNKNOWN_COMMAND", REASON_UNKNOWN_COMMAND},
    {"BAD_ARGUMENT", REASON_BAD_ARGUMENT}, {"BUSY", REASON_BUSY},
    {"NOT_IN_WAIT", REASON_NOT_IN_WAIT}, {"MOTORS_OFF", REASON_MOTORS_OFF},
    {"RESET_FIRST", REASON_RESET_FIRST}, {"WORKSPACE", REASON_WORKSPACE},
    {"PATH", REASON_PATH}, {"FEED_FORWARD", REASON_FEED_FORWARD},
    {"SAFE_STOP", REASON_SAFE_STOP}, {"NOT_AT_REST", REASON_NOT_AT_REST},
    {"PARAM_REFUSED", REASON_PARAM_REFUSED}, {"TIMEOUT", REASON_TIMEOUT},
    {"AXIS_ORDER", REASON_AXIS_ORDER}, {"NOT_JOGGING", REASON_NOT_JOGGING},
    {"ERROR", REASON_ERROR}, {"MOTORS_FAILED", REASON_MOTORS_FAILED},
    {"QUEUE_FULL", REASON_QUEUE_FULL}, {"NO_ANSWER", REASON_NO_ANSWER}};
const PlcType main_reason_type = PLC_ENUM_TYPE("MainReason", reason_values, REASON_COUNT);

const char *main_reason_name(int code)
{
    return code >= 0 && code < REASON_COUNT ? reason_values[code].name : "?";
}
