/* The preview window's camera as the command line states it
 * (view_camera.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "options.h"
#include "view_camera.h"

/* ---- what the camera is: asked of the model, through the registry ---- */

/* Do cameras a and b (both w x h) give the same rays? At the centre and
 * the four quarter points: the same validity, and the points one unit
 * along the rays within rel of each other (relative to the origins). */
bool same_rays(const struct srt_camera *a, const struct srt_camera *b, int w, int h,
		      double rel)
{
	double px[10] = {w / 2.0, h / 2.0, w / 4.0, h / 4.0, 3 * w / 4.0, h / 4.0,
			 w / 4.0, 3 * h / 4.0, 3 * w / 4.0, 3 * h / 4.0};
	double oa[15], da[15], ob[15], db[15];
	uint8_t va[5], vb[5];
	srt_camera_rays(a, 5, px, oa, da, va);
	srt_camera_rays(b, 5, px, ob, db, vb);
	for (int k = 0; k < 5; k++) {
		if (va[k] != vb[k])
			return false;
		if (!va[k])
			continue;
		double gap = 0, size = 1;
		for (int c = 0; c < 3; c++) {
			double d = oa[3 * k + c] + da[3 * k + c] - ob[3 * k + c] - db[3 * k + c];
			gap += d * d;
			size = fmax(size, fabs(oa[3 * k + c]));
		}
		if (!(sqrt(gap) <= rel * size))
			return false;
	}
	return true;
}

/* d's fov set to fov, and the other of each pair it may not be given
 * with (the pinhole's pinhole distance, its intrinsics) reset to its
 * default, as --fov does. */
void give_fov(struct srt_camera_desc *d, double fov)
{
	const char *a, *b;
	srt_camera_desc_set(d, "fov", &fov, 1, NULL);
	for (int x = 0; srt_camera_model_exclusive(d->kind, x, &a, &b); x++) {
		if (!strcmp(a, "fov"))
			cli_reset_param(d, b);
		else if (!strcmp(b, "fov"))
			cli_reset_param(d, a);
	}
}

/* The field of view d gives, in degrees, for the keys that change it: its
 * fov when it gives one; when 0, the field its model derives (the
 * pinhole's from its pinhole distance, a fisheye's whole 180 degrees),
 * found among the fields its image's edges show: twice the angle from the
 * view axis to the middle of the left edge, of the top edge, or to a
 * corner, whichever makes the same camera when given as fov. NAN: the
 * model has no fov, or none of them does. */
double current_fov(const struct srt_camera_desc *d, int w, int h)
{
	double fov;
	if (srt_camera_desc_get(d, "fov", &fov, 1) != 1)
		return NAN;
	if (fov > 0)
		return fov;
	struct srt_camera *cam = srt_camera_create(d, w, h, NULL);
	if (!cam)
		return NAN;
	double r[3][3];
	srt_pose_rotation(srt_camera_pose(cam), r);
	struct srt_vec3 axis = {r[0][2], r[1][2], r[2][2]}; /* the camera's z: forward */
	const double at[3][2] = {{0, h / 2.0}, {w / 2.0, 0}, {0, 0}};
	double found = NAN;
	for (int k = 0; k < 3 && isnan(found); k++) {
		struct srt_vec3 o, dir;
		if (!srt_camera_ray(cam, at[k][0], at[k][1], 0.5, 0.5, &o, &dir))
			continue;
		/* the angle rounded to a millionth of a degree first: the
		 * pinhole's default 60 reads 60.00000000000001 from its rays */
		double exact = 2 * v_angle_deg(axis, dir);
		double guesses[2] = {round(exact * 1e6) / 1e6, exact};
		for (int g = 0; g < 2 && isnan(found); g++) {
			struct srt_camera_desc t = *d;
			give_fov(&t, guesses[g]);
			struct srt_camera *tc = srt_camera_create(&t, w, h, NULL);
			if (tc && same_rays(cam, tc, w, h, 1e-9))
				found = guesses[g];
			srt_camera_destroy(tc);
		}
	}
	srt_camera_destroy(cam);
	return found;
}

/* "fisheye equidistant, fov 185" */
void camera_label(const struct srt_camera_desc *d, int w, int h, char *buf, size_t size)
{
	size_t len = (size_t)snprintf(buf, size, "%s", srt_camera_model_name(d->kind));
	double v;
	const struct srt_camera_param *law = srt_camera_model_find_param(d->kind, "law");
	if (law && law->type == SRT_PARAM_CHOICE && srt_camera_desc_get(d, "law", &v, 1) == 1 &&
	    v >= 0 && v < law->nchoices && len < size)
		len += (size_t)snprintf(buf + len, size - len, " %s", law->choices[(int)v]);
	double fov = current_fov(d, w, h);
	if (!isnan(fov) && len < size)
		snprintf(buf + len, size - len, ", fov %.4g", fov);
	else if (srt_camera_desc_get(d, "real_width", &v, 1) == 1 && len < size)
		snprintf(buf + len, size - len, ", width %.4g", v);
}

