/* cli_run.h -- how the CLI tests run one of the project's executables as a user would: its
 * command line through the shell, what it printed on stdout and stderr, its exit status.
 * Header-only; include it after <cmocka.h> (it asserts with cmocka's macros). */
#ifndef TESTS_SUPPORT_CLI_RUN_H
#define TESTS_SUPPORT_CLI_RUN_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* Runs "BIN ARGS 2>&1"; out gets what it printed, NUL-terminated (cut at n - 1 bytes).
 * Returns the exit status, or -1 when a signal ended it. */
static inline int cli_run(const char *bin, const char *args, char *out, size_t n)
{
    char cmd[2048];
    FILE *p;
    size_t k;
    int st;
    assert_true(snprintf(cmd, sizeof cmd, "%s %s 2>&1", bin, args) < (int)sizeof cmd);
    p = popen(cmd, "r");
    assert_non_null(p);
    k = fread(out, 1, n - 1, p);
    out[k] = '\0';
    st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Fails the test, showing the whole output, unless out contains text. */
static inline void cli_expect(const char *out, const char *text)
{
    if (!strstr(out, text))
        fail_msg("output lacks '%s':\n%s", text, out);
}

/* $BUILD/bin/NAME (BUILD defaults to "build") into path; 0 when it is an executable. */
static inline int cli_binary(const char *name, char *path, size_t n)
{
    const char *build = getenv("BUILD");
    snprintf(path, n, "%s/bin/%s", build ? build : "build", name);
    return access(path, X_OK) == 0 ? 0 : -1;
}

/* The number after "key": in a JSON line of out (index i of an array; 0 for a scalar).
 * Fails the test, showing the output, when the key is missing. */
static inline double cli_json_number(const char *out, const char *key, int i)
{
    char k[64];
    const char *p;
    int j;
    snprintf(k, sizeof k, "\"%s\": ", key);
    p = strstr(out, k);
    if (!p)
        fail_msg("no %s in:\n%s", key, out);
    p += strlen(k);
    if (*p == '[')
        p++;
    for (j = 0; j < i; j++) {
        p = strchr(p, ',');
        assert_non_null(p);
        p++;
    }
    return strtod(p, NULL);
}

#endif
