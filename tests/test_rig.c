/* The scene's rig (src/scene/rig.c) and its scene-file syntax: a
 * two-camera rig read back value by value, its cameras placed at a body
 * pose, a rig file named by path, every refusal naming its file, line and
 * field as data, and the one-camera rig of a scene without one, whose
 * body sits at its camera's centre of projection. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sewerrt/sewerrt.h"
#include "test.h"

static struct srt_scene *load(const char *json, struct srt_error *err)
{
	return srt_scene_load_json(json, strlen(json), "rig.json", NULL, err);
}

/* 90 degrees about y, written as a quaternion (x y z w) and as a matrix */
#define SQRT_HALF 0.70710678118654752440

static const char two_cameras[] =
	"{\"render\": {\"width\": 320, \"height\": 240},\n"
	" \"rig\": {\n"
	"  \"body\": {\"translation\": [1, 2, 3], \"rotation\": [0, 0.70710678118654752440, 0, "
	"0.70710678118654752440]},\n"
	"  \"cameras\": [\n"
	"   {\"name\": \"front\", \"type\": \"kannala_brandt\", \"width\": 400, \"height\": 400,\n"
	"    \"intrinsics\": {\"fx\": 120, \"fy\": 121, \"cx\": 200.5, \"cy\": 199.5},\n"
	"    \"distortion\": {\"k1\": 0.01, \"k2\": -0.002, \"k3\": 0.0003, \"k4\": -0.00004},\n"
	"    \"pose\": {\"translation\": [0, 0, 0.1], \"rotation\": [0, 0, 0, 1]}},\n"
	"   {\"name\": \"side-1\", \"type\": \"pinhole\",\n"
	"    \"intrinsics\": {\"fx\": 300, \"cx\": 160, \"cy\": 120},\n"
	"    \"distortion\": {\"k1\": -0.1, \"p1\": 0.001},\n"
	"    \"pose\": {\"matrix\": [[0, 0, 1, 0.5], [0, 1, 0, -0.25], [-1, 0, 0, 0], [0, 0, 0, "
	"1]]}}\n"
	"  ]}}";

