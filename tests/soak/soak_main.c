/* soak_main.c -- `soak [--seed N] [--hours H | --minutes M | --seconds S] [--fault-mean S]
 * [--config FILE] [--quiet]`: one soak run (soak.h), its figures on stdout; exit 0 with no invariant
 * violated, 1 on a violation (the seed and the first violation printed: the same seed
 * replays it exactly), 2 on a bad option or a run that cannot start. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "tests/soak/soak.h"

static int number(const char *opt, const char *v, double *out)
{
    char *end;
    errno = 0;
    double x = strtod(v ? v : "", &end);
    if (!v || *end || errno || !(x > 0) || !isfinite(x)) {
        fprintf(stderr, "soak: %s needs a positive number, not '%s'\n", opt, v ? v : "");
        return -1;
    }
    *out = x;
    return 0;
}

int main(int argc, char **argv)
{
    SoakOptions o = {.virtual_s = 600.0, .verbose = 1};
    o.seed = (uint64_t)time(NULL);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x;
        if (strcmp(a, "--seed") == 0) {
            char *end;
            errno = 0;
            unsigned long long n = strtoull(v ? v : "", &end, 0);
            if (!v || !*v || *end || errno || *v == '-') {
                fprintf(stderr, "soak: --seed needs an unsigned integer, not '%s'\n", v ? v : "");
                return 2;
            }
            o.seed = n;
            i++;
        } else if (strcmp(a, "--hours") == 0 || strcmp(a, "--minutes") == 0 ||
                   strcmp(a, "--seconds") == 0) {
            if (number(a, v, &x) != 0)
                return 2;
            o.virtual_s = x * (a[2] == 'h' ? 3600.0 : a[2] == 'm' ? 60.0 : 1.0);
            if (o.virtual_s > 1e6) {
                fprintf(stderr, "soak: at most 1e6 s of virtual time\n");
                return 2;
            }
            i++;
        } else if (strcmp(a, "--fault-mean") == 0) {
            if (number(a, v, &o.fault_mean_s) != 0)   /* s of motion between faults */
                return 2;
            i++;
        } else if (strcmp(a, "--config") == 0 && v) {
            o.config = v;
            i++;
        } else if (strcmp(a, "--no-avoid") == 0) {
            o.no_avoid = 1;
        } else if (strcmp(a, "--trace") == 0) {
            o.trace = 1;
        } else if (strcmp(a, "--quiet") == 0) {
            o.verbose = 0;
        } else {
            fprintf(stderr, "usage: soak [--seed N] [--hours H | --minutes M | --seconds S] "
                    "[--fault-mean S] [--config FILE] [--quiet] [--trace] "
                    "[--no-avoid (no effect)]\n");
            return 2;
        }
    }
    if (o.fault_mean_s > 0)
        printf("soak: seed %" PRIu64 ", %.0f s virtual, a fault every %g s of motion (replay: "
               "soak --seed %" PRIu64 " --seconds %.0f --fault-mean %g)\n",
               o.seed, o.virtual_s, o.fault_mean_s, o.seed, o.virtual_s, o.fault_mean_s);
    else
        printf("soak: seed %" PRIu64 ", %.0f s virtual (replay: soak --seed %" PRIu64
               " --seconds %.0f)\n", o.seed, o.virtual_s, o.seed, o.virtual_s);
    fflush(stdout);
    SoakStats st;
    if (soak_run(&o, &st) != 0) {
        fprintf(stderr, "soak: %s\n", st.error);
        return 2;
    }
    soak_print(stdout, &st);
    return st.violations ? 1 : 0;
}
