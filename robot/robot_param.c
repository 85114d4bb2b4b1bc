/* robot_param.c -- MODEL.md default parameters and the field descriptor table.
 * The table is the single list of fields: file I/O, validation, HMI and DDS walk it. */
#include <stddef.h>
#include <string.h>
#include "robot/robot_param.h"

void robot_param_default(RobotParameter *p)
{
    memset(p, 0, sizeof(*p));
    p->RAD = 0.200;
    p->lmitt = 0.050;
    p->l4 = 0.350;
    p->l4r = 0.030;
    p->l4center = 0.120;
    p->l3 = 0.800;
    p->l1 = 0.100;
    p->lspring = 0.050;
    p->Middleheight = 0.050;
    p->Middle11 = 0.550;
    p->Middle11center = 0.275;
    p->Middle12 = 0.550;
    p->Middle12center = 0.400;
    p->Middle2 = 0.030;
    p->Middle3 = 0.050;

    p->MassUpperarm = 0.95;
    p->Masslowerarm = 0.10;
    p->MassSpring = 0.02;
    p->MassTravel = 0.50;
    p->MassLoad = 0.10;
    p->MassMiddle11 = 0.25;
    p->MassMiddle12 = 0.20;
    p->MassMiddle2 = 0.05;

    p->Inertial4 = 0.0095;
    p->InertiaUnderX = 0.011167;
    p->InertiaUnderZ = 0.010667;
    p->Iloady = 1.0e-4;
    p->InertiaMiddle11X = 6.3e-3;
    p->InertiaMiddle11Y = 5.0e-5;
    p->InertiaMiddle11Z = 6.3e-3;
    p->InertiaMiddle12X = 4.5e-3;
    p->InertiaMiddle12Y = 4.0e-5;
    p->InertiaMiddle12Z = 4.5e-3;

    p->GearRatio = 22.0;
    p->GearRatioAxis4 = 10.0;
    p->MotorInertia = 1.9e-4;
    p->GearInertia = 0.0;
    p->MotorInertiaAxis4 = 5.0e-5;
    p->GearInertiaAxis4 = 0.0;

    p->FrictionCoulomb = 0.170;
    p->FrictionSpeed1 = 200.0;
    p->FrictionSpeed2 = 400.0;
    p->FrictionSpeed3 = 628.0;
    p->FrictionTorque1 = 0.155;
    p->FrictionTorque2 = 0.265;
    p->FrictionTorque3 = 0.38;

    p->ThetaMin = -0.70;
    p->ThetaMax = 1.60;
    p->MotorSpeedMax = 628.0;
    p->MotorTorqueMax = 5.0;

    p->WorkspaceRadius = 0.45;
    p->WorkspaceYMin = -0.92;
    p->WorkspaceYMax = -0.60;
}

