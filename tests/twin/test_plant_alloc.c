/* test_plant_alloc.c -- the plant allocates only in plant_create: malloc, calloc and
 * realloc are interposed (this program's definitions win over libc's for every library,
 * SUNDIALS included; under AddressSanitizer its allocation hook counts instead) and
 * counted over 2 s of steps that go through every path: sliding, sticking, breaking loose,
 * brakes, an end stop, a model-range failure. */
#define _GNU_SOURCE
#include "tests/dynamics/tolerance.h"
#include "twin/robot_plant.h"

static long allocations;

#if defined(__SANITIZE_ADDRESS__)
/* Under AddressSanitizer (make test-sanitize) malloc is the sanitizer's and must not be
 * interposed: count through its allocation hook instead, which sees every allocation. */
/* Exported by libasan (clang's sanitizer/allocator_interface.h declares it; GCC 12 ships no
 * such header). */
int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void *, size_t),
                                              void (*free_hook)(const volatile void *));

static void count_malloc(const volatile void *p, size_t n)
{
    (void)p;
    (void)n;
    allocations++;
}

static void count_nothing(const volatile void *p)
{
    (void)p;
}

static void install_counter(void)
{
    __sanitizer_install_malloc_and_free_hooks(count_malloc, count_nothing);
}
#else
extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t a, size_t b);
extern void *__libc_realloc(void *p, size_t n);

void *malloc(size_t n)
{
    allocations++;
    return __libc_malloc(n);
}

void *calloc(size_t a, size_t b)
{
    allocations++;
    return __libc_calloc(a, b);
}

void *realloc(void *p, size_t n)
{
    allocations++;
    return __libc_realloc(p, n);
}

static void install_counter(void)
{
}
#endif

static void test_no_allocation_after_create(void **state)
{
    PlantParams pp;
    RobotPlant *pl;
    double th0[4] = {0.1, 0.2, 0.3, 0.0};
    int brakes[4] = {0, 0, 0, 0}, k, i;
    long before, seen[4] = {0, 0, 0, 0};
    PlantStats st;
    (void)state;
    install_counter();
    plant_params_default(&pp);
    before = allocations;
    pl = plant_create(&pp, th0, NULL);
    assert_non_null(pl);
    assert_true(allocations > before); /* the counter works: create does allocate */
    before = allocations;
    for (k = 0; k < 40000; k++) {
        double cur[4];
        PlantStatus s;
        for (i = 0; i < 4; i++) /* +-0.4 N m about a lift: slides, sticks, reverses */
            cur[i] = (-0.17 + 0.4 * sin(1e-3 * k + i)) / pp.torque_constant[i];
        if (k >= 30000) /* drive axis 1 into its upper stop: 1.6 N m motor side */
            cur[0] = 1.6 / pp.torque_constant[0];
        if (k >= 36000) /* lift all arms into the 4th-axis shaft's range limit */
            for (i = 0; i < 3; i++)
                cur[i] = -1.6 / pp.torque_constant[i];
        brakes[1] = (k / 5000) % 2;
        s = plant_step(pl, cur, brakes, 50e-6, NULL);
        seen[s]++;
    }
    assert_int_equal(allocations, before);
    plant_stats(pl, &st);
    assert_true(st.stick_events > 0 && st.slip_events > 0 && st.end_stop_hits > 0);
    assert_true(seen[PLANT_END_STOP] > 0 && seen[PLANT_SOLVER] > 0);
    plant_destroy(pl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_allocation_after_create),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
