/* param_ranges.h -- the physically plausible range of every parameter kind
 * (robot/robot_param.h RobotParamKind): one table, checked by the validator, wide enough for
 * any Delta robot from a desktop unit to a palletiser, narrow enough that no finite set in
 * range can make a kinematics, dynamics or path computation overflow. */
#ifndef PARAM_RANGES_H
#define PARAM_RANGES_H

#include "common/parse_error.h"
#include "robot/robot_param.h"

typedef struct ParamRange {
    RobotParamKind kind;
    double min, max;     /* inclusive bounds, in the kind's SI unit */
    const char *what;    /* what the kind is, for the message */
} ParamRange;

/* The range of a kind (never NULL for a kind of the enum). */
const ParamRange *param_range_of(RobotParamKind kind);

/* Every field of P inside its kind's range. 0, or -1 with *err naming the section and key
 * (PARSE_ERR_VALUE), the value and the bound in its reason. NaN and infinities are the caller's earlier check (they fail here
 * too). */
int param_ranges_check(const RobotParameter *P, ParseError *err);

#endif
