/* soak_heap.c -- the soak's heap watch: malloc, calloc and realloc of the whole process
 * (the runtime, the tasks, the twin and CVODE, which are shared libraries too) counted by
 * interposing glibc's allocator in the executable, and the bytes in use (mallinfo2). Not
 * built under a sanitizer (it brings its own allocator): then only mallinfo2 is read. */
#define _GNU_SOURCE
#include "tests/soak/soak_heap.h"

#include <malloc.h>
#include <stddef.h>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SOAK_HEAP_COUNT 0
#else
#define SOAK_HEAP_COUNT 1
#endif

static volatile long long allocs;   /* only the emulator's thread allocates in a soak */

#if SOAK_HEAP_COUNT
extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t m);
extern void *__libc_realloc(void *p, size_t n);
extern void __libc_free(void *p);

void *malloc(size_t n)
{
    allocs++;
    return __libc_malloc(n);
}

void *calloc(size_t n, size_t m)
{
    allocs++;
    return __libc_calloc(n, m);
}

void *realloc(void *p, size_t n)
{
    allocs++;
    return __libc_realloc(p, n);
}

void free(void *p)
{
    __libc_free(p);
}
#endif

int soak_heap_counting(void)
{
    return SOAK_HEAP_COUNT;
}

long long soak_heap_allocs(void)
{
    return allocs;
}

long long soak_heap_bytes(void)
{
    struct mallinfo2 mi = mallinfo2();
    return (long long)(mi.uordblks + mi.hblkhd);
}
