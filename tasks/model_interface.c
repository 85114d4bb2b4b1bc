/* model_interface.c -- the PlcType descriptors of the process variables between Main1 and
 * the model programs (tasks/model_interface.h): ENUMs ModelFfSource, ModelSelect and the
 * STRUCTs ModelParamSet, ModelSetpoint, ModelJacobianOutput, ModelInitial*, ModelOutput. */
#include "tasks/model_interface.h"

#include <stddef.h>

static const PlcEnumValue ff_values[] = {
    {"none", MODEL_FF_NONE}, {"param", MODEL_FF_PARAM}, {"dm", MODEL_FF_DM},
    {"exact", MODEL_FF_EXACT}};
const PlcType model_type_ff_source = PLC_ENUM_TYPE("ModelFfSource", ff_values, 4);

static const PlcEnumValue select_values[] = {
    {"none", MODEL_SEL_NONE}, {"dm1", MODEL_SEL_DM1}, {"dm2", MODEL_SEL_DM2}};
const PlcType model_type_select = PLC_ENUM_TYPE("ModelSelect", select_values, 3);

static const PlcType lreal3 = PLC_ARRAY_TYPE(&plc_type_lreal, 3);
static const PlcType lreal4 = PLC_ARRAY_TYPE(&plc_type_lreal, MODEL_AXES);
static const PlcType usint4 = PLC_ARRAY_TYPE(&plc_type_usint, 4);
/* RobotParameter is DELTA_PARAM_COUNT doubles (checked at compile time in robot_param.c);
 * the field names are the generated table's (robot_param_fields), by index. */
static const PlcType param_values = PLC_ARRAY_TYPE(&plc_type_lreal, DELTA_PARAM_COUNT);

static const PlcMember param_members[] = {
    PLC_MEMBER(ModelParamSet, generation, &plc_type_udint, ""),
    PLC_MEMBER(ModelParamSet, P, &param_values, "SI"),
};
const PlcType model_type_param_set = PLC_STRUCT_TYPE(ModelParamSet, param_members, PLC_COUNT(param_members));

static const PlcMember setpoint_members[] = {
    PLC_MEMBER(ModelSetpoint, seq, &plc_type_ulint, ""),
    PLC_MEMBER(ModelSetpoint, t_ns, &plc_type_lint, "ns"),
    PLC_MEMBER(ModelSetpoint, theta, &lreal4, "rad"),
    PLC_MEMBER(ModelSetpoint, dtheta, &lreal4, "rad/s"),
    PLC_MEMBER(ModelSetpoint, ddtheta, &lreal4, "rad/s^2"),
    PLC_MEMBER(ModelSetpoint, p, &lreal3, "m"),
    PLC_MEMBER(ModelSetpoint, dp, &lreal3, "m/s"),
    PLC_MEMBER(ModelSetpoint, ddp, &lreal3, "m/s^2"),
    PLC_MEMBER(ModelSetpoint, ff_source, &model_type_ff_source, ""),
    PLC_MEMBER(ModelSetpoint, model, &model_type_select, ""),
    PLC_MEMBER(ModelSetpoint, model_epoch, &plc_type_udint, ""),
    PLC_MEMBER(ModelSetpoint, param_generation, &plc_type_udint, ""),
    PLC_MEMBER(ModelSetpoint, at_rest, &plc_type_bool, ""),
    PLC_MEMBER(ModelSetpoint, rates_valid, &plc_type_bool, ""),
};
const PlcType model_type_setpoint = PLC_STRUCT_TYPE(ModelSetpoint, setpoint_members, PLC_COUNT(setpoint_members));

static const PlcMember jacobian_members[] = {
    PLC_MEMBER(ModelJacobianOutput, seq, &plc_type_ulint, ""),
    PLC_MEMBER(ModelJacobianOutput, status, &plc_type_dint, ""),
};
const PlcType model_type_jacobian_output =
    PLC_STRUCT_TYPE(ModelJacobianOutput, jacobian_members, PLC_COUNT(jacobian_members));

static const PlcMember request_members[] = {
    PLC_MEMBER(ModelInitialRequest, count, &plc_type_udint, ""),
    PLC_MEMBER(ModelInitialRequest, theta, &lreal4, "rad"),
};
const PlcType model_type_initial_request =
    PLC_STRUCT_TYPE(ModelInitialRequest, request_members, PLC_COUNT(request_members));

static const PlcMember initial_members[] = {
    PLC_MEMBER(ModelInitialOutput, count, &plc_type_udint, ""),
    PLC_MEMBER(ModelInitialOutput, param_generation, &plc_type_udint, ""),
    PLC_MEMBER(ModelInitialOutput, status, &plc_type_dint, ""),
    PLC_MEMBER(ModelInitialOutput, theta, &lreal4, "rad"),
    PLC_MEMBER(ModelInitialOutput, p, &lreal3, "m"),
    PLC_MEMBER(ModelInitialOutput, dp, &lreal3, "m/s"),
    PLC_MEMBER(ModelInitialOutput, lambda, &lreal3, "N/m"),
    PLC_MEMBER(ModelInitialOutput, tau, &lreal4, "N m"),
};
const PlcType model_type_initial_output =
    PLC_STRUCT_TYPE(ModelInitialOutput, initial_members, PLC_COUNT(initial_members));

static const PlcMember output_members[] = {
    PLC_MEMBER(ModelOutput, seq, &plc_type_ulint, ""),
    PLC_MEMBER(ModelOutput, t_ns, &plc_type_lint, "ns"),
    PLC_MEMBER(ModelOutput, tau, &lreal4, "N m"),
    PLC_MEMBER(ModelOutput, residual, &plc_type_lreal, "m^2"),
    PLC_MEMBER(ModelOutput, p, &lreal3, "m"),
    PLC_MEMBER(ModelOutput, dp, &lreal3, "m/s"),
    PLC_MEMBER(ModelOutput, lambda, &lreal3, "N/m"),
    PLC_MEMBER(ModelOutput, status, &plc_type_dint, ""),
    PLC_MEMBER(ModelOutput, iterations, &plc_type_dint, ""),
    PLC_MEMBER(ModelOutput, model_epoch, &plc_type_udint, ""),
    PLC_MEMBER(ModelOutput, param_generation, &plc_type_udint, ""),
    PLC_MEMBER(ModelOutput, steps, &plc_type_udint, ""),
    PLC_MEMBER(ModelOutput, active, &plc_type_bool, ""),
    PLC_MEMBER(ModelOutput, valid, &plc_type_bool, ""),
    PLC_MEMBER(ModelOutput, diverged, &plc_type_bool, ""),
    PLC_MEMBER(ModelOutput, started_from, &plc_type_usint, ""),
    PLC_MEMBER(ModelOutput, reserved, &usint4, ""),   /* kept 0: the struct is described whole */
    PLC_MEMBER(ModelOutput, cycle_ns, &plc_type_lint, "ns"),
};
const PlcType model_type_output = PLC_STRUCT_TYPE(ModelOutput, output_members, PLC_COUNT(output_members));
