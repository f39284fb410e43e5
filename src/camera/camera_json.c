/* The camera file: every intrinsic and extrinsic of a camera as JSON, in
 * the conventions of the model's origin (OpenCV's for its models), so that
 * a vision tool can read it. The layout is in docs/cameras.md, "Camera
 * files". Written as one of an output set (image/writer.c), all or
 * nothing. */
#include <cJSON.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "core/error.h"
#include "core/temp_file.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static cJSON *vec_json(struct vec3 v)
{
	const double a[3] = {v.x, v.y, v.z};
	return cJSON_CreateDoubleArray(a, 3);
}

/* OpenCV's rotation vector of R (Rodrigues): angle theta about the unit
 * axis, rvec = theta axis; acos((trace - 1) / 2) = theta. */
static struct vec3 rodrigues(double r[3][3])
{
	double tr = r[0][0] + r[1][1] + r[2][2];
	double c = fmax(-1.0, fmin(1.0, (tr - 1) / 2));
	double theta = acos(c);
	struct vec3 w = v3(r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]);
	double s = sin(theta);
	if (s > 1e-6)
		return v3_scale(w, theta / (2 * s));
	if (theta < 1.0)
		return v3_scale(w, 0.5); /* sin theta ~ theta */
	/* theta ~ pi: R ~ 2 a a^T - I, the axis from the diagonal, signs from
	 * the largest component's row */
	double a[3];
	int big = 0;
	for (int k = 0; k < 3; k++) {
		a[k] = sqrt(fmax(0.0, (r[k][k] + 1) / 2));
		if (a[k] > a[big])
			big = k;
	}
	for (int k = 0; k < 3; k++)
		if (k != big && r[big][k] + r[k][big] < 0)
			a[k] = -a[k];
	return v3_scale(v3_norm(v3(a[0], a[1], a[2])), theta);
}

static void add_extrinsics(cJSON *root, const struct camera *cam)
{
	/* OpenCV: X_cam = R X_world + t, the rows of R the camera axes
	 * (x right, y down = -up, z forward) in world coordinates */
	struct vec3 rows[3] = {cam->right, v3_neg(cam->up), cam->forward};
	double r[3][3];
	for (int k = 0; k < 3; k++) {
		r[k][0] = rows[k].x;
		r[k][1] = rows[k].y;
		r[k][2] = rows[k].z;
	}
	struct vec3 t = v3_neg(v3(v3_dot(rows[0], cam->center), v3_dot(rows[1], cam->center),
				  v3_dot(rows[2], cam->center)));
	cJSON *e = cJSON_AddObjectToObject(root, "extrinsics");
	cJSON *rm = cJSON_AddArrayToObject(e, "R");
	for (int k = 0; k < 3; k++)
		cJSON_AddItemToArray(rm, cJSON_CreateDoubleArray(r[k], 3));
	cJSON_AddItemToObject(e, "t", vec_json(t));
	cJSON_AddItemToObject(e, "rvec", vec_json(rodrigues(r)));
	cJSON_AddItemToObject(e, "camera_center", vec_json(cam->center));
}

cJSON *camera_json_document(const struct camera *cam, const struct srt_camera_desc *d)
{
	cJSON *root = cJSON_CreateObject();
	if (!root)
		return NULL;
	cJSON_AddStringToObject(root, "format", "sewerrt camera");
	cJSON_AddNumberToObject(root, "version", 1);
	cJSON_AddStringToObject(root, "model", camera_models[cam->kind]->name);
	cJSON_AddNumberToObject(root, "image_width", cam->width);
	cJSON_AddNumberToObject(root, "image_height", cam->height);
	cJSON *conv = cJSON_AddObjectToObject(root, "conventions");
	cJSON_AddStringToObject(conv, "world", "sewerrt's world frame (right-handed, scene units)");
	cJSON_AddStringToObject(conv, "camera_frame", "OpenCV: x right, y down, z forward");
	cJSON_AddStringToObject(conv, "extrinsics",
				"X_cam = R X_world + t; camera_center = -R^T t; rvec is R's Rodrigues vector");
	cJSON_AddStringToObject(conv, "pixels",
				"OpenCV: the centre of the top-left pixel is (0, 0); sewerrt's "
				"continuous coordinates put the top-left corner at (0, 0): "
				"u_sewerrt = u_opencv + 0.5");
	cJSON_AddStringToObject(conv, "angles", "degrees");
	add_extrinsics(root, cam);
	cJSON *s = cJSON_AddObjectToObject(root, "sewerrt");
	cJSON_AddItemToObject(s, "position", vec_json(cam->position));
	cJSON_AddItemToObject(s, "look_at", vec_json(v3(d->look_at.x, d->look_at.y, d->look_at.z)));
	cJSON_AddItemToObject(s, "up", vec_json(v3(d->up.x, d->up.y, d->up.z)));
	cJSON_AddItemToObject(s, "right_axis", vec_json(cam->right));
	cJSON_AddItemToObject(s, "up_axis", vec_json(cam->up));
	cJSON_AddItemToObject(s, "forward_axis", vec_json(cam->forward));
	if (cam->kind != SRT_CAMERA_PLAIN)
		cJSON_AddNumberToObject(root, "max_theta_deg", cam->theta_max / DEG);

	camera_models[cam->kind]->export_json(cam, d, root, s);
	return root;
}

char *camera_json_text(const struct camera *cam, const struct srt_camera_desc *d)
{
	cJSON *root = camera_json_document(cam, d);
	char *text = root ? cJSON_Print(root) : NULL;
	cJSON_Delete(root);
	return text;
}

bool camera_json_write(FILE *f, const char *path, void *ctx, struct srt_error *err)
{
	const struct srt_camera_desc *d;
	const struct camera *cam = camera_of(ctx, &d);
	char *text = camera_json_text(cam, d);
	if (!text)
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory writing the camera", path);
	bool ok = fputs(text, f) >= 0 && fputc('\n', f) != EOF;
	free(text);
	return ok || error_fail(err, SRT_ERR_IO, "%s: write failed: %s", path, strerror(errno));
}

bool srt_camera_write_json(const struct srt_camera *c, const char *path,
			   struct srt_error *err)
{
	if (!c || !path || !path[0])
		return error_fail(err, SRT_ERR_INVALID, "camera file: no camera or path given");
	/* any name: only an output set among images asks for .json */
	const struct temp_output file = {path, camera_json_write, (void *)c};
	return temp_write_all(&file, 1, err);
}
