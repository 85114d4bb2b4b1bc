/* fuzz_param_file.c -- fuzz target of the parameter file reader: the input becomes a file
 * (the reader takes a path), loaded over the MODEL.md defaults. */
#define _GNU_SOURCE /* mkstemp */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "params/param_file.h"
#include "tests/fuzz/fuzz_harness.h"

static char path[64];

/* A fresh temporary file per input, removed by the caller after the load. */
static int write_input(const uint8_t *data, size_t size)
{
    snprintf(path, sizeof path, "/tmp/fuzz_param_file.XXXXXX");
    int fd = mkstemp(path);
    if (fd < 0)
        return -1;
    FILE *f = fdopen(fd, "wb");
    if (!f) {
        close(fd);
        unlink(path);
        return -1;
    }
    size_t n = fwrite(data, 1, size, f);
    if (fclose(f) != 0 || n != size) {
        unlink(path);
        return -1;
    }
    return 0;
}

int fuzz_param_file(const uint8_t *data, size_t size)
{
    RobotParameter P, def;
    ParseError err;
    robot_param_default(&def);
    P = def;
    if (write_input(data, size) != 0)
        return 0; /* the host's problem (a full /tmp), not the reader's */
    memset(&err, 0, sizeof err);
    int rc = robot_param_load(path, &P, &err);
    unlink(path);
    if (rc != 0) {
        FUZZ_CHECK(memcmp(&P, &def, sizeof P) == 0); /* a refused file changes nothing */
        FUZZ_CHECK(memchr(err.reason, '\0', sizeof err.reason) != NULL);
        FUZZ_CHECK(err.reason[0] != '\0' && err.code != PARSE_OK);
        /* What the error quotes of the input reaches a terminal: no control byte raw. */
        FUZZ_CHECK(fuzz_printable(err.reason) && fuzz_printable(err.section) &&
                   fuzz_printable(err.key));
        return 0;
    }
    for (int i = 0; i < robot_param_field_count; i++)
        FUZZ_CHECK(isfinite(robot_param_get(&P, &robot_param_fields[i])));
    FUZZ_CHECK(robot_param_validate(&P, &err) == 0);
    return 0;
}
