/* Rigid poses: a unit quaternion (x, y, z, w) and a translation, p_a =
 * R(q) p_b + t for a pose a_from_b. The rotation of a unit quaternion is
 * the Hamilton product q v q* (Shoemake, "Animating rotation with
 * quaternion curves", SIGGRAPH 1985), the convention of TUM, EuRoC,
 * Eigen, Kalibr and basalt. */
#include <math.h>

#include "core/error.h"
#include "math/pose.h"
#include "math/vec.h"

struct srt_pose srt_pose_identity(void)
{
	return (struct srt_pose){.q = {0, 0, 0, 1}};
}

/* q a b, Hamilton's product. */
static void quat_mul(const double a[4], const double b[4], double out[4])
{
	double x = a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1];
	double y = a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0];
	double z = a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3];
	double w = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
	out[0] = x;
	out[1] = y;
	out[2] = z;
	out[3] = w;
}

void srt_pose_rotation(struct srt_pose pose, double r[3][3])
{
	/* the unit quaternion's matrix; dividing by |q|^2 keeps it a
	 * rotation for a q a rounding off unit length */
	const double *q = pose.q;
	double n = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
	double s = n > 0 ? 2.0 / n : 0.0;
	double x = q[0], y = q[1], z = q[2], w = q[3];
	r[0][0] = 1 - s * (y * y + z * z);
	r[0][1] = s * (x * y - z * w);
	r[0][2] = s * (x * z + y * w);
	r[1][0] = s * (x * y + z * w);
	r[1][1] = 1 - s * (x * x + z * z);
	r[1][2] = s * (y * z - x * w);
	r[2][0] = s * (x * z - y * w);
	r[2][1] = s * (y * z + x * w);
	r[2][2] = 1 - s * (x * x + y * y);
}

static struct srt_vec3 rotate(double r[3][3], struct srt_vec3 p)
{
	return (struct srt_vec3){r[0][0] * p.x + r[0][1] * p.y + r[0][2] * p.z,
				 r[1][0] * p.x + r[1][1] * p.y + r[1][2] * p.z,
				 r[2][0] * p.x + r[2][1] * p.y + r[2][2] * p.z};
}

struct srt_vec3 srt_pose_apply(struct srt_pose a_from_b, struct srt_vec3 p)
{
	double r[3][3];
	srt_pose_rotation(a_from_b, r);
	struct srt_vec3 v = rotate(r, p);
	return (struct srt_vec3){v.x + a_from_b.t.x, v.y + a_from_b.t.y, v.z + a_from_b.t.z};
}

struct srt_pose srt_pose_compose(struct srt_pose ab, struct srt_pose bc)
{
	/* p_a = R_ab (R_bc p_c + t_bc) + t_ab */
	struct srt_pose ac = {.t = srt_pose_apply(ab, bc.t)};
	quat_mul(ab.q, bc.q, ac.q);
	return ac;
}

struct srt_pose srt_pose_inverse(struct srt_pose ab)
{
	/* p_b = R^T (p_a - t): the conjugate, and -R^T t */
	struct srt_pose ba = {.q = {-ab.q[0], -ab.q[1], -ab.q[2], ab.q[3]}};
	struct srt_vec3 t = srt_pose_apply(ba, ab.t);
	ba.t = (struct srt_vec3){-t.x, -t.y, -t.z};
	return ba;
}

void srt_pose_matrix(struct srt_pose pose, double m[4][4])
{
	double r[3][3];
	srt_pose_rotation(pose, r);
	const double t[3] = {pose.t.x, pose.t.y, pose.t.z};
	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < 3; j++)
			m[i][j] = r[i][j];
		m[i][3] = t[i];
		m[3][i] = 0;
	}
	m[3][3] = 1;
}

void pose_quat_from_rotation(double r[3][3], double q[4])
{
	/* Shepperd's method (J. Guidance and Control 1(3), 1978): the
	 * largest of w, x, y, z from the trace or a diagonal element, the
	 * others from off-diagonal sums, so no division by a small number */
	double tr = r[0][0] + r[1][1] + r[2][2];
	double x, y, z, w;
	if (tr >= r[0][0] && tr >= r[1][1] && tr >= r[2][2]) {
		double s = 2 * sqrt(1 + tr);
		w = s / 4;
		x = (r[2][1] - r[1][2]) / s;
		y = (r[0][2] - r[2][0]) / s;
		z = (r[1][0] - r[0][1]) / s;
	} else if (r[0][0] >= r[1][1] && r[0][0] >= r[2][2]) {
		double s = 2 * sqrt(1 + r[0][0] - r[1][1] - r[2][2]);
		x = s / 4;
		w = (r[2][1] - r[1][2]) / s;
		y = (r[0][1] + r[1][0]) / s;
		z = (r[0][2] + r[2][0]) / s;
	} else if (r[1][1] >= r[2][2]) {
		double s = 2 * sqrt(1 + r[1][1] - r[0][0] - r[2][2]);
		y = s / 4;
		w = (r[0][2] - r[2][0]) / s;
		x = (r[0][1] + r[1][0]) / s;
		z = (r[1][2] + r[2][1]) / s;
	} else {
		double s = 2 * sqrt(1 + r[2][2] - r[0][0] - r[1][1]);
		z = s / 4;
		w = (r[1][0] - r[0][1]) / s;
		x = (r[0][2] + r[2][0]) / s;
		y = (r[1][2] + r[2][1]) / s;
	}
	/* one sign for one rotation: w >= 0 */
	double sign = w < 0 ? -1.0 : 1.0;
	double n = sqrt(x * x + y * y + z * z + w * w);
	q[0] = sign * x / n;
	q[1] = sign * y / n;
	q[2] = sign * z / n;
	q[3] = sign * w / n;
}

bool srt_pose_from_matrix(const double rows[16], struct srt_pose *pose, struct srt_error *err)
{
	double m[4][4];
	for (int k = 0; k < 16; k++)
		m[k / 4][k % 4] = rows[k];
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			if (!isfinite(m[i][j]))
				return error_fail(err, SRT_ERR_INVALID,
						  "pose matrix: element [%d][%d] is not finite", i, j);
	if (m[3][0] != 0 || m[3][1] != 0 || m[3][2] != 0 || m[3][3] != 1)
		return error_fail(err, SRT_ERR_INVALID, "pose matrix: the last row must be 0 0 0 1");
	double r[3][3];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r[i][j] = m[i][j];
	/* R^T R = I to 1e-6, det +1: a rotation, not a reflection or a scale */
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double dot = r[0][i] * r[0][j] + r[1][i] * r[1][j] + r[2][i] * r[2][j];
			if (fabs(dot - (i == j)) > 1e-6)
				return error_fail(err, SRT_ERR_INVALID,
						  "pose matrix: the top-left 3 x 3 is not a rotation "
						  "(its columns %d and %d have dot product %.9g)",
						  i, j, dot);
		}
	double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
		     r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
		     r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
	if (det < 0)
		return error_fail(err, SRT_ERR_INVALID,
				  "pose matrix: the top-left 3 x 3 is a reflection (determinant %.9g)",
				  det);
	pose_quat_from_rotation(r, pose->q);
	pose->t = (struct srt_vec3){m[0][3], m[1][3], m[2][3]};
	return true;
}

bool pose_finite(struct srt_pose p)
{
	double n = 0;
	for (int k = 0; k < 4; k++) {
		if (!isfinite(p.q[k]))
			return false;
		n += p.q[k] * p.q[k];
	}
	return n > 0 && isfinite(p.t.x) && isfinite(p.t.y) && isfinite(p.t.z);
}
