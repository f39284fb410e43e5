/* The portable traversals: accel/bvh_traverse.h over the tests of
 * accel/bvh_ray_scalar.h. */
#include "accel/bvh_ray_scalar.h"

#define BVH_FN(name) name##_scalar
#define BVH_TARGET
#include "accel/bvh_traverse.h"