#define F(sec, name, kind, unit, help) \
    { sec, #name, offsetof(RobotParameter, name), kind, unit, help }

const RobotParamField robot_param_fields[] = {
    F("geometry", RAD, PARAM_LENGTH, "m", "base radius R_A"),
    F("geometry", lmitt, PARAM_LENGTH, "m", "plate radius R_B"),
    F("geometry", l4, PARAM_LENGTH, "m", "upper arm length"),
    F("geometry", l4r, PARAM_OFFSET, "m", "elbow offset below the upper arm"),
    F("geometry", l4center, PARAM_LENGTH, "m", "shoulder to upper-arm mass centre"),
    F("geometry", l3, PARAM_LENGTH, "m", "forearm length"),
    F("geometry", l1, PARAM_LENGTH, "m", "rod spacing of a forearm pair"),
    F("geometry", lspring, PARAM_LENGTH, "m", "spring distance from each forearm end"),
    F("geometry", Middleheight, PARAM_OFFSET, "m", "y of the 4th-axis upper joint"),
    F("geometry", Middle11, PARAM_LENGTH, "m", "upper shaft part length"),
    F("geometry", Middle11center, PARAM_LENGTH, "m", "upper joint to upper part mass centre"),
    F("geometry", Middle12, PARAM_LENGTH, "m", "lower shaft part length"),
    F("geometry", Middle12center, PARAM_LENGTH, "m", "lower part upper edge to its mass centre"),
    F("geometry", Middle2, PARAM_LENGTH, "m", "plate to lower universal joint"),
    F("geometry", Middle3, PARAM_LENGTH, "m", "plate to tool centre point"),

    F("masses", MassUpperarm, PARAM_MASS, "kg", "upper arm"),
    F("masses", Masslowerarm, PARAM_MASS, "kg", "one forearm rod"),
    F("masses", MassSpring, PARAM_MASS, "kg", "one spring"),
    F("masses", MassTravel, PARAM_MASS, "kg", "travelling plate"),
    F("masses", MassLoad, PARAM_MASS, "kg", "payload at the TCP"),
    F("masses", MassMiddle11, PARAM_MASS, "kg", "upper shaft part"),
    F("masses", MassMiddle12, PARAM_MASS, "kg", "lower shaft part"),
    F("masses", MassMiddle2, PARAM_MASS, "kg", "lower universal joint"),

    F("inertias", Inertial4, PARAM_INERTIA, "kg m^2", "upper arm about its mass centre"),
    F("inertias", InertiaUnderX, PARAM_INERTIA, "kg m^2", "forearm pair about e_x"),
    F("inertias", InertiaUnderZ, PARAM_INERTIA, "kg m^2", "forearm pair about e_z"),
    F("inertias", Iloady, PARAM_INERTIA, "kg m^2", "payload about the vertical"),
    F("inertias", InertiaMiddle11X, PARAM_INERTIA, "kg m^2", "upper shaft part, x"),
    F("inertias", InertiaMiddle11Y, PARAM_INERTIA, "kg m^2", "upper shaft part, y"),
    F("inertias", InertiaMiddle11Z, PARAM_INERTIA, "kg m^2", "upper shaft part, z"),
    F("inertias", InertiaMiddle12X, PARAM_INERTIA, "kg m^2", "lower shaft part, x"),
    F("inertias", InertiaMiddle12Y, PARAM_INERTIA, "kg m^2", "lower shaft part, y"),
    F("inertias", InertiaMiddle12Z, PARAM_INERTIA, "kg m^2", "lower shaft part, z"),

    F("drives", GearRatio, PARAM_RATIO, "-", "gear ratio, axes 1-3"),
    F("drives", GearRatioAxis4, PARAM_RATIO, "-", "gear ratio, axis 4"),
    F("drives", MotorInertia, PARAM_INERTIA, "kg m^2", "rotor inertia, axes 1-3"),
    F("drives", GearInertia, PARAM_INERTIA, "kg m^2", "gear inertia, axes 1-3"),
    F("drives", MotorInertiaAxis4, PARAM_INERTIA, "kg m^2", "rotor inertia, axis 4"),
    F("drives", GearInertiaAxis4, PARAM_INERTIA, "kg m^2", "gear inertia, axis 4"),

    F("friction", FrictionCoulomb, PARAM_TORQUE, "N m", "Coulomb friction torque"),
    F("friction", FrictionSpeed1, PARAM_SPEED, "rad/s", "speed breakpoint 1"),
    F("friction", FrictionSpeed2, PARAM_SPEED, "rad/s", "speed breakpoint 2"),
    F("friction", FrictionSpeed3, PARAM_SPEED, "rad/s", "speed breakpoint 3"),
    F("friction", FrictionTorque1, PARAM_TORQUE, "N m", "speed-dependent torque at breakpoint 1"),
    F("friction", FrictionTorque2, PARAM_TORQUE, "N m", "speed-dependent torque at breakpoint 2"),
    F("friction", FrictionTorque3, PARAM_TORQUE, "N m", "speed-dependent torque at breakpoint 3"),

    F("limits", ThetaMin, PARAM_ANGLE, "rad", "lowest arm angle, axes 1-3"),
    F("limits", ThetaMax, PARAM_ANGLE, "rad", "highest arm angle, axes 1-3"),
    F("limits", MotorSpeedMax, PARAM_SPEED, "rad/s", "motor speed limit"),
    F("limits", MotorTorqueMax, PARAM_TORQUE, "N m", "motor torque limit"),

    F("workspace", WorkspaceRadius, PARAM_LENGTH, "m", "cylinder radius"),
    F("workspace", WorkspaceYMin, PARAM_OFFSET, "m", "lowest plate y"),
    F("workspace", WorkspaceYMax, PARAM_OFFSET, "m", "highest plate y"),
};

const int robot_param_field_count =
    (int)(sizeof(robot_param_fields) / sizeof(robot_param_fields[0]));

const RobotParamField *robot_param_find(const char *section, const char *name)
{
    int i;
    for (i = 0; i < robot_param_field_count; i++) {
        const RobotParamField *f = &robot_param_fields[i];
        if ((section == NULL || strcmp(f->section, section) == 0) &&
            strcmp(f->name, name) == 0)
            return f;
    }
    return NULL;
}

double *robot_param_ref(RobotParameter *p, const RobotParamField *f)
{
    return (double *)((char *)p + f->offset);
}

double robot_param_get(const RobotParameter *p, const RobotParamField *f)
{
    return *(const double *)((const char *)p + f->offset);
}
