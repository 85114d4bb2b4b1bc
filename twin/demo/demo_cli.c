/* demo_cli.c -- `plc demo MOVE [--ff ...] [--emulate x20cp1486] [--config FILE] [--plant FILE]
 * [--profile] [--speed] [--record FILE] [--plot DIR]`: options, the run, one JSON object per
 * measured motion on stdout. plc_main.c dispatches here (as to plc_experiment_main); the
 * runtime core never includes twin/. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "twin/demo/demo.h"
#include "tasks/model_interface.h"

static const char *const FF_NAME[] = {"none", "param", "dm", "exact"};

static void usage(FILE *f)
{
    fputs("usage: plc demo MOVE [--ff none|param|dm|exact] [--emulate x20cp1486] [--config FILE]\n"
          "                [--plant FILE] [--profile] [--speed]\n"
          "MOVE: thesis-80 (home -> (-0.1, -0.75, 0.3) m at 80 m/s^2, default ff dm),\n"
          "      thesis-100 (the same at 100 m/s^2, default ff exact),\n"
          "      thesis-160 (home -> (0.3, -0.8, 0) m at 160 m/s^2, default ff param),\n"
          "      thesis-circle (one turn r = 0.2 m about (0, -0.7, 0), 16 rad/s, 800 rad/s^2,\n"
          "      default ff dm), tour (all of them, 100 also without ff, home between)\n"
          "From power-on: motors on (8.3 order), home, the move, 0.1 s at rest; the whole task\n"
          "table (default " "tasks/tasks.cfg" ", [io] driver = twin) on the emulated X20CP1486\n"
          "timeline: deterministic, the same output every run (there is no real-time mode).\n"
          "--plant: the true robot of the twin (e.g. twin/examples/plant-payload.params)\n"
          "--profile: the profile table of the run, printed before the JSON\n"
          "--record: every class-#1 cycle into an LCM event log ([service lcm], services/lcm/)\n"
          "--plot: records into DIR/MOVE.lcmlog and draws the chapter-10 figures into DIR\n"
          "      (services/lcm/lcm_plots.py, the project's .venv)\n"
          "--speed: adds wall_s, cpu_s, emulated_per_real and emulated_per_cpu (the motion\n"
          "      window's emulated seconds per host second, wall and CPU) and the whole run's\n"
          "      to each object: host figures, not deterministic\n"
          "prints one JSON object per motion: reached, max_pos_error_m, rms_pos_error_m,\n"
          "peak_torque_nm, peak_speed_rad_s, rms_ff_error_nm (per axis, motor side), overruns, ...;\n"
          "exit 0 (every motion reached), 2 (a motion not reached or an overrun), 1 (bad input)\n",
          f);
}

static void put4(const char *key, const double v[DEMO_AXES])
{
    printf(", \"%s\": [%.6g, %.6g, %.6g, %.6g]", key, v[0], v[1], v[2], v[3]);
}

static void print_json(const DemoFigures *f, const DemoResult *r, int speed)
{
    printf("{\"move\": \"%s\", \"ff\": \"%s\", \"emulated\": \"x20cp1486\", \"reached\": %s, "
           "\"in_workspace\": %s, \"final_error_m\": %.6g, \"max_pos_error_m\": %.6g, "
           "\"rms_pos_error_m\": %.6g", f->move, FF_NAME[f->ff & 3], f->reached ? "true" : "false",
           f->in_workspace ? "true" : "false", f->final_error_m, f->max_pos_error_m,
           f->rms_pos_error_m);
    put4("peak_torque_nm", f->peak_torque_nm);
    put4("peak_speed_rad_s", f->peak_speed_rad_s);
    put4("rms_ff_error_nm", f->rms_ff_error_nm);
    printf(", \"duration_s\": %.4f, \"samples\": %ld, \"overruns\": %llu", f->duration_s,
           f->samples, (unsigned long long)r->overruns);
    if (speed)   /* host figures: the motion window's, then the whole run's */
        printf(", \"wall_s\": %.4f, \"cpu_s\": %.4f, \"emulated_per_real\": %.1f, "
               "\"emulated_per_cpu\": %.1f, \"run_emulated_s\": %.3f, "
               "\"run_emulated_per_real\": %.1f", f->wall_s, f->cpu_s,
               f->wall_s > 0 ? f->duration_s / f->wall_s : 0.0,
               f->cpu_s > 0 ? f->duration_s / f->cpu_s : 0.0, r->emulated_s,
               r->wall_s > 0 ? r->emulated_s / r->wall_s : 0.0);
    printf(", \"error\": \"");
    for (const char *c = r->error; *c; c++)   /* a refusal text: quotes and backslashes escaped */
        printf(*c == '"' || *c == '\\' ? "\\%c" : "%c", *c);
    printf("\"}\n");
}

