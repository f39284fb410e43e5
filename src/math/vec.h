/* Vectors, points and colours: double precision, passed by value. */
#ifndef SRT_MATH_VEC_H
#define SRT_MATH_VEC_H

#include <math.h>
#include <stdbool.h>

struct vec3 {
	double x, y, z;
};

static inline struct vec3 v3(double x, double y, double z)
{
	return (struct vec3){x, y, z};
}
static inline struct vec3 v3_add(struct vec3 a, struct vec3 b)
{
	return v3(a.x + b.x, a.y + b.y, a.z + b.z);
}
static inline struct vec3 v3_sub(struct vec3 a, struct vec3 b)
{
	return v3(a.x - b.x, a.y - b.y, a.z - b.z);
}
static inline struct vec3 v3_scale(struct vec3 a, double s)
{
	return v3(a.x * s, a.y * s, a.z * s);
}
static inline struct vec3 v3_div(struct vec3 a, double s)
{
	return v3(a.x / s, a.y / s, a.z / s);
}
static inline struct vec3 v3_mul(struct vec3 a, struct vec3 b)
{
	return v3(a.x * b.x, a.y * b.y, a.z * b.z);
}
/* a + b * s */
static inline struct vec3 v3_madd(struct vec3 a, struct vec3 b, double s)
{
	return v3(a.x + b.x * s, a.y + b.y * s, a.z + b.z * s);
}
static inline struct vec3 v3_neg(struct vec3 a)
{
	return v3(-a.x, -a.y, -a.z);
}
static inline double v3_dot(struct vec3 a, struct vec3 b)
{
	return a.x * b.x + a.y * b.y + a.z * b.z;
}
static inline struct vec3 v3_cross(struct vec3 a, struct vec3 b)
{
	return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z,
		  a.x * b.y - a.y * b.x);
}
static inline double v3_len(struct vec3 a)
{
	return sqrt(v3_dot(a, a));
}
/* Unit vector; the zero vector stays zero (callers validate input). */
static inline struct vec3 v3_norm(struct vec3 a)
{
	double l = v3_len(a);
	return l > 0.0 ? v3_scale(a, 1.0 / l) : a;
}
/* The angle between a and b (any lengths > 0), accurate near 0 and pi as
 * acos of the dot product is not. */
static inline double v3_angle(struct vec3 a, struct vec3 b)
{
	return atan2(v3_len(v3_cross(a, b)), v3_dot(a, b));
}
/* fmax and fmin to the bit (the number where one side is NaN), inline:
 * without -ffinite-math-only GCC calls libm's for them, on every hit and
 * shadow ray. */
static inline double max_num(double a, double b)
{
	return a >= b || b != b ? a : b;
}
static inline double min_num(double a, double b)
{
	return a <= b || b != b ? a : b;
}
static inline double v3_maxabs(struct vec3 a)
{
	return max_num(fabs(a.x), max_num(fabs(a.y), fabs(a.z)));
}
static inline bool v3_finite(struct vec3 a)
{
	/* x - x is 0 for a finite x and NaN for an infinite or NaN one: one
	 * compare for all three, where isfinite branches per component (on
	 * every ray of the hierarchy's set-up) */
	return (a.x - a.x) + (a.y - a.y) + (a.z - a.z) == 0.0;
}
static inline double v3_comp(struct vec3 a, int axis)
{
	return axis == 0 ? a.x : axis == 1 ? a.y : a.z;
}

/* Colours share the layout; a separate name keeps intent readable. */
struct rgb {
	double r, g, b;
};

static inline struct rgb rgb(double r, double g, double b)
{
	return (struct rgb){r, g, b};
}
static inline struct rgb rgb_add(struct rgb a, struct rgb b)
{
	return rgb(a.r + b.r, a.g + b.g, a.b + b.b);
}
static inline struct rgb rgb_mul(struct rgb a, struct rgb b)
{
	return rgb(a.r * b.r, a.g * b.g, a.b * b.b);
}
static inline struct rgb rgb_scale(struct rgb a, double s)
{
	return rgb(a.r * s, a.g * s, a.b * s);
}
/* a + b * s */
static inline struct rgb rgb_madd(struct rgb a, struct rgb b, double s)
{
	return rgb(a.r + b.r * s, a.g + b.g * s, a.b + b.b * s);
}

#endif
