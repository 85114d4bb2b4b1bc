/* soak_heap.h -- the soak's heap watch: allocations counted since the process started and
 * the bytes in use, so a run can show its cyclic phase allocates nothing. */
#ifndef SOAK_HEAP_H
#define SOAK_HEAP_H

int soak_heap_counting(void);     /* 1: soak_heap_allocs counts (not under a sanitizer) */
long long soak_heap_allocs(void); /* malloc + calloc + realloc calls so far */
long long soak_heap_bytes(void);  /* bytes in use (mallinfo2: arena + mmapped) */

#endif
