/* test_fuzz_replay.c -- `make test` replays the committed fuzz corpus: every file of
 * tests/fuzz/corpus/<target>/ through its target (tests/fuzz/fuzz_harness.h), each in a
 * child process, so an input that crashes or breaks an invariant fails the test by name.
 * Findings of `make fuzz` campaigns are committed there as regression inputs. */
#define _GNU_SOURCE
#include <dirent.h>
#include <fcntl.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>
#include "tests/fuzz/fuzz_harness.h"

#define CORPUS "tests/fuzz/corpus/"
#define INPUT_MAX (1 << 20)

/* One input in a child; 0 when it passed, else the wait status. */
static int replay_one(int (*entry)(const uint8_t *, size_t), const char *path)
{
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        static uint8_t buf[INPUT_MAX];
        FILE *f = fopen(path, "rb");
        if (!f)
            _exit(99);
        size_t n = fread(buf, 1, sizeof buf, f);
        fclose(f);
        fuzz_report_fd = dup(2); /* the findings; the parsers' own messages go nowhere */
        int null = open("/dev/null", O_WRONLY);
        if (null >= 0)
            dup2(null, 2);
        entry(buf, n);
        _exit(0);
    }
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    return WIFEXITED(st) && WEXITSTATUS(st) == 0 ? 0 : (st ? st : -1);
}

static void replay(const char *target, int (*entry)(const uint8_t *, size_t))
{
    char dir[256], path[512];
    snprintf(dir, sizeof dir, CORPUS "%s", target);
    DIR *d = opendir(dir);
    if (!d)
        fail_msg("no corpus %s", dir);
    int n = 0, failed = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        int st = replay_one(entry, path);
        if (st != 0) {
            print_error("%s: %s %d\n", path, WIFSIGNALED(st) ? "killed by signal" : "exit status",
                        WIFSIGNALED(st) ? WTERMSIG(st) : WEXITSTATUS(st));
            failed++;
        }
        n++;
    }
    closedir(d);
    print_message("%s: %d inputs replayed, %d failed\n", target, n, failed);
    assert_true(n >= 3); /* the seeds at least: an empty corpus tests nothing */
    assert_int_equal(failed, 0);
}

static void test_param_file_corpus(void **state)
{
    (void)state;
    replay("param_file", fuzz_param_file);
}

static void test_task_config_corpus(void **state)
{
    (void)state;
    replay("task_config", fuzz_task_config);
}

static void test_cli_numbers_corpus(void **state)
{
    (void)state;
    replay("cli_numbers", fuzz_cli_numbers);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_param_file_corpus),
        cmocka_unit_test(test_task_config_corpus),
        cmocka_unit_test(test_cli_numbers_corpus),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
