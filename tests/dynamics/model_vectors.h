/* model_vectors.h -- a purpose-built reader for the "inverse_dynamics" records of
 * shared/vectors/model-vectors.json (arrays of numbers and a true/false flag), with the
 * tolerance assertions of tolerance.h. Header-only: every tests/<area>/test_*.c is its own
 * program. */
#ifndef MODEL_VECTORS_H
#define MODEL_VECTORS_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "tests/dynamics/tolerance.h"

#define MV_MAX 32
#define MV_PATH_DEFAULT "../shared/vectors/model-vectors.json"

typedef struct MvRecord {
    double theta[4], dtheta[4], ddtheta[4], tau[4];
    int friction;
} MvRecord;

/* Reads n numbers of the array that follows "key": after *pos; advances *pos. */
static inline int mv_array(const char *text, const char **pos, const char *key, double *out, int n)
{
    char pattern[64];
    const char *p;
    int i;
    (void)text;
    snprintf(pattern, sizeof pattern, "\"%s\"", key);
    p = strstr(*pos, pattern);
    if (p == NULL || (p = strchr(p, '[')) == NULL)
        return -1;
    p++;
    for (i = 0; i < n; i++) {
        char *end;
        out[i] = strtod(p, &end);
        if (end == p)
            return -1;
        p = end;
        while (*p == ' ' || *p == '\n' || *p == ',' || *p == '\t' || *p == '\r')
            p++;
    }
    if (*p != ']')
        return -1;
    *pos = p;
    return 0;
}

static inline int mv_flag(const char **pos, const char *key, int *out)
{
    char pattern[64];
    const char *p;
    snprintf(pattern, sizeof pattern, "\"%s\"", key);
    if ((p = strstr(*pos, pattern)) == NULL || (p = strchr(p, ':')) == NULL)
        return -1;
    while (*++p == ' ')
        ;
    if (strncmp(p, "true", 4) == 0)
        *out = 1;
    else if (strncmp(p, "false", 5) == 0)
        *out = 0;
    else
        return -1;
    *pos = p;
    return 0;
}

static inline char *mv_slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (f == NULL)
        return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    if (buf)
        buf[n] = '\0';
    fclose(f);
    return buf;
}

static inline const char *mv_path(void)
{
    return getenv("MODEL_VECTORS") ? getenv("MODEL_VECTORS") : MV_PATH_DEFAULT;
}

/* How many inverse_dynamics records the file holds (its "ddtheta" keys, a key no other
 * section uses), independent of the parser below: -1 when the file cannot be read. */
static inline int mv_count(void)
{
    char *text = mv_slurp(mv_path());
    const char *p;
    int n = 0;
    if (text == NULL)
        return -1;
    for (p = strstr(text, "\"inverse_dynamics\""); p && (p = strstr(p, "\"ddtheta\"")); p++)
        n++;
    free(text);
    return n;
}

/* Loads every inverse_dynamics record; path from $MODEL_VECTORS or the default (tests run
 * from the repository root). Returns the count, -1 when the file cannot be read. */
static inline int mv_load(MvRecord *rec, int max)
{
    char *text = mv_slurp(mv_path());
    const char *pos;
    int n = 0;
    if (text == NULL)
        return -1;
    pos = strstr(text, "\"inverse_dynamics\"");
    while (pos && n < max && strstr(pos, "\"theta\"")) {
        MvRecord *r = &rec[n];
        if (mv_array(text, &pos, "theta", r->theta, 4) || mv_array(text, &pos, "dtheta", r->dtheta, 4) ||
            mv_array(text, &pos, "ddtheta", r->ddtheta, 4) || mv_flag(&pos, "friction", &r->friction) ||
            mv_array(text, &pos, "tau", r->tau, 4))
            break;
        n++;
    }
    free(text);
    return n;
}

#endif