/* --plot: the figures of the log into dir, by the project's Python tool. 0, or -1 said why. */
static int draw(const char *log, const char *dir)
{
    const char *py = getenv("PLC_PYTHON");
    static char py_buf[1024], tool[1024], types[1024];
    if (!py) {
        snprintf(py_buf, sizeof py_buf, "%s/.venv/bin/python", PLC_SOURCE_DIR);
        py = py_buf;
    }
    snprintf(tool, sizeof tool, "%s/services/lcm/lcm_plots.py", PLC_SOURCE_DIR);
    snprintf(types, sizeof types, "%s", PLC_LCM_PY_DIR);
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "plc: demo: --plot: fork: %s\n", strerror(errno));
        return -1;
    }
    if (pid == 0) {
        char *args[] = {(char *)py, tool, "--types", types, "--out", (char *)dir, (char *)log, NULL};
        execv(py, args);
        fprintf(stderr, "plc: demo: --plot: cannot run %s: %s\n", py, strerror(errno));
        _exit(127);
    }
    int st;
    if (waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        fprintf(stderr, "plc: demo: --plot: %s %s failed\n", py, tool);
        return -1;
    }
    return 0;
}

int plc_demo_main(int argc, char **argv)
{
    DemoOptions o = {NULL, -1, NULL, NULL, 0, 0, NULL};
    const char *plot = NULL;
    static char log_path[1024];
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int valued = strcmp(a, "--ff") == 0 || strcmp(a, "--emulate") == 0 ||
                     strcmp(a, "--config") == 0 || strcmp(a, "--plant") == 0 ||
                     strcmp(a, "--record") == 0 || strcmp(a, "--plot") == 0;
        if (valued && i + 1 >= argc) {
            fprintf(stderr, "plc: demo: %s needs a value\n", a);
            return 1;
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--profile") == 0) {
            o.profile = 1;
        } else if (strcmp(a, "--speed") == 0) {
            o.speed = 1;
        } else if (strcmp(a, "--ff") == 0) {
            const char *v = argv[++i];
            o.ff = -2;
            for (int k = 0; k < 4; k++)
                if (strcmp(v, FF_NAME[k]) == 0)
                    o.ff = k;
            if (o.ff == -2) {
                fprintf(stderr, "plc: demo: --ff: unknown source '%s' (none, param, dm, exact)\n", v);
                return 1;
            }
        } else if (strcmp(a, "--emulate") == 0) {
            if (strcmp(argv[++i], "x20cp1486") != 0) {
                fprintf(stderr, "plc: demo: --emulate: unknown target '%s' (only x20cp1486)\n", argv[i]);
                return 1;
            }
        } else if (strcmp(a, "--config") == 0) {
            o.config = argv[++i];
        } else if (strcmp(a, "--plant") == 0) {
            o.plant = argv[++i];
        } else if (strcmp(a, "--record") == 0) {
            o.record = argv[++i];
        } else if (strcmp(a, "--plot") == 0) {
            plot = argv[++i];
        } else if (a[0] == '-' || o.move) {
            fprintf(stderr, "plc: demo: unexpected argument '%s'\n", a);
            usage(stderr);
            return 1;
        } else {
            o.move = a;
        }
    }
    if (!o.move) {
        usage(stderr);
        return 1;
    }
    if (plot) {
        if (o.record) {
            fprintf(stderr, "plc: demo: --plot records into DIR itself: not with --record\n");
            return 1;
        }
        if (mkdir(plot, 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "plc: demo: --plot %s: %s\n", plot, strerror(errno));
            return 1;
        }
        if ((size_t)snprintf(log_path, sizeof log_path, "%s/%s.lcmlog", plot, o.move) >= sizeof log_path) {
            fprintf(stderr, "plc: demo: --plot: the folder's name is too long\n");
            return 1;
        }
        o.record = log_path;
    }
    static DemoResult r;
    if (demo_run(&o, &r) != 0) {
        fprintf(stderr, "plc: demo: %s\n", r.error);
        if (strncmp(r.error, "unknown move", 12) == 0)
            usage(stderr);
        return 1;
    }
    int ok = r.overruns == 0 && !r.error[0];
    for (int i = 0; i < r.nseg; i++) {
        print_json(&r.seg[i], &r, o.speed);
        ok &= r.seg[i].reached;
    }
    if (r.error[0])
        fprintf(stderr, "plc: demo: %s\n", r.error);
    if (plot)
        fflush(stdout);   /* the figures' messages after the figures' numbers */
    if (plot && draw(log_path, plot) != 0)
        return 1;
    return ok ? 0 : 2;
}
