/* The AVX2 traversals: accel/bvh_traverse.h over the tests of
 * accel/bvh_ray_avx2.h. */
#include "accel/bvh_kernels.h"

#ifdef BVH_HAVE_AVX2
#include "accel/bvh_ray_avx2.h"

#define BVH_FN(name) name##_avx2
#include "accel/bvh_traverse.h"

#else
/* ISO C wants something in a translation unit */
typedef int bvh_kernels_avx2_empty;
#endif