static void two_camera_rig_reads_back_as_given(void)
{
	struct srt_error err;
	struct srt_scene *s = load(two_cameras, &err);
	if (!CHECK(s != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	CHECK(srt_scene_rig_count(s) == 2);
	test_check_same_pose(srt_scene_rig_body(s),
			(struct srt_pose){.t = {1, 2, 3}, .q = {0, SQRT_HALF, 0, SQRT_HALF}}, 0);
	struct srt_rig_camera c;
	CHECK(srt_scene_rig_camera(s, 0, &c));
	CHECK(!strcmp(c.name, "front"));
	CHECK(c.desc.kind == SRT_CAMERA_KANNALA_BRANDT);
	CHECK(c.width == 400 && c.height == 400);
	CHECK(c.desc.fx == 120 && c.desc.fy == 121 && c.desc.cx == 200.5 && c.desc.cy == 199.5);
	CHECK(c.desc.k1 == 0.01 && c.desc.k2 == -0.002 && c.desc.k3 == 0.0003 &&
	      c.desc.k4 == -0.00004);
	test_check_same_pose(c.body_from_camera, (struct srt_pose){.t = {0, 0, 0.1}, .q = {0, 0, 0, 1}},
			0);
	CHECK(srt_scene_rig_camera(s, 1, &c));
	CHECK(!strcmp(c.name, "side-1"));
	CHECK(c.desc.kind == SRT_CAMERA_PINHOLE);
	CHECK(c.width == 0 && c.height == 0);
	CHECK(c.desc.fx == 300 && c.desc.fy == 0 && c.desc.cx == 160 && c.desc.cy == 120);
	CHECK(c.desc.k1 == -0.1 && c.desc.p1 == 0.001 && c.desc.k2 == 0);
	/* the matrix's columns are x -> -z, z -> x: 90 degrees about y */
	test_check_same_pose(c.body_from_camera,
			(struct srt_pose){.t = {0.5, -0.25, 0}, .q = {0, SQRT_HALF, 0, SQRT_HALF}},
			1e-15);
	CHECK(!srt_scene_rig_camera(s, 2, &c) && !srt_scene_rig_camera(s, -1, &c));
	srt_scene_destroy(s);
}

static void rig_camera_at_a_body_pose_composes_the_poses(void)
{
	struct srt_error err;
	struct srt_scene *s = load(two_cameras, &err);
	if (!CHECK(s != NULL))
		return;
	struct srt_pose wfb = {.t = {-4, 0.5, 7}, .q = {0.5, -0.5, 0.5, 0.5}};
	for (int i = 0; i < 2; i++) {
		struct srt_rig_camera rc;
		struct srt_camera_desc d;
		int w, h;
		CHECK(srt_scene_rig_camera(s, i, &rc));
		CHECK(srt_scene_rig_camera_at(s, i, wfb, &d, &w, &h, &err));
		CHECK(w == (i ? 320 : 400) && h == (i ? 240 : 400));
		struct srt_camera *cam = srt_camera_create(&d, w, h, &err);
		if (!CHECK(cam != NULL))
			break;
		/* the camera's centre is world_from_body (body_from_camera.t),
		 * its axes world_from_body's rotation after body_from_camera's */
		struct srt_vec3 c = srt_pose_apply(wfb, rc.body_from_camera.t);
		struct srt_pose got = srt_camera_pose(cam);
		CHECK_NEAR(got.t.x, c.x, 1e-14);
		CHECK_NEAR(got.t.y, c.y, 1e-14);
		CHECK_NEAR(got.t.z, c.z, 1e-14);
		test_check_same_pose(got, srt_pose_compose(wfb, rc.body_from_camera), 1e-14);
		/* the principal ray of the pinhole runs along the body's rotated z */
		if (i == 1) {
			struct srt_vec3 o, dir, z = srt_pose_apply(
				(struct srt_pose){.q = {got.q[0], got.q[1], got.q[2], got.q[3]}},
				(struct srt_vec3){0, 0, 1});
			CHECK(srt_camera_ray(cam, 160, 120, 0.5, 0.5, &o, &dir));
			CHECK_NEAR(o.x, c.x, 1e-14);
			CHECK_NEAR(dir.x, z.x, 1e-14);
			CHECK_NEAR(dir.y, z.y, 1e-14);
			CHECK_NEAR(dir.z, z.z, 1e-14);
		}
		srt_camera_destroy(cam);
	}
	/* a body pose that is no pose, an index out of range */
	struct srt_camera_desc d;
	CHECK(!srt_scene_rig_camera_at(s, 0, (struct srt_pose){.q = {0, 0, 0, 2}}, &d, NULL, NULL,
				       &err) &&
	      !strcmp(err.field, "world_from_body"));
	CHECK(!srt_scene_rig_camera_at(s, 2, wfb, &d, NULL, NULL, &err));
	srt_scene_destroy(s);
}

static void rig_without_a_camera_renders_camera_0(void)
{
	/* no "camera": the single image is rig camera 0's at the body pose,
	 * at its size; "render" gives none */
	const char *json = "{\"rig\": {\"body\": {\"translation\": [0, 1, 5]},\n"
			   " \"cameras\": [{\"name\": \"a\", \"width\": 100, \"height\": 50,\n"
			   "   \"pose\": {\"translation\": [0.5, 0, 0]}}]}}";
	struct srt_error err;
	struct srt_scene *s = load(json, &err);
	if (!CHECK(s != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	struct srt_camera_desc d = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	CHECK(st.width == 100 && st.height == 50);
	CHECK(d.anchor == SRT_ANCHOR_CENTER);
	CHECK(d.position.x == 0.5 && d.position.y == 1 && d.position.z == 5);
	/* its axis is the body's z */
	CHECK(d.look_at.x == 0.5 && d.look_at.y == 1 && d.look_at.z == 6);
	CHECK(d.up.x == 0 && d.up.y == -1 && d.up.z == 0);
	srt_scene_destroy(s);
}

static void scene_without_a_rig_is_the_rig_of_its_camera(void)
{
	struct srt_error err;
	struct srt_scene *s = srt_scene_create_default(&err);
	if (!CHECK(s != NULL))
		return;
	CHECK(srt_scene_rig_count(s) == 1);
	struct srt_rig_camera rc;
	CHECK(srt_scene_rig_camera(s, 0, &rc));
	CHECK(!strcmp(rc.name, "cam0"));
	test_check_same_pose(rc.body_from_camera, srt_pose_identity(), 0);
	CHECK(rc.width == 0 && rc.height == 0);
	struct srt_camera_desc d = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	struct srt_camera *cam = srt_camera_create(&d, st.width, st.height, &err);
	if (!CHECK(cam != NULL))
		return;
	struct srt_pose body = srt_scene_rig_body(s);
	test_check_same_pose(body, srt_camera_pose(cam), 0);
	/* the thesis's pinhole: the body at the pinhole, pinhole_distance =
	 * 1 / tan(24 degrees) ahead of position (0, 7, 16) towards (0, 0, 1) */
	double ds = 1 / tan(24 * PI / 180), len = sqrt(49 + 225);
	CHECK_NEAR(body.t.x, 0, 1e-14);
	CHECK_NEAR(body.t.y, 7 - ds * 7 / len, 1e-14);
	CHECK_NEAR(body.t.z, 16 - ds * 15 / len, 1e-14);
	/* and camera 0 at that pose is the scene's camera: the same rays */
	struct srt_camera_desc placed;
	int w, h;
	CHECK(srt_scene_rig_camera_at(s, 0, body, &placed, &w, &h, &err));
	CHECK(w == st.width && h == st.height);
	struct srt_camera *again = srt_camera_create(&placed, w, h, &err);
	if (CHECK(again != NULL)) {
		const double pts[3][2] = {{0.5, 0.5}, {400, 300}, {799.5, 10.25}};
		for (int k = 0; k < 3; k++) {
			struct srt_vec3 o1, d1, o2, d2;
			CHECK(srt_camera_ray(cam, pts[k][0], pts[k][1], 0.5, 0.5, &o1, &d1));
			CHECK(srt_camera_ray(again, pts[k][0], pts[k][1], 0.5, 0.5, &o2, &d2));
			CHECK_NEAR(o1.y, o2.y, 1e-13);
			CHECK_NEAR(o1.z, o2.z, 1e-13);
			CHECK_NEAR(d1.x, d2.x, 1e-14);
			CHECK_NEAR(d1.y, d2.y, 1e-14);
			CHECK_NEAR(d1.z, d2.z, 1e-14);
		}
	}
	srt_camera_destroy(again);
	srt_camera_destroy(cam);
	srt_scene_destroy(s);
}

static void thin_lens_of_the_scene_camera_keeps_its_focus_in_the_rig(void)
{
	const char *json = "{\"camera\": {\"position\": [0, 0, 10], \"look_at\": [0, 0, 0],"
			   " \"aperture\": 0.2}}";
	struct srt_error err;
	struct srt_scene *s = load(json, &err);
	if (!CHECK(s != NULL))
		return;
	struct srt_rig_camera rc;
	CHECK(srt_scene_rig_camera(s, 0, &rc));
	/* focused on look_at: 10 - 1 / tan(30 degrees) from the pinhole */
	CHECK_NEAR(rc.desc.focus_distance, 10 - sqrt(3), 1e-14);
	srt_scene_destroy(s);
}

/* ---- refusals --------------------------------------------------------------- */

/* Loading json fails at line, with field, naming rig.json, the message
 * holding what. */
static void expect_refused(const char *json, int line, const char *field, const char *what)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_scene *s = load(json, &err);
	CHECK(s == NULL);
	srt_scene_destroy(s);
	bool ok = CHECK(err.code != SRT_OK) && CHECK(err.line == line) &&
		  CHECK(!strcmp(err.field, field)) && CHECK(!strcmp(err.file, "rig.json")) &&
		  CHECK(strstr(err.message, what) != NULL) && CHECK(!strchr(err.message, '\n'));
	if (!ok)
		fprintf(stderr, "  line %d field \"%s\": %s\n", err.line, err.field, err.message);
}

static void repeated_camera_names_are_refused_naming_both(void)
{
	expect_refused("{\"rig\": {\"cameras\": [\n"
		       " {\"name\": \"cam\"},\n"
		       " {\"name\": \"other\"},\n"
		       " {\"type\": \"fisheye\",\n"
		       "  \"name\": \"cam\"}]}}",
		       5, "name", "repeated camera name \"cam\" (first given on line 2, cameras[0])");
}

static void bad_rigs_are_refused_at_their_line_and_field(void)
{
	expect_refused("{\"rig\": {\n \"cameras\": []}}", 2, "cameras", "1 or more cameras");
	expect_refused("{\"rig\": {\"body\": {}}}", 1, "rig", "missing \"cameras\"");
	expect_refused("{\"rig\": {\"cameras\": [\n {\"name\": \"a b\"}]}}", 2, "name",
		       "is not a letter, digit");
	expect_refused("{\"rig\": {\"cameras\": [\n {\"name\": \"../up\"}]}}", 2, "name",
		       "'.' is not a letter, digit");
	expect_refused("{\"rig\": {\"cameras\": [\n {\"name\": \"\"}]}}", 2, "name",
		       "must not be empty");
	expect_refused("{\"rig\": {\"cameras\": [\n {\"name\": "
		       "\"a234567890123456789012345678901234567890123456789012345678901234\"}]}}",
		       2, "name", "longer than 63");
	expect_refused("{\"rig\": {\"cameras\": [\n {\"type\": \"pinhole\"}]}}", 2, "name",
		       "missing: a rig camera needs a name");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\",\n \"position\": [0, 0, 1]}]}}",
		       2, "position", "placed by its \"pose\"");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\",\n \"look_at\": [0, 0, 1]}]}}",
		       2, "look_at", "placed by its \"pose\"");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\",\n \"up\": [0, 1, 0]}]}}", 2,
		       "up", "placed by its \"pose\"");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\",\n \"center\": [0, 1, 0]}]}}",
		       2, "center", "placed by its \"pose\"");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\",\n \"model\": \"pinhole\"}]}}",
		       2, "model", "its \"type\"");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\",\n \"poes\": {}}]}}", 2, "poes",
		       "did you mean \"pose\"");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\"}],\n \"bdoy\": {}}}", 2, "bdoy",
		       "did you mean \"body\"");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\", \"pose\": {\n"
		       " \"rotation\": [0, 0, 0, 1.000002]}}]}}",
		       2, "rotation", "off 1 by 2e-06 (more than 1e-6)");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\", \"pose\": {\n"
		       " \"rotation\": [0, 0, 1]}}]}}",
		       2, "rotation", "4 numbers [qx, qy, qz, qw]");
	expect_refused("{\"rig\": {\"body\": {\"translation\": [0, 0, 0],\n"
		       " \"matrix\": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]},\n"
		       " \"cameras\": [{\"name\": \"a\"}]}}",
		       2, "matrix", "not both");
	expect_refused("{\"rig\": {\"body\": {\n"
		       " \"matrix\": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 0], [0, 0, 0, 1]]},\n"
		       " \"cameras\": [{\"name\": \"a\"}]}}",
		       2, "matrix", "reflection");
	expect_refused("{\"rig\": {\"body\": {\n"
		       " \"matrix\": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]},\n"
		       " \"cameras\": [{\"name\": \"a\"}]}}",
		       2, "matrix", "4 rows of 4 numbers");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\", \"type\": \"fisheye\",\n"
		       " \"fov\": 200}]}}",
		       2, "fov", "at most 180");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\",\n \"width\": 0}]}}", 2, "width",
		       "from 1 to");
	expect_refused("{\"rig\": {\"cameras\": [{\"name\": \"a\",\n \"aperture\": 0.1}]}}", 2,
		       "aperture", "needs a focus_distance");
	expect_refused("{\"rig\": 7}", 1, "rig", "a rig object or the name of a rig file");
	/* 17 cameras */
	char many[2048] = "{\"rig\": {\"cameras\": [\n";
	for (int k = 0; k < 17; k++)
		snprintf(many + strlen(many), sizeof many - strlen(many), "%s{\"name\": \"c%d\"}",
			 k ? ", " : "", k);
	strcat(many, "]}}");
	expect_refused(many, 1, "cameras", "at most 16 cameras");
	/* the scene's camera is not a rig camera */
	expect_refused("{\"camera\": {\"type\": \"pinhole\",\n \"pose\": {}}}", 2, "pose",
		       "placed by position (or center)");
	expect_refused("{\"camera\": {\"type\": \"pinhole\",\n \"width\": 64}}", 2, "width",
		       "render.width");
}

