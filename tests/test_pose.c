/* Rigid poses (src/math/pose.c) and placing a camera by its centre of
 * projection: hand-derived rotations and matrices, seeded properties of
 * composition and R(q), srt_camera_desc_place against srt_camera_pose for
 * every model, and the pinhole placed by "center" whose ray through the
 * principal point starts at the centre (the thesis's "position" puts it
 * pinhole_distance ahead: 1.73 units for 60 degrees). */
#include <stdio.h>
#include <string.h>

#include "sewerrt/sewerrt.h"
#include "test.h"

static struct srt_pose random_pose(struct test_rng *rng, double scale)
{
	struct srt_pose p;
	double n;
	do {
		n = 0;
		for (int k = 0; k < 4; k++) {
			p.q[k] = 2 * test_rand(rng) - 1;
			n += p.q[k] * p.q[k];
		}
	} while (n < 0.01 || n > 1);
	for (int k = 0; k < 4; k++)
		p.q[k] /= sqrt(n);
	p.t = (struct srt_vec3){scale * (2 * test_rand(rng) - 1), scale * (2 * test_rand(rng) - 1),
				scale * (2 * test_rand(rng) - 1)};
	return p;
}

static void quarter_turn_about_z_maps_x_to_y(void)
{
	/* q = (0, 0, sin 45, cos 45): 90 degrees about z */
	struct srt_pose p = {.q = {0, 0, sqrt(0.5), sqrt(0.5)}};
	struct srt_vec3 v = srt_pose_apply(p, (struct srt_vec3){1, 0, 0});
	CHECK_NEAR(v.x, 0, 1e-15);
	CHECK_NEAR(v.y, 1, 1e-15);
	CHECK_NEAR(v.z, 0, 1e-15);
	/* and y to -x; a translation adds after the rotation */
	p.t = (struct srt_vec3){10, 20, 30};
	v = srt_pose_apply(p, (struct srt_vec3){0, 1, 0});
	CHECK_NEAR(v.x, 9, 1e-14);
	CHECK_NEAR(v.y, 20, 1e-14);
	CHECK_NEAR(v.z, 30, 1e-14);
	double m[4][4];
	srt_pose_matrix(p, m);
	CHECK_NEAR(m[0][1], -1, 1e-15);
	CHECK_NEAR(m[1][0], 1, 1e-15);
	CHECK(m[0][3] == 10 && m[1][3] == 20 && m[2][3] == 30);
	CHECK(m[3][0] == 0 && m[3][1] == 0 && m[3][2] == 0 && m[3][3] == 1);
}

static void compose_with_inverse_is_identity(void)
{
	struct test_rng rng = {.s = 9001};
	for (int i = 0; i < 1000; i++) {
		struct srt_pose p = random_pose(&rng, 1);
		struct srt_pose left = srt_pose_compose(p, srt_pose_inverse(p));
		struct srt_pose right = srt_pose_compose(srt_pose_inverse(p), p);
		test_check_same_pose(left, srt_pose_identity(), 1e-15);
		test_check_same_pose(right, srt_pose_identity(), 1e-15);
	}
}

static void from_matrix_gives_the_known_quaternion(void)
{
	/* 90 degrees about x: y -> z, z -> -y; q = (sin 45, 0, 0, cos 45) */
	const double rx[16] = {1, 0, 0, 1, 0, 0, -1, 2, 0, 1, 0, 3, 0, 0, 0, 1};
	struct srt_pose p;
	struct srt_error err;
	CHECK(srt_pose_from_matrix(rx, &p, &err));
	test_check_same_pose(p, (struct srt_pose){.t = {1, 2, 3}, .q = {sqrt(0.5), 0, 0, sqrt(0.5)}},
			1e-15);
	/* 120 degrees about (1, 1, 1): x -> y -> z -> x, q = (1/2, 1/2, 1/2, 1/2) */
	const double cyc[16] = {0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1};
	CHECK(srt_pose_from_matrix(cyc, &p, &err));
	test_check_same_pose(p, (struct srt_pose){.q = {0.5, 0.5, 0.5, 0.5}}, 1e-15);
	/* 180 degrees about y: w = 0, the diagonal branch; q = (0, 1, 0, 0) */
	const double half[16] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1};
	CHECK(srt_pose_from_matrix(half, &p, &err));
	test_check_same_pose(p, (struct srt_pose){.q = {0, 1, 0, 0}}, 1e-15);
	/* and back: the matrix of the pose is the one given */
	double m[4][4];
	srt_pose_from_matrix(rx, &p, &err);
	srt_pose_matrix(p, m);
	for (int k = 0; k < 16; k++)
		CHECK_NEAR(m[k / 4][k % 4], rx[k], 1e-15);
}

