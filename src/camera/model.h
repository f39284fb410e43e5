/* The camera-model registry: what a model *is*, written once per model.
 *
 * Each model is one file of src/camera/ that defines one
 * `const struct camera_model camera_model_NAME`: its canonical name and
 * aliases, its parameter table (key, type, range, default, doc, where the
 * value is stored in struct srt_camera_desc), its set-up (validation of
 * the cross-field rules and the derived state), its two maps, and what it
 * writes into a camera file. The list of models is the X-macro
 * SRT_CAMERA_MODEL_LIST in the public header; registry.c turns it into
 * the table every other part reads: the scene loader, the command line,
 * --help, the camera file and the messages ("did you mean", "key X is not
 * a parameter of model Y"). docs/adding-a-camera-model.md walks through
 * adding one. */
#ifndef SRT_CAMERA_MODEL_H
#define SRT_CAMERA_MODEL_H

#include <stddef.h>

#include "camera/calibration.h"
#include "camera/setup.h"
#include "camera/state.h"

struct cJSON;

/* A model's parameter is the public struct srt_camera_param (sewerrt.h):
 * key, group, type, offset in struct srt_camera_desc, range, default,
 * choices, doc. */

struct camera_model {
	enum srt_camera_kind kind;
	const char *name;           /* canonical, as scene files write it */
	const char *const *aliases; /* NULL-terminated, or NULL */
	const char *title;          /* for messages: "Kannala-Brandt model" */
	const char *doc;            /* one line for --help */
	const struct srt_camera_param *params;
	int nparams;
	/* Pairs of keys a scene file or command line may not both give. */
	const char *const (*exclusive)[2];
	int nexclusive;
	/* Validates d's model parameters (ranges are checked already) and
	 * derives cam's state; the pose, frame, width and height are set.
	 * Errors name their field with camera_fail(). */
	bool (*setup)(struct camera *cam, const struct srt_camera_desc *d,
		      struct srt_error *err);
	/* image point -> camera-frame direction (any length > 0); false: no
	 * ray. NULL for the plain camera, which has no centre. */
	bool (*unproject)(const struct camera *cam, double px, double py, struct vec3 *dir);
	/* camera-frame direction -> image point; false outside the valid field. */
	bool (*project)(const struct camera *cam, struct vec3 dir, double *px, double *py);
	/* Adds the model's intrinsics to the camera file's root object (the
	 * common fields, extrinsics and "sewerrt" placement, are written by
	 * camera_json.c); sewerrt is the "sewerrt" object for fields that
	 * only sewerrt reads. */
	void (*export_json)(const struct camera *cam, const struct srt_camera_desc *d,
			    struct cJSON *root, struct cJSON *sewerrt);
	/* What the camera is in vision terms (camera/calibration.h): fills
	 * out exactly from cam's derived state, or returns false with
	 * *why_not saying why no calibration family states it (a phrase
	 * that follows the model's name: "has two hemispheres on one
	 * image, ..."). NULL: the model has no vision form. */
	bool (*calibration)(const struct camera *cam, struct camera_calibration *out,
			    const char **why_not);
};

/* The most distinct scene-file keys (pose, parameters, groups), and the
 * most names and aliases, all the models together may have: what a
 * reader's tables hold (the registry suite checks the models fit). */
#define CAMERA_MAX_KEYS 96

/* The registry, indexed by enum srt_camera_kind. */
extern const struct camera_model *const camera_models[SRT_CAMERA_KIND_COUNT];

/* NULL for a kind out of range. */
const struct camera_model *camera_model_of(enum srt_camera_kind kind);
/* By canonical name or alias; '-' and '_' match each other. NULL: none. */
const struct camera_model *camera_model_find(const char *name);
/* A model's parameter by key (a group member by its own key); NULL: none. */
const struct srt_camera_param *camera_model_param(const struct camera_model *m,
						  const char *key);

/* Each parameter of d's model within its table's range (camera_init runs
 * it before the model's set-up). */
bool camera_check_params(const struct camera_model *m, const struct srt_camera_desc *d,
			 struct srt_error *err);

/* The value stored for p in d (NUMBER; a CHOICE's index). */
double camera_param_get(const struct srt_camera_desc *d, const struct srt_camera_param *p);
/* A LIST's values: *count and a pointer into d. */
const double *camera_param_list(const struct srt_camera_desc *d,
				const struct srt_camera_param *p, int *count);