/* ---- rig files -------------------------------------------------------------- */

static void write_text(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");
	if (!CHECK(f != NULL))
		return;
	fputs(text, f);
	fclose(f);
}

static void rig_file_is_read_relative_to_the_scene(void)
{
	char dir[] = "/tmp/sewerrt-rig-XXXXXX", sub[64], scene[96], rig[96], bad[96];
	if (!CHECK(mkdtemp(dir) != NULL))
		return;
	snprintf(sub, sizeof sub, "%s/rigs", dir);
	CHECK(mkdir(sub, 0700) == 0);
	snprintf(scene, sizeof scene, "%s/scene.json", dir);
	snprintf(rig, sizeof rig, "%s/rigs/stereo.json", dir);
	snprintf(bad, sizeof bad, "%s/rigs/bad.json", dir);
	write_text(rig, "{\"comment\": \"a stereo pair 12 cm apart\",\n"
			" \"cameras\": [\n"
			"  {\"name\": \"left\", \"intrinsics\": {\"fx\": 400}},\n"
			"  {\"name\": \"right\", \"intrinsics\": {\"fx\": 400},\n"
			"   \"pose\": {\"translation\": [0.12, 0, 0]}}]}\n");
	write_text(bad, "{\"cameras\": [\n"
			"  {\"name\": \"left\",\n"
			"   \"pose\": {\"rotation\": [0, 0, 0, 0.5]}}]}\n");
	write_text(scene, "{\"rig\": \"rigs/stereo.json\"}\n");
	struct srt_error err;
	struct srt_scene *s = srt_scene_load_file(scene, &err);
	if (CHECK(s != NULL)) {
		struct srt_rig_camera rc;
		CHECK(srt_scene_rig_count(s) == 2);
		CHECK(srt_scene_rig_camera(s, 1, &rc) && !strcmp(rc.name, "right") &&
		      rc.body_from_camera.t.x == 0.12 && rc.desc.fx == 400);
	} else {
		fprintf(stderr, "  %s\n", err.message);
	}
	srt_scene_destroy(s);
	/* an error inside the rig file names it and its line */
	write_text(scene, "{\"rig\": \"rigs/bad.json\"}\n");
	s = srt_scene_load_file(scene, &err);
	CHECK(s == NULL);
	CHECK(!strcmp(err.file, bad) && err.line == 3 && !strcmp(err.field, "rotation"));
	CHECK(strstr(err.message, "cameras[0].pose.rotation: the quaternion") != NULL);
	srt_scene_destroy(s);
	/* a rig file that is not there: the scene file's line, the rig's path */
	write_text(scene, "{\n \"rig\": \"rigs/none.json\"}\n");
	s = srt_scene_load_file(scene, &err);
	CHECK(s == NULL);
	CHECK(!strcmp(err.file, scene) && err.line == 2 && !strcmp(err.field, "rig"));
	CHECK(strstr(err.message, "rigs/none.json: cannot open the rig file") != NULL);
	srt_scene_destroy(s);
	remove(scene);
	remove(rig);
	remove(bad);
	rmdir(sub);
	rmdir(dir);
}

