/* Rigid poses (the public struct srt_pose and srt_pose_* in sewerrt.h),
 * and what the library's other parts need of them. */
#ifndef SRT_MATH_POSE_H
#define SRT_MATH_POSE_H

#include <stdbool.h>

#include "sewerrt/sewerrt.h"

/* The unit quaternion (x, y, z, w), w >= 0, of rotation matrix r. */
void pose_quat_from_rotation(double r[3][3], double q[4]);
/* Every component finite, the quaternion non-zero. */
bool pose_finite(struct srt_pose p);

#endif