/* Table entries several models share, so that a key means one thing. */
#define CAMERA_DESC_AT(field) offsetof(struct srt_camera_desc, field)
#define CAMERA_INTRINSIC(k, lo, what, def_what)                                    \
	{.key = #k, .group = "intrinsics", .type = SRT_PARAM_NUMBER,                   \
	 .offset = CAMERA_DESC_AT(k), .min = lo, .max = INFINITY, .def = 0,            \
	 .def_doc = def_what, .zero_default = true, .doc = what}
#define CAMERA_PARAMS_INTRINSICS                                                   \
	CAMERA_INTRINSIC(fx, 0, "focal length along x, pixels",                        \
			 "0: from fov and the image circle"),                           \
	CAMERA_INTRINSIC(fy, 0, "focal length along y, pixels", "0: fx"),              \
	CAMERA_INTRINSIC(cx, -INFINITY, "principal point x, pixels from the left edge", \
			 "0: the image centre"),                                        \
	CAMERA_INTRINSIC(cy, -INFINITY, "principal point y, pixels from the top edge",  \
			 "0: the image centre")
/* The thesis's projection rectangle (plain, pinhole), scene units. */
#define CAMERA_PARAMS_RECTANGLE                                                    \
	{.key = "real_width", .type = SRT_PARAM_NUMBER,                                \
	 .offset = CAMERA_DESC_AT(real_width), .min = 0, .min_open = true,             \
	 .max = INFINITY, .def = 2, .doc = "width of the projection rectangle"},       \
	{.key = "real_height", .type = SRT_PARAM_NUMBER,                               \
	 .offset = CAMERA_DESC_AT(real_height), .min = 0, .max = INFINITY, .def = 0,   \
	 .def_doc = "0 (real_width x height / width: square pixels)",                  \
	 .doc = "height of the projection rectangle"}
/* half_width and half_height from real_width and real_height. */
void camera_set_rectangle(struct camera *cam, const struct srt_camera_desc *d);
#define CAMERA_PARAM_CIRCLE                                                        \
	{.key = "circle", .type = SRT_PARAM_CHOICE, .offset = CAMERA_DESC_AT(circle),   \
	 .choices = camera_circle_names, .nchoices = 3, .def = SRT_CIRCLE_INSCRIBED,   \
	 .choice_aliases = camera_circle_aliases,                                      \
	 .doc = "where the image circle (the field's edge) lies"}
/* A fisheye-like field of view across the image circle, degrees. */
#define CAMERA_PARAM_FOV(what)                                                     \
	{.key = "fov", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(fov_deg),     \
	 .min = 0, .max = 360, .def = 0,                                               \
	 .def_doc = "0: 180, or the whole valid field when fx is given",              \
	 .zero_default = true, .doc = what}
#define CAMERA_DISTORTION(k, what)                                                 \
	{.key = #k, .group = "distortion", .type = SRT_PARAM_NUMBER,                   \
	 .offset = CAMERA_DESC_AT(k), .min = -INFINITY, .max = INFINITY, .def = 0,     \
	 .doc = what}

#define CAMERA_PARAM_ALPHA                                                         \
	{.key = "alpha", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(alpha),     \
	 .min = 0, .max = 1, .def = 0.6,                                               \
	 .doc = "the pinhole's shift: 0 a pinhole, 1/2 a sphere's equivalent"}

/* The unified models (eucm.c), shared by ucm.c: set-up for a given beta,
 * and the camera file. */
bool camera_eucm_setup(struct camera *cam, const struct srt_camera_desc *d, double beta,
		       const char *model, const char *why, struct srt_error *err);
void camera_unified_export(const struct camera *cam, const struct srt_camera_desc *d,
			   struct cJSON *root, struct cJSON *sewerrt);
/* In vision terms the models are themselves: UCM (alpha), EUCM (alpha,
 * beta). */
bool camera_unified_calibration(const struct camera *cam, struct camera_calibration *out,
				const char **why_not);

/* The panoramas (equirectangular.c), shared by cylindrical.c. */
#define CAMERA_PARAM_HFOV                                                          \
	{.key = "fov", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(fov_deg),     \
	 .min = 0, .max = 360, .def = 0, .def_doc = "0: 360, a full turn",             \
	 .zero_default = true, .doc = "horizontal field of view, degrees of longitude"}
void camera_panorama_setup(struct camera *cam, const struct srt_camera_desc *d);
void camera_panorama_export(const struct camera *cam, const struct srt_camera_desc *d,
			    struct cJSON *root, struct cJSON *sewerrt);
extern const char *const camera_law_names[4];

#endif