/* ---- the library's own checks ------------------------------------------------ */

static void set_rig_checks_names_poses_and_counts(void)
{
	struct srt_error err;
	struct srt_scene *s = srt_scene_create(&err);
	if (!CHECK(s != NULL))
		return;
	struct srt_rig_camera cams[SRT_RIG_MAX_CAMERAS + 1];
	for (int k = 0; k <= SRT_RIG_MAX_CAMERAS; k++) {
		cams[k] = (struct srt_rig_camera){.desc = srt_scene_camera(s),
						  .body_from_camera = srt_pose_identity()};
		snprintf(cams[k].name, sizeof cams[k].name, "c%d", k);
	}
	struct srt_pose body = {.t = {1, 2, 3}, .q = {0, 0, 0, 1}};
	CHECK(!srt_scene_set_rig(s, cams, SRT_RIG_MAX_CAMERAS + 1, body, &err) &&
	      !strcmp(err.field, "cameras"));
	snprintf(cams[2].name, sizeof cams[2].name, "c0");
	CHECK(!srt_scene_set_rig(s, cams, 3, body, &err) && !strcmp(err.field, "name") &&
	      strstr(err.message, "cameras 0 and 2"));
	snprintf(cams[2].name, sizeof cams[2].name, "c/2");
	CHECK(!srt_scene_set_rig(s, cams, 3, body, &err) && !strcmp(err.field, "name") &&
	      strstr(err.message, "rig camera 2: name:"));
	snprintf(cams[2].name, sizeof cams[2].name, "c2");
	cams[1].body_from_camera.q[3] = 1.01;
	CHECK(!srt_scene_set_rig(s, cams, 3, body, &err) && !strcmp(err.field, "body_from_camera"));
	cams[1].body_from_camera.q[3] = 1;
	body.q[3] = 0;
	CHECK(!srt_scene_set_rig(s, cams, 3, body, &err) && !strcmp(err.field, "world_from_body"));
	body.q[3] = 1;
	cams[0].desc.fov_deg = 200;
	CHECK(!srt_scene_set_rig(s, cams, 3, body, &err) && !strcmp(err.field, "fov"));
	cams[0].desc.fov_deg = 50;
	CHECK(srt_scene_rig_count(s) == 1); /* every failure left it alone */
	CHECK(srt_scene_set_rig(s, cams, 3, body, &err));
	CHECK(srt_scene_rig_count(s) == 3);
	CHECK(srt_scene_rig_body(s).t.y == 2);
	/* n 0: the scene's camera is its rig again */
	CHECK(srt_scene_set_rig(s, NULL, 0, body, &err));
	struct srt_rig_camera rc;
	CHECK(srt_scene_rig_count(s) == 1 && srt_scene_rig_camera(s, 0, &rc) &&
	      !strcmp(rc.name, "cam0"));
	srt_scene_destroy(s);
}

