/* plant_vector.h -- the vector operations ARKODE calls on every step of the plant, compiled
 * with the project's flags for its serial N_Vector (8 components: theta, dtheta). The Debian
 * SUNDIALS 6.4 library is built without optimisation, so its serial kernels cost more than
 * the arithmetic. Same results bit for bit: the same sums in the same order. */
#ifndef PLANT_VECTOR_H
#define PLANT_VECTOR_H

#include <sundials/sundials_nvector.h>

/* Replaces the per-step operations of v (a serial N_Vector, fused operations enabled)
 * with these; clones made afterwards (the integrators' own vectors) inherit them.
 * Returns 0, or -1 when v is not a serial vector with an operation table. */
int plant_vector_ops(N_Vector v);

#endif
