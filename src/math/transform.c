#include "math/transform.h"

static void mat_mul(double out[3][3], double a[3][3], double b[3][3])
{
	double r[3][3];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			out[i][j] = r[i][j];
}

void transform_from_pivot(struct transform *xf, const struct srt_pivot *pivot)
{
	const double k = 3.14159265358979323846 / 180.0;
	double cx = cos(pivot->rotate_deg.x * k), sx = sin(pivot->rotate_deg.x * k);
	double cy = cos(pivot->rotate_deg.y * k), sy = sin(pivot->rotate_deg.y * k);
	double cz = cos(pivot->rotate_deg.z * k), sz = sin(pivot->rotate_deg.z * k);
	double rx[3][3] = {{1, 0, 0}, {0, cx, -sx}, {0, sx, cx}};
	double ry[3][3] = {{cy, 0, sy}, {0, 1, 0}, {-sy, 0, cy}};
	double rz[3][3] = {{cz, -sz, 0}, {sz, cz, 0}, {0, 0, 1}};
	double m[3][3];

	/* x first, then y, then z: R = Rz * Ry * Rx */
	mat_mul(m, ry, rx);
	mat_mul(xf->m, rz, m);
	xf->t = v3(pivot->translate.x, pivot->translate.y, pivot->translate.z);
	xf->s = pivot->scale;
}