static void example_rig_sits_at_the_thesis_pinhole(void)
{
	/* scenes/rig.json says its body is where the thesis's pinhole is,
	 * looking as it looks */
	struct srt_error err;
	struct srt_scene *rig = srt_scene_load_file("scenes/rig.json", &err);
	struct srt_scene *thesis = srt_scene_load_file("scenes/thesis.json", &err);
	if (!CHECK(rig != NULL && thesis != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		srt_scene_destroy(rig);
		srt_scene_destroy(thesis);
		return;
	}
	test_check_same_pose(srt_scene_rig_body(rig), srt_scene_rig_body(thesis), 1e-11);
	CHECK(srt_scene_rig_count(rig) == 3);
	const char *names[3] = {"left", "right", "wide"};
	for (int i = 0; i < 3; i++) {
		struct srt_rig_camera rc;
		CHECK(srt_scene_rig_camera(rig, i, &rc) && !strcmp(rc.name, names[i]));
	}
	/* the single image is the left camera's, at its size */
	struct srt_render_settings st = srt_scene_settings(rig);
	CHECK(st.width == 640 && st.height == 480);
	CHECK(srt_scene_object_count(rig) == srt_scene_object_count(thesis));
	srt_scene_destroy(rig);
	srt_scene_destroy(thesis);
}

const struct test_case tests_rig[] = {
	{"a two-camera rig reads back as given", two_camera_rig_reads_back_as_given},
	{"a rig camera at a body pose composes the poses",
	 rig_camera_at_a_body_pose_composes_the_poses},
	{"a rig without a camera renders camera 0", rig_without_a_camera_renders_camera_0},
	{"a scene without a rig is the rig of its camera",
	 scene_without_a_rig_is_the_rig_of_its_camera},
	{"the scene camera's thin lens keeps its focus in the rig",
	 thin_lens_of_the_scene_camera_keeps_its_focus_in_the_rig},
	{"repeated camera names are refused naming both",
	 repeated_camera_names_are_refused_naming_both},
	{"bad rigs are refused at their line and field", bad_rigs_are_refused_at_their_line_and_field},
	{"a rig file is read relative to the scene", rig_file_is_read_relative_to_the_scene},
	{"set_rig checks names, poses and counts", set_rig_checks_names_poses_and_counts},
	{"the example scenes/rig.json sits at the thesis's pinhole",
	 example_rig_sits_at_the_thesis_pinhole},
	{NULL, NULL},
};
