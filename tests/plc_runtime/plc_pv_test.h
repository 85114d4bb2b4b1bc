/* plc_pv_test.h -- what the process-variable tests share: the RobotParameter STRUCT descriptor
 * built from robot_param_fields[] (the runtime core knows nothing of robots: only the tests and
 * the application make this bridge), a "version" pattern that fills every field from one
 * counter, and thread pinning. Include after <cmocka.h>, with _GNU_SOURCE defined. */
#ifndef PLC_PV_TEST_H
#define PLC_PV_TEST_H

#include <pthread.h>
#include <sched.h>

#include "plc_runtime/plc_types.h"
#include "robot/robot_param.h"

#define ROBOT_FIELDS_MAX 128
static PlcMember robot_members[ROBOT_FIELDS_MAX];
static PlcType robot_type;

/* The STRUCT RobotParameter: one LREAL member per parameter field, with its unit. */
static inline const PlcType *robot_param_type(void)
{
    assert_true(robot_param_field_count <= ROBOT_FIELDS_MAX);
    for (int i = 0; i < robot_param_field_count; i++) {
        const RobotParamField *f = &robot_param_fields[i];
        robot_members[i] = (PlcMember){f->name, f->offset, &plc_type_lreal, f->unit};
    }
    robot_type = (PlcType){PLC_T_STRUCT, "RobotParameter", sizeof(RobotParameter), 0, 0, NULL,
                           robot_members, (uint32_t)robot_param_field_count, NULL, 0};
    return &robot_type;
}

/* Field i of version k: distinct per field and per version, exact in a double. */
static inline double robot_version_value(uint64_t k, int i) { return (double)k * 1000.0 + i; }

static inline void robot_fill_version(RobotParameter *p, uint64_t k)
{
    for (int i = 0; i < robot_param_field_count; i++)
        *robot_param_ref(p, &robot_param_fields[i]) = robot_version_value(k, i);
}

/* The version every field of p is from, or -1 if they are not all from one. */
static inline long long robot_version_of(const RobotParameter *p)
{
    double k = (robot_param_get(p, &robot_param_fields[0]) - 0) / 1000.0;
    for (int i = 0; i < robot_param_field_count; i++)
        if (robot_param_get(p, &robot_param_fields[i]) != robot_version_value((uint64_t)k, i))
            return -1;
    return (long long)k;
}

/* Pin a thread to cpu where the machine allows it (one CPU: both share it). */
static inline void pv_test_pin(pthread_t t, int cpu)
{
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_setaffinity_np(t, sizeof set, &set);
}

#endif