static void from_matrix_refuses_what_is_not_a_rotation(void)
{
	struct srt_pose p;
	struct srt_error err;
	const double mirror[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1};
	const double scaled[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};
	const double sheared[16] = {1, 0.01, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
	const double last_row[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1};
	const double last_w[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2};
	CHECK(!srt_pose_from_matrix(mirror, &p, &err) && err.code == SRT_ERR_INVALID &&
	      strstr(err.message, "reflection"));
	CHECK(!srt_pose_from_matrix(scaled, &p, &err) && strstr(err.message, "not a rotation"));
	CHECK(!srt_pose_from_matrix(sheared, &p, &err) && strstr(err.message, "not a rotation"));
	CHECK(!srt_pose_from_matrix(last_row, &p, &err) && strstr(err.message, "last row"));
	CHECK(!srt_pose_from_matrix(last_w, &p, &err) && strstr(err.message, "last row"));
}

static void compose_and_apply_are_associative(void)
{
	struct test_rng rng = {.s = 424242};
	for (int i = 0; i < 1000; i++) {
		struct srt_pose a = random_pose(&rng, 10), b = random_pose(&rng, 10),
				c = random_pose(&rng, 10);
		struct srt_vec3 p = {10 * test_rand(&rng) - 5, 10 * test_rand(&rng) - 5,
				     10 * test_rand(&rng) - 5};
		/* (a b) c = a (b c), and (a b) p = a (b p) */
		test_check_same_pose(srt_pose_compose(srt_pose_compose(a, b), c),
				srt_pose_compose(a, srt_pose_compose(b, c)), 1e-13);
		struct srt_vec3 x = srt_pose_apply(srt_pose_compose(a, b), p),
				y = srt_pose_apply(a, srt_pose_apply(b, p));
		CHECK_NEAR(x.x, y.x, 1e-13);
		CHECK_NEAR(x.y, y.y, 1e-13);
		CHECK_NEAR(x.z, y.z, 1e-13);
		/* the inverse undoes apply */
		struct srt_vec3 back = srt_pose_apply(srt_pose_inverse(a), srt_pose_apply(a, p));
		CHECK_NEAR(back.x, p.x, 1e-13);
		CHECK_NEAR(back.y, p.y, 1e-13);
		CHECK_NEAR(back.z, p.z, 1e-13);
	}
}

static void rotation_of_a_unit_quaternion_is_orthonormal(void)
{
	struct test_rng rng = {.s = 77};
	for (int i = 0; i < 1000; i++) {
		double r[3][3];
		srt_pose_rotation(random_pose(&rng, 1), r);
		for (int a = 0; a < 3; a++)
			for (int b = 0; b < 3; b++) {
				double dot = r[0][a] * r[0][b] + r[1][a] * r[1][b] + r[2][a] * r[2][b];
				/* a few ulps of 1: R's entries carry the
				 * rounding of the quaternion's products */
				CHECK_NEAR(dot, a == b, 4e-15);
			}
		double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
			     r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
			     r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
		CHECK_NEAR(det, 1, 4e-15);
	}
}

static void desc_place_then_camera_pose_is_the_pose_for_every_model(void)
{
	struct test_rng rng = {.s = 31337};
	for (int kind = 0; kind < SRT_CAMERA_KIND_COUNT; kind++) {
		for (int i = 0; i < 50; i++) {
			struct srt_camera_desc d = {.up = {0, 1, 0}};
			srt_camera_desc_reset(&d, (enum srt_camera_kind)kind);
			struct srt_pose want = random_pose(&rng, 100);
			CHECK(srt_camera_desc_place(&d, want));
			CHECK(d.anchor == SRT_ANCHOR_CENTER);
			struct srt_error err;
			struct srt_camera *cam = srt_camera_create(&d, 64, 48, &err);
			if (!CHECK(cam != NULL)) {
				fprintf(stderr, "  %s: %s\n", srt_camera_model_name(kind), err.message);
				return;
			}
			test_check_same_pose(srt_camera_pose(cam), want, 1e-12);
			CHECK(srt_camera_kind_of(cam) == (enum srt_camera_kind)kind);
			CHECK(srt_camera_width(cam) == 64 && srt_camera_height(cam) == 48);
			srt_camera_destroy(cam);
		}
	}
	/* a pose that is no pose is refused, d unchanged */
	struct srt_camera_desc d = {.position = {1, 2, 3}};
	CHECK(!srt_camera_desc_place(&d, (struct srt_pose){.q = {0, 0, 0, 0}}));
	CHECK(!srt_camera_desc_place(&d, (struct srt_pose){.t = {NAN, 0, 0}, .q = {0, 0, 0, 1}}));
	CHECK(d.position.x == 1 && d.anchor == SRT_ANCHOR_RECTANGLE);
}

static void point_on_the_axis_projects_to_the_principal_point(void)
{
	struct test_rng rng = {.s = 5};
	for (int i = 0; i < 100; i++) {
		struct srt_camera_desc d = {.up = {0, 1, 0}};
		srt_camera_desc_reset(&d, SRT_CAMERA_PINHOLE);
		d.fx = 500, d.fy = 480, d.cx = 310.25, d.cy = 245.75;
		struct srt_pose wfc = random_pose(&rng, 10);
		CHECK(srt_camera_desc_place(&d, wfc));
		struct srt_camera *cam = srt_camera_create(&d, 640, 480, NULL);
		if (!CHECK(cam != NULL))
			return;
		double px, py;
		/* camera frame (0, 0, 5): on the axis; (1, -0.5, 5): fx/5 right, fy/10 up */
		CHECK(srt_camera_project(cam, srt_pose_apply(wfc, (struct srt_vec3){0, 0, 5}), &px,
					 &py));
		CHECK_NEAR(px, 310.25, 1e-9);
		CHECK_NEAR(py, 245.75, 1e-9);
		CHECK(srt_camera_project(cam, srt_pose_apply(wfc, (struct srt_vec3){1, -0.5, 5}), &px,
					 &py));
		CHECK_NEAR(px, 310.25 + 100, 1e-9);
		CHECK_NEAR(py, 245.75 - 48, 1e-9);
		srt_camera_destroy(cam);
	}
}

static struct srt_camera *file_camera(const char *json, int w, int h)
{
	struct srt_error err;
	struct srt_scene *s = srt_scene_load_json(json, strlen(json), "c.json", NULL, &err);
	if (!CHECK(s != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		return NULL;
	}
	struct srt_camera_desc d = srt_scene_camera(s);
	srt_scene_destroy(s);
	struct srt_camera *cam = srt_camera_create(&d, w, h, &err);
	CHECK(cam != NULL);
	return cam;
}

static void center_places_the_pinhole_by_its_centre_of_projection(void)
{
	/* the complaint: a calibrated pinhole placed at a pose */
	struct srt_camera *cam = file_camera(
		"{\"camera\": {\"type\": \"pinhole\", \"center\": [0, 0, 0], \"look_at\": [0, 0, 1],"
		" \"up\": [0, -1, 0], \"intrinsics\": {\"fx\": 500, \"cx\": 320, \"cy\": 240}}}",
		640, 480);
	if (!cam)
		return;
	struct srt_vec3 o, dir;
	CHECK(srt_camera_ray(cam, 320, 240, 0.5, 0.5, &o, &dir));
	CHECK(o.x == 0 && o.y == 0 && o.z == 0);
	CHECK_NEAR(dir.x, 0, 1e-15);
	CHECK_NEAR(dir.y, 0, 1e-15);
	CHECK_NEAR(dir.z, 1, 1e-15);
	struct srt_pose p = srt_camera_pose(cam);
	CHECK(p.t.x == 0 && p.t.y == 0 && p.t.z == 0);
	srt_camera_destroy(cam);
	/* the thesis's "position" keeps its meaning: the rectangle there, the
	 * pinhole 1 / tan(30 degrees) = 1.7320508 ahead (the default real_width
	 * 2 and field 60), intrinsics or not */
	cam = file_camera(
		"{\"camera\": {\"type\": \"pinhole\", \"position\": [0, 0, 0], \"look_at\": [0, 0, 1],"
		" \"up\": [0, -1, 0], \"intrinsics\": {\"fx\": 500, \"cx\": 320, \"cy\": 240}}}",
		640, 480);
	if (!cam)
		return;
	CHECK(srt_camera_ray(cam, 320, 240, 0.5, 0.5, &o, &dir));
	CHECK_NEAR(o.z, 1.7320508075688772, 1e-15);
	CHECK(o.x == 0 && o.y == 0);
	srt_camera_destroy(cam);
}

static void center_and_position_together_are_refused(void)
{
	const char *json = "{\"camera\": {\"position\": [0, 0, 1],\n"
			   "  \"center\": [0, 0, 2]}}";
	struct srt_error err;
	struct srt_scene *s = srt_scene_load_json(json, strlen(json), "c.json", NULL, &err);
	CHECK(s == NULL);
	CHECK(err.line == 2 && !strcmp(err.field, "center") && !strcmp(err.file, "c.json"));
	CHECK(strstr(err.message, "not both") != NULL);
	srt_scene_destroy(s);
}

const struct test_case tests_pose[] = {
	{"a quarter turn about z maps x to y", quarter_turn_about_z_maps_x_to_y},
	{"a pose composed with its inverse is the identity", compose_with_inverse_is_identity},
	{"from_matrix gives the known quaternion", from_matrix_gives_the_known_quaternion},
	{"from_matrix refuses a reflection, a scale and a bad last row",
	 from_matrix_refuses_what_is_not_a_rotation},
	{"compose and apply are associative", compose_and_apply_are_associative},
	{"R(q) of a unit quaternion is orthonormal", rotation_of_a_unit_quaternion_is_orthonormal},
	{"desc_place then camera_pose is the pose, for every model",
	 desc_place_then_camera_pose_is_the_pose_for_every_model},
	{"a point on the axis projects to the principal point",
	 point_on_the_axis_projects_to_the_principal_point},
	{"center places the pinhole by its centre of projection",
	 center_places_the_pinhole_by_its_centre_of_projection},
	{"center and position together are refused", center_and_position_together_are_refused},
	{NULL, NULL},
};
