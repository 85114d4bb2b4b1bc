/* plc_test.h -- what the runtime tests share: a runtime made from a configuration text
 * (parsed into *cfg, programs resolved, logs silenced), before or after its init. Include
 * after <cmocka.h>. */
#ifndef PLC_TEST_H
#define PLC_TEST_H

#include "plc_runtime/plc_runtime.h"

/* Parse text into *cfg and create the runtime; any error fails the test, naming it. */
static inline PlcRuntime *plc_test_create(PlcConfig *cfg, const char *text, int emulated,
                                          int stub_missing)
{
    char err[PARSE_ERROR_TEXT_MAX];
    ParseError perr;
    if (plc_config_parse_string(cfg, text, "test.cfg", &perr) != 0)
        fail_msg("config: %s", parse_error_text(&perr, err, sizeof err));
    PlcRuntime *rt = plc_runtime_create_ex(cfg, emulated, stub_missing, err, sizeof err);
    if (!rt)
        fail_msg("create: %s", err);
    rt->log_file = NULL;
    return rt;
}

/* The same, with every init function run. */
static inline PlcRuntime *plc_test_start(PlcConfig *cfg, const char *text, int emulated,
                                         int stub_missing)
{
    char err[PLC_ERR_MAX + 128];
    PlcRuntime *rt = plc_test_create(cfg, text, emulated, stub_missing);
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    return rt;
}

/* The whole of a temporary file (a program log) as a string in buf; closes f. */
static inline void plc_test_read_log(FILE *f, char *buf, size_t len)
{
    rewind(f);
    size_t n = fread(buf, 1, len - 1, f);
    buf[n] = '\0';
    fclose(f);
}

#endif
