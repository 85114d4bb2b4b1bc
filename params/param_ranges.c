/* param_ranges.c -- the table of plausible bounds per parameter kind and its check. Why each
 * bound: below, in the table. Why they exclude overflow: every model term is a product of
 * at most a few parameters (a mass times two lengths squared times a gear ratio squared,
 * ...): with |lengths| <= 10 m, masses <= 1000 kg, inertias <= 1000 kg m^2 and ratios <= 1000
 * the largest such term stays below 1e20, and the lower bounds keep every quotient by a
 * length, mass or ratio below 1e12, far from DBL_MAX (1.8e308). */
#include <stddef.h>
#include "params/param_ranges.h"

#define PR_PI 3.14159265358979323846

static const ParamRange ranges[] = {
    /* 0.1 mm (a machining tolerance, shorter is a typo) to 10 m (five times a palletiser). */
    {PARAM_LENGTH, 1e-4, 10.0, "a length"},
    /* Offsets and heights within the same 10 m, either sign. */
    {PARAM_OFFSET, -10.0, 10.0, "an offset"},
    /* 1 mg (a sensor cable) to 1000 kg (ten times the heaviest Delta payload). */
    {PARAM_MASS, 1e-6, 1000.0, "a mass"},
    /* 0 (a body modelled as a point) to 1000 kg m^2 (1000 kg at 1 m). */
    {PARAM_INERTIA, 0.0, 1000.0, "an inertia"},
    /* Gear ratios 0.1 (a step-up) to 1000 (beyond two harmonic-drive stages of 160). */
    {PARAM_RATIO, 0.1, 1000.0, "a gear ratio"},
    /* Motor-side torques 0 to 10 kN m (a hundred times the largest servo motor). */
    {PARAM_TORQUE, 0.0, 1e4, "a torque"},
    /* Motor speeds 1 mrad/s to 10^4 rad/s (95,000 rpm, above any servo motor). */
    {PARAM_SPEED, 1e-3, 1e4, "a speed"},
    /* Arm angles within half a turn either way of the horizontal: a limit beyond is a typo
     * (degrees for radians), the arm would pass through the base. */
    {PARAM_ANGLE, -PR_PI, PR_PI, "an arm angle"},
};

const ParamRange *param_range_of(RobotParamKind kind)
{
    size_t i;
    for (i = 0; i < sizeof ranges / sizeof ranges[0]; i++)
        if (ranges[i].kind == kind)
            return &ranges[i];
    return NULL;
}

int param_ranges_check(const RobotParameter *P, ParseError *err)
{
    int i;
    for (i = 0; i < robot_param_field_count; i++) {
        const RobotParamField *f = &robot_param_fields[i];
        const ParamRange *r = param_range_of(f->kind);
        double v = robot_param_get(P, f);
        if (!r || (v >= r->min && v <= r->max)) /* NaN fails both comparisons */
            continue;
        parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, f->section, f->name,
                        "%.17g %s is outside the plausible range of %s, [%g, %g] %s", v,
                        f->unit, r->what, r->min, r->max, f->unit);
        return -1;
    }
    return 0;
}