/* The shortest decimal that reads back as v. */
static void number(double v, char *buf, size_t size)
{
	for (int digits = 15; digits <= 17; digits++) {
		snprintf(buf, size, "%.*g", digits, v);
		if (strtod(buf, NULL) == v)
			return;
	}
}

static void append(char *buf, size_t size, size_t *len, const char *fmt, ...)
{
	if (*len >= size)
		return;
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(buf + *len, size - *len, fmt, ap);
	va_end(ap);
	if (n > 0)
		*len = *len + (size_t)n < size ? *len + (size_t)n : size;
}

static void append_vec(char *buf, size_t size, size_t *len, const char *opt, struct srt_vec3 v)
{
	char x[32], y[32], z[32];
	number(v.x, x, sizeof x);
	number(v.y, y, sizeof y);
	number(v.z, z, sizeof z);
	append(buf, size, len, " --%s %s,%s,%s", opt, x, y, z);
}

/* The program's options that give the view d (w x h) with the same scene
 * file (`sewerrt SCENE OPTIONS` renders it): the model, the pose, and every
 * parameter of the model the command line can write out. A 0 that stands
 * for a default the model derives cannot be written: the field of view is
 * written as the one derived (current_fov), the others are left out
 * (docs/preview.md). */
void view_options(const struct srt_camera_desc *d, int w, int h, char *buf, size_t size)
{
	size_t len = 0;
	buf[0] = '\0';
	append(buf, size, &len, "--camera %s", srt_camera_model_name(d->kind));
	append_vec(buf, size, &len, d->anchor == SRT_ANCHOR_CENTER ? "center" : "position",
		   d->position);
	append_vec(buf, size, &len, "look-at", d->look_at);
	append_vec(buf, size, &len, "up", d->up);
	struct srt_camera_desc fresh = *d;
	srt_camera_desc_reset(&fresh, d->kind);
	int n = srt_camera_model_param_count(d->kind);
	for (int i = 0; i < n; i++) {
		const struct srt_camera_param *p = srt_camera_model_param(d->kind, i);
		char opt[48], val[32];
		cli_option_name(p, opt, sizeof opt);
		bool seen = false;
		for (int j = 0; j < i; j++) {
			char other[48];
			cli_option_name(srt_camera_model_param(d->kind, j), other, sizeof other);
			seen = seen || !strcmp(other, opt);
		}
		if (seen)
			continue;
		double v[64], def[64];
		if (p->group) {
			/* a group's list, every member, when one is not its default */
			char list[512];
			size_t ll = 0;
			bool differs = false;
			list[0] = '\0';
			for (int j = i; j < n; j++) {
				const struct srt_camera_param *q = srt_camera_model_param(d->kind, j);
				if (!q->group || strcmp(q->group, p->group))
					continue;
				srt_camera_desc_get(d, q->key, v, 1);
				srt_camera_desc_get(&fresh, q->key, def, 1);
				differs = differs || v[0] != def[0];
				number(v[0], val, sizeof val);
				append(list, sizeof list, &ll, "%s%s", ll ? "," : "", val);
			}
			if (differs)
				append(buf, size, &len, " --%s %s", opt, list);
			continue;
		}
		int got = srt_camera_desc_get(d, p->key, v, 64);
		if (p->type == SRT_PARAM_CHOICE) {
			if (got == 1 && v[0] >= 0 && v[0] < p->nchoices)
				append(buf, size, &len, " --%s %s", opt, p->choices[(int)v[0]]);
		} else if (p->type == SRT_PARAM_LIST) {
			if (got > 0)
				append(buf, size, &len, " --%s ", opt);
			for (int k = 0; k < got; k++) {
				number(v[k], val, sizeof val);
				append(buf, size, &len, "%s%s", k ? "," : "", val);
			}
		} else if (got == 1) {
			if (p->zero_default && v[0] == 0 && !strcmp(p->key, "fov"))
				v[0] = current_fov(d, w, h);
			if (p->zero_default && !(v[0] > 0))
				continue;
			number(v[0], val, sizeof val);
			append(buf, size, &len, " --%s %s", opt, val);
		}
	}
}

