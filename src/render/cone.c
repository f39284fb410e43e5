/* Ray cones as ray differentials (render/cone.h). */
#include "render/cone.h"

#include "camera/camera.h"

/* The derivative of the ray along one image axis from the neighbour's ray
 * n at +step (step = +1 or -1): the origin's difference, and for the
 * direction the tangent at r->dir towards n's, of length the angle
 * between them (the sphere's log map: exact for the angle, where the
 * plain difference would give the chord). */
static void axis_diff(const struct ray *r, const struct ray *n, double step, struct vec3 *dor,
		      struct vec3 *ddir)
{
	*dor = v3_scale(v3_sub(n->origin, r->origin), step);
	double c = v3_dot(r->dir, n->dir);
	struct vec3 w = v3_madd(n->dir, r->dir, -c); /* n's part across r */
	double s = v3_len(w);
	*ddir = s > 0.0 ? v3_scale(w, step * atan2(s, c) / s) : v3(0, 0, 0);
}

static void axis(const struct camera *cam, const struct ray *r, double px, double py,
		 double ex, double ey, double lens_u, double lens_v, struct vec3 *dor,
		 struct vec3 *ddir)
{
	struct ray n;
	if (camera_generate(cam, px + ex, py + ey, lens_u, lens_v, &n))
		axis_diff(r, &n, 1.0, dor, ddir);
	else if (camera_generate(cam, px - ex, py - ey, lens_u, lens_v, &n))
		axis_diff(r, &n, -1.0, dor, ddir);
	else
		*dor = *ddir = v3(0, 0, 0);
}

void cone_primary(const struct camera *cam, double px, double py, double lens_u,
		  double lens_v, const struct ray *r, struct ray_cone *out)
{
	axis(cam, r, px, py, 1, 0, lens_u, lens_v, &out->dox, &out->ddx);
	axis(cam, r, px, py, 0, 1, lens_u, lens_v, &out->doy, &out->ddy);
}

static struct vec3 transfer(struct vec3 dor, struct vec3 ddir, struct vec3 d, double t,
			    struct vec3 n, double dn)
{
	struct vec3 dp = v3_madd(dor, ddir, t);
	/* dn = D.n: the cone's edge meets the plane a little nearer or
	 * farther (a ray along the plane, dn = 0, keeps its width) */
	return dn != 0.0 ? v3_madd(dp, d, -v3_dot(dp, n) / dn) : dp;
}

void cone_at_hit(const struct ray_cone *c, const struct ray *r, double t, struct vec3 n,
		 struct vec3 *dpx, struct vec3 *dpy)
{
	double dn = v3_dot(r->dir, n);
	*dpx = transfer(c->dox, c->ddx, r->dir, t, n, dn);
	*dpy = transfer(c->doy, c->ddy, r->dir, t, n, dn);
}

void cone_footprint(const struct surface *sf, struct vec3 dpx, struct vec3 dpy,
		    struct uv_footprint *out)
{
	out->uv[0] = sf->uv[0];
	out->uv[1] = sf->uv[1];
	out->a[0] = out->a[1] = out->b[0] = out->b[1] = 0.0;
	struct vec3 pu = sf->dpdu, pv = sf->dpdv;
	double g00 = v3_dot(pu, pu), g01 = v3_dot(pu, pv), g11 = v3_dot(pv, pv);
	double det = g00 * g11 - g01 * g01;
	/* parallel or zero derivatives (no mapping to invert): a point */
	if (!(det > 1e-12 * g00 * g11) || !isfinite(det))
		return;
	double k = 0.5 / det; /* the half of the inscribed ellipse */
	double xu = v3_dot(pu, dpx), xv = v3_dot(pv, dpx);
	double yu = v3_dot(pu, dpy), yv = v3_dot(pv, dpy);
	out->a[0] = k * (g11 * xu - g01 * xv);
	out->a[1] = k * (g00 * xv - g01 * xu);
	out->b[0] = k * (g11 * yu - g01 * yv);
	out->b[1] = k * (g00 * yv - g01 * yu);
	if (!(isfinite(out->a[0]) && isfinite(out->a[1]) && isfinite(out->b[0]) &&
	      isfinite(out->b[1])))
		out->a[0] = out->a[1] = out->b[0] = out->b[1] = 0.0;
}

static struct vec3 reflect_dir(struct vec3 dd, struct vec3 d, struct vec3 n, double dn_d,
			       struct vec3 dnorm)
{
	double ddn = v3_dot(dd, n) + v3_dot(d, dnorm); /* d(D.n) */
	return v3_sub(dd, v3_scale(v3_madd(v3_scale(dnorm, dn_d), n, ddn), 2.0));
}

void cone_reflect(const struct ray_cone *c, struct vec3 d, struct vec3 n, double inv_radius,
		  struct vec3 dpx, struct vec3 dpy, struct ray_cone *out)
{
	double dn = v3_dot(d, n);
	struct ray_cone o = {.dox = dpx, .doy = dpy};
	o.ddx = reflect_dir(c->ddx, d, n, dn, v3_scale(dpx, inv_radius));
	o.ddy = reflect_dir(c->ddy, d, n, dn, v3_scale(dpy, inv_radius));
	*out = o;
}

static struct vec3 refract_dir(struct vec3 dd, struct vec3 d, struct vec3 n, double eta,
			       double mu, double dmu_k, struct vec3 dnorm)
{
	double ddn = v3_dot(dd, n) + v3_dot(d, dnorm);
	return v3_sub(v3_scale(dd, eta), v3_madd(v3_scale(dnorm, mu), n, dmu_k * ddn));
}

void cone_refract(const struct ray_cone *c, struct vec3 d, struct vec3 n, double inv_radius,
		  double eta, struct vec3 tdir, struct vec3 dpx, struct vec3 dpy,
		  struct ray_cone *out)
{
	double dn = v3_dot(d, n), tn = v3_dot(tdir, n);
	double mu = eta * dn - tn;
	/* tn = 0 only at the critical angle, where the spread is unbounded:
	 * keep the incident one rather than divide by it */
	double dmu_k = tn != 0.0 ? eta - eta * eta * dn / tn : 0.0;
	struct ray_cone o = {.dox = dpx, .doy = dpy};
	o.ddx = refract_dir(c->ddx, d, n, eta, mu, dmu_k, v3_scale(dpx, inv_radius));
	o.ddy = refract_dir(c->ddy, d, n, eta, mu, dmu_k, v3_scale(dpy, inv_radius));
	if (tn == 0.0) {
		o.ddx = c->ddx;
		o.ddy = c->ddy;
	}
	*out = o;
}
