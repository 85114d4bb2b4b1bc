/* exper.c -- the experiments by name and their JSON report: {"experiment": NAME, "measured":
 * {...}, "true": {...}, "figures": {...}}, the same keys in "measured" and "true" ("true" is
 * the plant's own value, null where the plant has none). */
#include <math.h>
#include <string.h>

#include "twin/experiments/exper_internal.h"

static const struct {
    const char *name;
    ExperFn fn;
} table[] = {
    {"torque-constant", exper_torque_constant},
    {"coulomb", exper_coulomb},
    {"speed-friction", exper_speed_friction},
    {"acceleration", exper_acceleration},
    {"varying-acceleration", exper_varying_acceleration},
    {"step", exper_step},
    {"feedforward", exper_feedforward},
    {"identify", exper_identify},
};

const char *const exper_names[] = {"torque-constant", "coulomb", "speed-friction",
                                   "acceleration", "varying-acceleration", "step",
                                   "feedforward", "identify", NULL};

ExperFn exper_find(const char *name)
{
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(table[i].name, name) == 0)
            return table[i].fn;
    return NULL;
}

int exper_run(const char *name, const ExperSetup *s, ExperResult *r)
{
    memset(r, 0, sizeof *r);
    ExperFn fn = exper_find(name);
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (fn == table[i].fn)
            r->experiment = table[i].name;
    if (!fn) {
        snprintf(r->why, sizeof r->why, "unknown experiment '%s'", name);
        return -1;
    }
    return fn(s, r);
}

void exper_put(ExperResult *r, const char *key, double measured, double truth)
{
    if (r->n < EXPER_KEYS_MAX) {
        r->key[r->n] = key;
        r->measured[r->n] = measured;
        r->truth[r->n] = truth;
        r->n++;
    }
}

void exper_fig(ExperResult *r, const char *key, double value)
{
    if (r->nfig < EXPER_KEYS_MAX) {
        r->fig_key[r->nfig] = key;
        r->fig[r->nfig] = value;
        r->nfig++;
    }
}

static void print_number(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.6g", v);
    else
        fputs("null", f);
}

static void print_object(FILE *f, const char *const *key, const double *v, int n)
{
    fputc('{', f);
    for (int i = 0; i < n; i++) {
        fprintf(f, "%s\"%s\": ", i ? ", " : "", key[i]);
        print_number(f, v[i]);
    }
    fputc('}', f);
}

void exper_print_json(FILE *f, const ExperResult *r)
{
    fprintf(f, "{\"experiment\": \"%s\", \"measured\": ", r->experiment);
    print_object(f, r->key, r->measured, r->n);
    fputs(", \"true\": ", f);
    print_object(f, r->key, r->truth, r->n);
    fputs(", \"figures\": ", f);
    print_object(f, r->fig_key, r->fig, r->nfig);
    fputs("}\n", f);
}

static double lookup(const char *const *key, const double *v, int n, const char *k)
{
    for (int i = 0; i < n; i++)
        if (strcmp(key[i], k) == 0)
            return v[i];
    return NAN;
}

double exper_measured(const ExperResult *r, const char *k) { return lookup(r->key, r->measured, r->n, k); }
double exper_true(const ExperResult *r, const char *k) { return lookup(r->key, r->truth, r->n, k); }
double exper_figure(const ExperResult *r, const char *k) { return lookup(r->fig_key, r->fig, r->nfig, k); }
