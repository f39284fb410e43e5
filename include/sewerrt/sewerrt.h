/*
 * sewerrt — a Whitted ray tracer built around exact camera models.
 *
 * The public C API. Every name carries the srt_ prefix. Handles are opaque;
 * each *_create / *_load has a matching *_destroy. Calls that can fail take
 * a struct srt_error * (may be NULL) and return NULL, -1 or false; the
 * library never exits the process.
 *
 * Usage: build or load a scene, srt_scene_commit() it, srt_render() it
 * through a camera, write the image.
 *
 * Threads: srt_render uses its own worker threads, and writing a rendered
 * image's PNG (srt_image_write, srt_write_outputs) up to as many as its
 * render used (srt_render_settings.threads). Several renders of one
 * committed scene may run at once; changing or committing a scene while a
 * render of it runs is not allowed. Distinct handles are independent.
 */
#ifndef SEWERRT_H
#define SEWERRT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SRT_VERSION_STRING "0.1.0"

/* The library is built with hidden visibility; only these are exported. */
#if defined(__GNUC__)
#define SRT_API __attribute__((visibility("default")))
#else
#define SRT_API
#endif

/* ---- errors ------------------------------------------------------------ */

enum srt_status {
	SRT_OK = 0,
	SRT_ERR_IO,         /* a file could not be read or written */
	SRT_ERR_PARSE,      /* a file is not valid JSON / mesh / ... */
	SRT_ERR_INVALID,    /* a value is out of range, of the wrong type, unknown */
	SRT_ERR_NOMEM,      /* an allocation failed */
	SRT_ERR_STATE       /* a call out of order, e.g. rendering an uncommitted scene */
};

/* The place an error names travels as data beside the message: a caller
 * (the scene loader, the program) points at it without reading the text. */
struct srt_error {
	enum srt_status code;
	char message[1024]; /* "file:line:col: path: what is wrong" where known */
	char file[256];     /* the file, or "" */
	int line, column;   /* 1-based; 0: not known */
	char path[128];     /* the JSON path ("camera.intrinsics.fx"), or "" */
	char field[64];     /* the parameter or field at fault ("fov", "fx"), or "" */
	int detail;         /* where in message the description starts, after the
			       place it names (srt_error_detail) */
};

SRT_API const char *srt_status_name(enum srt_status code);
/* The message without the place it names ("must be in [0, 360], got 400"
 * for "camera: fov: must be ..."), for a caller that says the place in its
 * own words (the program names its option). */
SRT_API const char *srt_error_detail(const struct srt_error *err);

/* ---- plain values ------------------------------------------------------ */

struct srt_vec3 {
	double x, y, z;
};

struct srt_color {
	double r, g, b; /* linear, nominally 0..1 */
};

/* A pivot places an object: p_world = translate + scale * R(rotate) * p_local.
 * rotate holds Euler angles in degrees, applied about x, then y, then z. */
struct srt_pivot {
	struct srt_vec3 translate;
	struct srt_vec3 rotate_deg;
	double scale;
};

SRT_API struct srt_pivot srt_pivot_identity(void);

/* Phong material (thesis eq. 18-22) with Whitted's reflection and
 * refraction weights. Channel-wise: colour multiplies ambient and diffuse. */
struct srt_material {
	struct srt_color color;
	double ambient;      /* r_a */
	double diffuse;      /* r_d */
	double specular;     /* r_z */
	double shininess;    /* h */
	double reflection;   /* weight of the reflected ray, 0..1 */
	double transparency; /* weight of the refracted ray, 0..1 */
	double ior;          /* index of refraction, >= 1 typical, > 0 */
	/* A texture id (srt_scene_add_texture, >= 1) whose colour multiplies
	 * color at each hit; 0: none. Ids start at 1 so that a zeroed
	 * material has none. */
	int texture;
};

SRT_API struct srt_material srt_material_default(void);

/* ---- textures ------------------------------------------------------------ */

/* How texture coordinates outside [0, 1) come back into it. */
enum srt_wrap {
	SRT_WRAP_REPEAT = 0, /* the image tiles the plane */
	SRT_WRAP_CLAMP,      /* the edge texels continue outwards */
	SRT_WRAP_MIRROR      /* every other tile flipped */
};

/* What a texture is: an image file or a pattern computed exactly. */
enum srt_pattern {
	SRT_PATTERN_IMAGE = 0, /* path: PNG, JPEG, Radiance HDR, ... */
	/* cell (i, j) = [i, i+1) x [j, j+1) of the transformed uv is color
	 * where i + j is even, else color2 */
	SRT_PATTERN_CHECKER,
	/* lines of color2, line_width wide (in transformed uv), centred on the
	 * integer u and v, over color */
	SRT_PATTERN_GRID
};

/* How a texture look-up is filtered. */
enum srt_texture_filter {
	/* by the footprint of each ray, from its camera model's own pixel ->
	 * ray map and widened by reflection and refraction: mip-mapped,
	 * anisotropic look-ups (images), the exact average (patterns) */
	SRT_TEXTURE_FOOTPRINT = 0,
	SRT_TEXTURE_BILINEAR, /* the point's value, bilinear between texels */
	SRT_TEXTURE_NEAREST   /* the point's value, the nearest texel */
};

/* uv' = R(rotate_deg) * (scale * uv) + offset: scale per axis first,
 * then a rotation about the uv origin, then the offset. */
struct srt_uv_transform {
	double scale[2];
	double rotate_deg;
	double offset[2];
};

struct srt_texture {
	enum srt_pattern pattern;
	/* SRT_PATTERN_IMAGE: the file (relative paths: to the current
	 * directory; the scene loader resolves a scene file's own). The scene
	 * copies the string, and loads a file used by several textures once. */
	const char *path;
	/* IMAGE: -1 by the file (8- and 16-bit images are sRGB-encoded, HDR
	 * and floating point ones linear), 0 linear, 1 sRGB */
	int srgb;
	enum srt_wrap wrap;
	enum srt_texture_filter filter;
	struct srt_color color, color2; /* the patterns' colours; IMAGE: a tint (color) */
	double line_width;              /* GRID, in (0, 1) */
	struct srt_uv_transform uv;
	/* IMAGE: a file that cannot be read becomes a visible magenta and
	 * black checker and a warning (srt_scene_warning) instead of an error */
	bool fallback;
};

/* An image texture with no path yet, white tint, repeat, footprint
 * filtering, identity transform; the patterns' colours white and black,
 * line_width 0.05. */
SRT_API struct srt_texture srt_texture_default(void);

/* The largest image a texture may hold: SRT_MAX_TEXTURE_SIDE on a side and
 * SRT_MAX_TEXTURE_PIXELS in all (a 16384 x 16384 image's mip-maps in
 * linear float RGB are 4.3 GB). Larger files are refused before decoding. */
#define SRT_MAX_TEXTURE_SIDE 32768
#define SRT_MAX_TEXTURE_PIXELS (16384LL * 16384LL)

enum srt_falloff {
	SRT_FALLOFF_NONE = 0,
	SRT_FALLOFF_INVERSE_SQUARE /* I = intensity / r^2 (thesis eq. 2, 4*pi folded in) */
};

/* A point light, or an area light that casts soft shadows. */
enum srt_light_shape {
	SRT_LIGHT_POINT = 0,
	SRT_LIGHT_SPHERE, /* a sphere of radius about position, emitting evenly */
	SRT_LIGHT_RECT    /* a rectangle centred on position, edges edge_u and
			     edge_v, emitting on the side of edge_u x edge_v */
};

/* An area light of intensity I gives, far away, what a point light of
 * intensity I at its centre gives (a rectangle: along its normal): its
 * radiance is I / (pi r^2) for a sphere and I / area for a rectangle,
 * which emits as cos of the angle to its normal. Shading integrates it
 * with samples shadow rays a point, stratified over the light and the
 * same for every run (docs/lights.md). A point light ignores shape's
 * fields (radius, edges, samples). */
struct srt_light {
	struct srt_vec3 position;
	struct srt_color color;
	double intensity;
	enum srt_falloff falloff;
	enum srt_light_shape shape;
	double radius;                  /* SRT_LIGHT_SPHERE, > 0 */
	struct srt_vec3 edge_u, edge_v; /* SRT_LIGHT_RECT, not parallel */
	int samples;                    /* area lights: 0 gives 16 */
};

/* The camera models, listed once: X(ID, name) for each, ID naming
 * SRT_CAMERA_ID and name the model's canonical name (its descriptor is
 * camera_model_<name> in src/camera/<name>.c; docs/cameras.md states each).
 * New models go at the end, so the values of the others stay. */
#define SRT_CAMERA_MODEL_LIST(X)                                                   \
	X(PLAIN, plain)                     /* parallel projection (thesis 4.2.1) */   \
	X(PINHOLE, pinhole)                 /* perspective (4.2.2), OpenCV radtan */   \
	X(FISHEYE, fisheye)                 /* the four fisheye laws */                \
	X(FISHEYE360, fisheye360)           /* the thesis's two hemispheres (4.2.3) */ \
	X(KANNALA_BRANDT, kannala_brandt)   /* OpenCV's fisheye model */               \
	X(DOUBLE_SPHERE, double_sphere)     /* Usenko et al. 2018 */                   \
	X(UCM, ucm)                         /* unified camera model */                 \
	X(EUCM, eucm)                       /* extended unified camera model */        \
	X(EQUIRECTANGULAR, equirectangular) /* longitude x latitude */                 \
	X(CYLINDRICAL, cylindrical)         /* longitude x perspective height */   \
	X(PINHOLE_FOV, pinhole_fov)         /* Devernay-Faugeras FOV model, w */   \
	X(SCARAMUZZA, scaramuzza)           /* OCamCalib's polynomial model */   \
	X(MEI, mei)                         /* Mei and Rives 2007, radtan */

enum srt_camera_kind {
#define SRT_CAMERA_KIND_(id, name) SRT_CAMERA_##id,
	SRT_CAMERA_MODEL_LIST(SRT_CAMERA_KIND_)
#undef SRT_CAMERA_KIND_
};
#define SRT_CAMERA_COUNT_(id, name) +1
enum { SRT_CAMERA_KIND_COUNT = 0 SRT_CAMERA_MODEL_LIST(SRT_CAMERA_COUNT_) };
#undef SRT_CAMERA_COUNT_
/* The thesis's spherical camera is the default fisheye. */
#define SRT_CAMERA_FISHEYE180 SRT_CAMERA_FISHEYE

/* Fisheye projection laws: image radius r of a ray at angle theta from
 * the view axis. */
enum srt_fisheye_law {
	SRT_FISHEYE_ORTHOGRAPHIC = 0, /* r = f sin(theta), the thesis's */
	SRT_FISHEYE_EQUIDISTANT,      /* r = f theta */
	SRT_FISHEYE_EQUISOLID,        /* r = 2 f sin(theta / 2) */
	SRT_FISHEYE_STEREOGRAPHIC     /* r = 2 f tan(theta / 2) */
};

/* Where a fisheye's image circle (the edge of its field of view) lies. */
enum srt_image_circle {
	SRT_CIRCLE_INSCRIBED = 0, /* touches the shorter sides */
	SRT_CIRCLE_FILL_WIDTH,    /* touches the left and right sides */
	SRT_CIRCLE_DIAGONAL       /* through the corners: full frame */
};

#define SRT_CAMERA_MAX_PARAMS 48

/* What a camera description's position is. The thesis puts the pinhole's
 * position at the centre of its projection rectangle and the pinhole
 * (the centre of projection) pinhole_distance ahead of it; every vision
 * tool means a camera's pose to be its centre of projection. */
enum srt_camera_anchor {
	SRT_ANCHOR_RECTANGLE = 0, /* the thesis's: position is the rectangle's centre */
	SRT_ANCHOR_CENTER         /* position is the centre of projection */
};

/* Camera description. position is P_k, the centre of the projection
 * rectangle (with anchor SRT_ANCHOR_CENTER, the centre of projection:
 * srt_camera_desc_place); look_at fixes the view direction s_k; up need only be
 * non-parallel to s_k. real_height <= 0 means "real_width * height / width"
 * (square pixels). For the pinhole, fov_deg > 0 sets pinhole_distance from
 * tan(fov/2) = (real_width/2) / pinhole_distance (thesis 4.2.2).
 *
 * Every field after fov_deg is 0 by default, and 0 means "the model's
 * default" (docs/cameras.md gives each model's formula):
 * - fov_deg for the fisheyes, Kannala-Brandt, Double Sphere, (E)UCM: the
 *   full field of view across the image circle (default 180; with fx
 *   given, 0 is the model's whole valid field); for the panoramas the
 *   horizontal field (default 360). A model refuses a field its law or
 *   parameters cannot reach.
 * - fx, fy, cx, cy: intrinsics in pixels, the vision models' convention;
 *   (cx, cy) in continuous image coordinates, (0, 0) the top-left corner
 *   of the image, so the centre of a W x H image is (W/2, H/2) (OpenCV's
 *   cx is this cx - 0.5). When fx is 0 (fy must be 0 too) the focal
 *   length is derived from fov_deg and the image circle, for the pinhole
 *   from its rectangle (fx = d_s W / real_width); fy 0 is fx; cx, cy 0
 *   the image centre.
 * - k1, k2, k3, p1, p2: OpenCV radial-tangential distortion of the pinhole;
 *   k1..k4: Kannala-Brandt's theta polynomial.
 * - xi, alpha, beta: Double Sphere (xi in (-1, 1], alpha in [0, 1]), UCM
 *   (alpha), EUCM (alpha, beta > 0; 0 means 1). xi and alpha 0 are values.
 * - aperture (lens diameter, scene units) and focus_distance (from the
 *   pinhole along the view axis; 0: the plane through look_at): the
 *   pinhole's thin lens; aperture 0 is a pinhole.
 * - vfov_deg: the panoramas' vertical field (equirectangular default 180;
 *   cylindrical default: square pixels).
 * A model ignores the fields of the others. */
struct srt_camera_desc {
	enum srt_camera_kind kind;
	struct srt_vec3 position;
	struct srt_vec3 look_at;
	struct srt_vec3 up;
	/* What position places (the pinhole's; the other models' position is
	 * their centre of projection either way). */
	enum srt_camera_anchor anchor;
	double real_width;
	double real_height;
	double pinhole_distance;
	double fov_deg;
	enum srt_fisheye_law law;
	enum srt_image_circle circle;
	double fx, fy, cx, cy;
	double k1, k2, k3, k4, p1, p2;
	double xi, alpha, beta;
	double aperture, focus_distance;
	double vfov_deg;
	/* The parameters of models that have no named field above, where
	 * each model's parameter table puts them; set and read them by key
	 * (srt_camera_desc_set). */
	double params[SRT_CAMERA_MAX_PARAMS];
};

/* A camera made ready for use: both directions of its model. */
struct srt_camera;

/* Validates desc for a width x height image; messages read
 * "camera: field: what". */
SRT_API struct srt_camera *srt_camera_create(const struct srt_camera_desc *desc,
					     int width, int height,
					     struct srt_error *err);
SRT_API void srt_camera_destroy(struct srt_camera *cam);
/* The ray through image point (px, py) (continuous coordinates, pixel
 * (x, y) spans [x, x+1) x [y, y+1)), dir of unit length; lens_u, lens_v in
 * [0, 1) pick the point on a thin lens (ignored without one). false: the
 * model gives that point no ray. */
SRT_API bool srt_camera_ray(const struct srt_camera *cam, double px, double py,
			    double lens_u, double lens_v, struct srt_vec3 *origin,
			    struct srt_vec3 *dir);
/* Where a world point appears, in the closed image [0, W] x [0, H]: false
 * when the camera does not see it (behind it, outside its valid field or
 * its image). A thin lens projects through its centre. */
SRT_API bool srt_camera_project(const struct srt_camera *cam, struct srt_vec3 point,
				double *px, double *py);
/* The same for n points at once (bindings such as the Python package,
 * and tools, call these instead of n calls). srt_camera_rays: the
 * centre-of-lens ray through each image point pixels[2i], pixels[2i+1];
 * srt_camera_project_points: where each world point points[3i..3i+2]
 * appears. Where the camera gives no ray or does not see the point,
 * valid[i] is 0 and the outputs hold NaN. Any of origins, dirs, valid may
 * be NULL. Returns how many were valid. */
SRT_API size_t srt_camera_rays(const struct srt_camera *cam, size_t n, const double *pixels,
			       double *origins, double *dirs, uint8_t *valid);
SRT_API size_t srt_camera_project_points(const struct srt_camera *cam, size_t n,
					 const double *points, double *pixels, uint8_t *valid);
/* Writes the camera, every intrinsic and extrinsic in the conventions of
 * its model's origin (OpenCV's for its models), as JSON (docs/cameras.md). */
SRT_API bool srt_camera_write_json(const struct srt_camera *cam, const char *path,
				   struct srt_error *err);

/* Points cam along dir (the view direction s_k) from its position:
 * look_at = position + dir / max|component|. false for a zero or
 * non-finite dir, cam unchanged. */
SRT_API bool srt_camera_set_direction(struct srt_camera_desc *cam, struct srt_vec3 dir);

/* ---- poses ------------------------------------------------------------- */

/* A rigid transform, named by what it maps: a pose "a_from_b" maps a
 * point's coordinates in frame b to frame a, p_a = R(q) p_b + t. q is a
 * unit quaternion in (x, y, z, w) order, TUM's and Eigen's storage order
 * (Hamilton convention: R(q) v = q v q*). docs/datasets.md states the
 * frames. */
struct srt_pose {
	struct srt_vec3 t;
	double q[4]; /* x, y, z, w */
};

SRT_API struct srt_pose srt_pose_identity(void);
/* a_from_c = a_from_b * b_from_c. */
SRT_API struct srt_pose srt_pose_compose(struct srt_pose a_from_b, struct srt_pose b_from_c);
SRT_API struct srt_pose srt_pose_inverse(struct srt_pose a_from_b);
SRT_API struct srt_vec3 srt_pose_apply(struct srt_pose a_from_b, struct srt_vec3 p_b);
/* The rotation matrix R(q) and the homogeneous 4 x 4 [R t; 0 0 0 1]. */
SRT_API void srt_pose_rotation(struct srt_pose pose, double r[3][3]);
SRT_API void srt_pose_matrix(struct srt_pose pose, double m[4][4]);
/* From a 4 x 4 matrix, its 16 elements row by row: its top-left 3 x 3
 * must be a rotation (orthonormal to 1e-6, determinant +1) and its last
 * row 0 0 0 1; false (with err) otherwise. */
SRT_API bool srt_pose_from_matrix(const double rows[16], struct srt_pose *pose,
				  struct srt_error *err);
/* Places d by its centre of projection: world_from_camera maps the
 * camera frame (OpenCV's: x right, y down, z forward) to the world. Sets
 * position (the centre), look_at, up and anchor (SRT_ANCHOR_CENTER); the
 * model's parameters stay. false for a non-finite pose or one whose
 * quaternion is zero. */
SRT_API bool srt_camera_desc_place(struct srt_camera_desc *d, struct srt_pose world_from_camera);
/* A made camera's pose: world_from_camera at its centre of projection
 * (for the plain camera, the centre of its rectangle). */
SRT_API struct srt_pose srt_camera_pose(const struct srt_camera *cam);
SRT_API int srt_camera_width(const struct srt_camera *cam);
SRT_API int srt_camera_height(const struct srt_camera *cam);
SRT_API enum srt_camera_kind srt_camera_kind_of(const struct srt_camera *cam);

/* ---- the camera-model registry ---------------------------------------- */

/* Every model describes itself: its names, and a table of its parameters
 * with their types, ranges, defaults, docs and where each is stored in
 * struct srt_camera_desc. Scene files, the program's options and --help
 * are read from it; so can any caller. */

enum srt_param_type {
	SRT_PARAM_NUMBER = 0, /* one double at offset */
	SRT_PARAM_CHOICE,     /* an enum at offset, named by choices[] */
	SRT_PARAM_LIST        /* a double count at offset, then up to max_count values */
};

struct srt_camera_param {
	/* The scene-file key. Without a group it is also the command-line
	 * option, '_' written '-' ("focus_distance": --focus-distance). */
	const char *key;
	/* The scene-file object holding the key ("intrinsics": {"fx": ..}),
	 * and the command-line option --GROUP that takes the group's members
	 * in table order, comma-separated; NULL: a key of its own. */
	const char *group;
	enum srt_param_type type;
	size_t offset; /* in struct srt_camera_desc */
	/* Values allowed (a NUMBER, each element of a LIST): from min to max,
	 * open at an end where min_open / max_open. A model's set-up may
	 * narrow them further (a fisheye law's largest field). */
	double min, max;
	bool min_open, max_open;
	/* A fresh description of the model holds def (a CHOICE: its index);
	 * def_doc, where not NULL, says what the default means. */
	double def;
	const char *def_doc;
	/* 0 stands for a default the model derives (fx 0: from the field of
	 * view): a scene file or command line that writes 0 out is refused as
	 * ambiguous, and leaves the key out instead. */
	bool zero_default;
	const char *const *choices; /* CHOICE: the names, by value */
	int nchoices;
	/* CHOICE: other names, as pairs {alias, name, alias, name, ..., NULL}
	 * ("width" for "fill_width"); NULL: none. */
	const char *const *choice_aliases;
	int max_count;              /* LIST: the most values */
	bool optional;              /* may be left off the end of its group's list */
	const char *doc;            /* one line, with the unit */
};

/* The model's canonical name ("kannala_brandt"), title ("Kannala-Brandt
 * model"), one-line description, and NULL-terminated aliases (never
 * NULL); NULL for a kind out of range. */
SRT_API const char *srt_camera_model_name(enum srt_camera_kind kind);
SRT_API const char *srt_camera_model_title(enum srt_camera_kind kind);
SRT_API const char *srt_camera_model_doc(enum srt_camera_kind kind);
SRT_API const char *const *srt_camera_model_aliases(enum srt_camera_kind kind);
/* The model a name or alias means ('-' and '_' alike); false: none. */
SRT_API bool srt_camera_model_find(const char *name, enum srt_camera_kind *kind);
/* The model's parameters, index 0 .. count - 1; NULL out of range. */
SRT_API int srt_camera_model_param_count(enum srt_camera_kind kind);
SRT_API const struct srt_camera_param *srt_camera_model_param(enum srt_camera_kind kind,
							      int index);
/* By key (a group's member by its own key, or "group.key"); NULL: the
 * model has no such parameter. */
SRT_API const struct srt_camera_param *srt_camera_model_find_param(
	enum srt_camera_kind kind, const char *key);

/* The index-th pair of keys model kind does not take together (*a, *b);
 * false past the last. */
SRT_API bool srt_camera_model_exclusive(enum srt_camera_kind kind, int index, const char **a,
					const char **b);

/* Checks a value a scene file or command line writes out for parameter
 * p: where 0 stands for a default the model derives (fx 0: from the
 * field of view), writing 0 is ambiguous and refused; leaving it out is
 * how to ask for the default. */
SRT_API bool srt_camera_param_check_explicit(const struct srt_camera_param *p, double v,
					     struct srt_error *err);

/* Makes d a fresh description of model kind: its pose (position, look_at,
 * up, anchor) kept, every model parameter at its model's default. */
SRT_API void srt_camera_desc_reset(struct srt_camera_desc *d, enum srt_camera_kind kind);
/* Sets parameter key of d's model: n values (1 for a NUMBER; a LIST's
 * length; a CHOICE's index as a number), stored where the table says. The
 * ranges are checked when the camera is created, not here; false (with
 * err) for a key the model does not have or a count that does not fit. */
SRT_API bool srt_camera_desc_set(struct srt_camera_desc *d, const char *key,
				 const double *values, int n, struct srt_error *err);
/* Sets a CHOICE parameter by name ("equidistant"). */
SRT_API bool srt_camera_desc_set_choice(struct srt_camera_desc *d, const char *key,
					const char *name, struct srt_error *err);
/* Reads parameter key of d's model into values (at most max): its count,
 * or -1 when the model has no such parameter. */
SRT_API int srt_camera_desc_get(const struct srt_camera_desc *d, const char *key,
				double *values, int max);
/* keys are the parameters a scene file or command line gave for model
 * kind: false (err->field the later key) when two of them may not be
 * given together (the pinhole's fov and its intrinsics). */
SRT_API bool srt_camera_check_given(enum srt_camera_kind kind, const char *const *keys,
				    size_t n, struct srt_error *err);

/* Pixel reconstruction filters for samples > 1. */
enum srt_filter {
	SRT_FILTER_BOX = 0, /* equal weights over the pixel */
	SRT_FILTER_TENT     /* 1 - |d| per axis over two pixels' width */
};

/* How rays find objects. */
enum srt_accel {
	SRT_ACCEL_BVH = 0, /* a bounding volume hierarchy over every primitive,
			      watertight triangle test */
	SRT_ACCEL_LINEAR   /* the thesis's walk over the objects (each behind
			      its bounding sphere when bounding_spheres), its
			      two-phase triangle test */
};

/* Ground-truth buffers a render keeps beside the colour (bit mask). */
enum srt_aov {
	SRT_AOV_DISTANCE = 1,  /* along the primary ray, to the first hit */
	SRT_AOV_DEPTH = 2,     /* z-depth: along the view axis */
	SRT_AOV_NORMAL = 4,    /* world-space shading normal, facing the ray */
	SRT_AOV_OBJECT_ID = 8, /* the object's id, -1 for none */
	SRT_AOV_POSITION = 16  /* world-space hit point */
};
#define SRT_AOV_ALL 31

/* How far a render is (srt_render_settings.progress). */
struct srt_progress {
	int tiles_done, tiles;    /* 64 x 64 tiles finished, of all */
	uint64_t rays;            /* rays traced so far: primary, secondary, shadow */
	double seconds;           /* since the render started */
	/* The tile just finished, pixels [tile_x, tile_x + tile_width) x
	 * [tile_y, tile_y + tile_height), of image, the image being rendered
	 * (a preview window shows each tile as it is done). During the call
	 * that tile's pixels, and those of every tile reported before it, are
	 * final and may be read (srt_image_pixel, srt_image_ground_truth,
	 * srt_image_picture_rect); the other pixels are being written by the
	 * workers, so the image is read whole only once srt_render returns it. */
	int tile_x, tile_y, tile_width, tile_height;
	const struct srt_image *image;
};

struct srt_render_settings {
	int width, height;        /* pixels */
	int max_depth;            /* recursion limit; 0 = primary rays only */
	struct srt_color background;
	struct srt_color ambient; /* I_A of eq. 18 */
	bool bounding_spheres;    /* SRT_ACCEL_LINEAR: test each object's bounding
				     sphere first */
	int threads;              /* worker threads; 0 = one per online core */
	/* A secondary ray whose weight in the pixel (the product of the
	 * reflection and transparency weights above it) is below this is not
	 * traced; 0 traces every ray to max_depth. 0..1, default 1/512. */
	double min_weight;
	/* Fields below: 0 is the default. */
	int samples;              /* per pixel, stratified and jittered; 0 or 1: the centre */
	enum srt_filter filter;
	uint64_t seed;            /* of the jitter; the image depends on it, not on threads */
	/* Adaptive subsampling (thesis 3.4.1): > 0 turns it on with this
	 * colour threshold (max channel difference); 0 off. One sample a pixel. */
	double adaptive;
	enum srt_accel accel;
	unsigned aovs;            /* SRT_AOV_* to keep */
	/* Called after each finished 64 x 64 tile, from the worker thread
	 * that finished it, one call at a time (the calls are serialised,
	 * tiles_done rises by one each); it should return quickly. Returning
	 * false stops the render: srt_render then fails (SRT_ERR_STATE,
	 * "cancelled"). NULL: no reports. The image never depends on it. */
	bool (*progress)(void *ctx, const struct srt_progress *progress);
	void *progress_ctx;
	/* Which tiles this render traces, to spread one image over
	 * processes (docs/distributed.md): NULL traces them all. Otherwise
	 * each worker thread calls it for its next tile (the calls are
	 * serialised, with the progress calls) and traces the tile it
	 * returns, 0 .. srt_render_tile_count - 1, until it returns -1 (or
	 * any value outside that range). Each tile should be returned once:
	 * one returned twice is traced twice, and counted twice in progress. The tiles it never returns keep "no
	 * ray": black, mask 0, ground truth NaN. A tile's pixels do not
	 * depend on which other tiles are traced, here or elsewhere, so
	 * tiles traced in several renders and carried over with
	 * srt_image_pack / srt_image_unpack make the image one render of
	 * all would, bit for bit. Progress then counts the tiles traced of
	 * all the image's. */
	int (*next_tile)(void *ctx);
	void *tile_ctx;
};

#define SRT_MAX_IMAGE_SIDE 65536
/* Largest coordinate, size or scale a scene may hold: squares (in dot
 * products) stay finite in double precision. */
#define SRT_MAX_COORD 1e150
#define SRT_MAX_DEPTH 64
#define SRT_MAX_SAMPLES 4096 /* samples a pixel */

/* ---- scene ------------------------------------------------------------- */

struct srt_scene;

SRT_API struct srt_scene *srt_scene_create(struct srt_error *err);
SRT_API void srt_scene_destroy(struct srt_scene *scene);

/* The thesis's comparison scene (figure 5.1): a square board, 9 spheres
 * in a 3x3 grid, red, green, blue and white lights above them. */
SRT_API struct srt_scene *srt_scene_create_default(struct srt_error *err);

/* JSON scene files (docs/scene-format.md). name labels messages;
 * base_dir resolves relative mesh paths (NULL: current directory). */
SRT_API struct srt_scene *srt_scene_load_json(const char *text, size_t len,
				      const char *name, const char *base_dir,
				      struct srt_error *err);
SRT_API struct srt_scene *srt_scene_load_file(const char *path, struct srt_error *err);

/* Each add returns the new item's index (materials) or object id, or -1. */
SRT_API int srt_scene_add_material(struct srt_scene *scene, const struct srt_material *m,
			   struct srt_error *err);
SRT_API int srt_scene_add_sphere(struct srt_scene *scene, struct srt_vec3 center,
			 double radius, int material,
			 const struct srt_pivot *pivot, struct srt_error *err);
/* A finite board: a width x depth rectangle in the local x-z plane,
 * centred on the local origin, normal +y. */
SRT_API int srt_scene_add_board(struct srt_scene *scene, double width, double depth,
			int material, const struct srt_pivot *pivot,
			struct srt_error *err);
/* Load a triangle mesh (OBJ, PLY, ... through assimp). material < 0: use the
 * file's own materials where it has them, else the default material. */
SRT_API int srt_scene_add_mesh_file(struct srt_scene *scene, const char *path,
			    int material, const struct srt_pivot *pivot,
			    struct srt_error *err);
/* The triangles the scene's mesh files had that were dropped at load,
 * since no ray can see them: of zero area, and repeats of another (same
 * corners, same order). Either pointer may be NULL; returns the sum. */
SRT_API size_t srt_scene_dropped_triangles(const struct srt_scene *scene,
					   size_t *zero_area, size_t *duplicates);
SRT_API int srt_scene_add_light(struct srt_scene *scene, const struct srt_light *light,
			struct srt_error *err);

SRT_API size_t srt_scene_object_count(const struct srt_scene *scene);
SRT_API size_t srt_scene_light_count(const struct srt_scene *scene);

/* A texture for materials (srt_material.texture) and the environment: its
 * id, counting from 1, or -1. An image is decoded here, in a child process
 * that cannot take the program down with it; errors name the file. */
SRT_API int srt_scene_add_texture(struct srt_scene *scene, const struct srt_texture *tex,
				  struct srt_error *err);
SRT_API size_t srt_scene_texture_count(const struct srt_scene *scene);

/* What the scene's loading let pass with a visible stand-in (a fallback
 * texture whose file could not be read): count, and message i. */
SRT_API size_t srt_scene_warning_count(const struct srt_scene *scene);
SRT_API const char *srt_scene_warning(const struct srt_scene *scene, size_t i);

/* The world around the scene, seen by every ray that leaves it (primary,
 * reflected, refracted): an equirectangular (latitude-longitude) texture.
 * Unrotated, the image's centre is seen looking along world -z with +y
 * up, its columns running east (+x) across it and its top row at the
 * zenith: an equirectangular camera looking along -z, up +y, at 360 x 180
 * degrees sees the image itself. */
struct srt_environment {
	int texture;                /* a texture id; 0: none, the background colour */
	struct srt_vec3 rotate_deg; /* its rotation in the world (as a pivot's) */
	double intensity;           /* multiplies its colour, >= 0 */
};
SRT_API bool srt_scene_set_environment(struct srt_scene *scene,
				       const struct srt_environment *env,
				       struct srt_error *err);
SRT_API struct srt_environment srt_scene_environment(const struct srt_scene *scene);

/* A calibration target: a board printed with a checkerboard of rows x
 * cols squares of side square (scene units), dark at the corner of
 * local (-x, -z), in a light margin margin wide. Its inner corners, where
 * four squares meet, are known exactly: (rows - 1) x (cols - 1) of them. */
/* At most 1000 squares a side: a million inner corners, whose corner
 * file (the program's --corners) is some 150 MB. */
#define SRT_TARGET_MAX_SQUARES 1000
struct srt_target {
	int rows, cols; /* 2 to SRT_TARGET_MAX_SQUARES */
	double square, margin;
	struct srt_color dark, light;
	int material; /* Phong weights to print on (colour and texture replaced); -1: matte */
};
/* The board's object id, or -1. */
SRT_API int srt_scene_add_target(struct srt_scene *scene, const struct srt_target *target,
				 const struct srt_pivot *pivot, struct srt_error *err);
/* The world positions of a target's inner corners, row by row from the
 * corner at local (-x, -z), cols - 1 a row, into corners (room for max);
 * returns how many there are (0: object is no target). */
SRT_API size_t srt_scene_target_corners(const struct srt_scene *scene, int object,
					struct srt_vec3 *corners, size_t max);
/* The target object was made from, into *target (may be NULL); false
 * when object is no target. */
SRT_API bool srt_scene_target(const struct srt_scene *scene, int object,
			      struct srt_target *target);

/* The scene's own camera and settings (from its file, or defaults): the
 * single image's camera. A scene file with a "rig" and no "camera" has
 * rig camera 0 at the rig's body pose (srt_scene_rig_camera_at), and,
 * when that camera gives its size and "render" does not, its width and
 * height. */
SRT_API struct srt_camera_desc srt_scene_camera(const struct srt_scene *scene);
SRT_API void srt_scene_set_camera(struct srt_scene *scene, const struct srt_camera_desc *cam);
SRT_API struct srt_render_settings srt_scene_settings(const struct srt_scene *scene);
SRT_API void srt_scene_set_settings(struct srt_scene *scene,
			    const struct srt_render_settings *settings);

/* ---- rigs --------------------------------------------------------------- */

/* A scene holds a rig of named cameras, each any model, each placed in
 * the rig's body frame. A scene file's single "camera" is a one-camera
 * rig named "cam0" whose camera frame is the body frame, the body placed
 * where the camera is; a "rig" holds several (docs/datasets.md). */
#define SRT_RIG_MAX_CAMERAS 16
#define SRT_RIG_NAME_MAX 64

struct srt_rig_camera {
	char name[SRT_RIG_NAME_MAX]; /* [A-Za-z0-9_-]+, unique in the rig */
	/* The model and its parameters; the pose fields (position, look_at,
	 * up, anchor) are ignored: body_from_camera places it. */
	struct srt_camera_desc desc;
	struct srt_pose body_from_camera; /* at the centre of projection */
	int width, height;                /* pixels; 0: the scene's settings */
};

SRT_API int srt_scene_rig_count(const struct srt_scene *scene);
/* Whether the scene has a rig of its own (a "rig", or srt_scene_set_rig),
 * not the one-camera rig of its camera. */
SRT_API bool srt_scene_has_rig(const struct srt_scene *scene);
/* The index-th rig camera, 0 .. count - 1 (of a scene without a rig, the
 * one-camera rig of its camera). false out of range. */
SRT_API bool srt_scene_rig_camera(const struct srt_scene *scene, int index,
				  struct srt_rig_camera *out);
/* Where the body is without a trajectory: world_from_body. Without a rig,
 * the scene camera's srt_camera_pose at the settings' size (the thesis's
 * pinhole: its pinhole, not its position); of a camera that cannot be
 * made, its position unrotated. */
SRT_API struct srt_pose srt_scene_rig_body(const struct srt_scene *scene);
/* Replaces the scene's rig: n cameras (1 .. SRT_RIG_MAX_CAMERAS, names
 * checked for form and repeats, each camera as srt_camera_create checks
 * it, quaternions of norm 1 to 1e-6), the body at world_from_body. n 0
 * removes the rig: the scene's camera is its rig again. Errors name the
 * field ("name", "body_from_camera", "world_from_body", a model's). */
SRT_API bool srt_scene_set_rig(struct srt_scene *scene, const struct srt_rig_camera *cameras,
			       int n, struct srt_pose world_from_body, struct srt_error *err);
/* The description of rig camera index at body pose world_from_body,
 * ready for srt_camera_create (with the camera's width and height). */
SRT_API bool srt_scene_rig_camera_at(const struct srt_scene *scene, int index,
				     struct srt_pose world_from_body,
				     struct srt_camera_desc *desc, int *width, int *height,
				     struct srt_error *err);

/* ---- trajectories ------------------------------------------------------ */

/* A sequence of timed body poses, world_from_body. */
struct srt_trajectory;

/* Reads a trajectory file: TUM ("timestamp tx ty tz qx qy qz qw", one
 * pose a line, '#' comments, blank lines) or EuRoC's ground-truth CSV
 * ("#timestamp [ns], p_RS_R_x [m], ..., q_RS_w [], q_RS_x [], ...": w
 * first), told apart by its content. A malformed line is refused with
 * the file and line. A quaternion whose norm is off 1 by more than 1e-6
 * is refused, or with SRT_TRAJECTORY_NORMALISE normalised and counted
 * (srt_trajectory_normalised). Timestamps must increase. */
#define SRT_TRAJECTORY_NORMALISE 1u
SRT_API struct srt_trajectory *srt_trajectory_load(const char *path, unsigned flags,
						   struct srt_error *err);
/* n body poses on a circle of radius about center in the plane normal to
 * up, at height above it, each looking at center (the body frame is a
 * camera frame: z forward, y down = -up), one every 1/fps seconds. */
SRT_API struct srt_trajectory *srt_trajectory_orbit(struct srt_vec3 center, double radius,
						    double height, struct srt_vec3 up, int n,
						    double fps, struct srt_error *err);
/* n poses from a to b evenly (n >= 2: a and b included), looking along
 * b - a, up as above. */
SRT_API struct srt_trajectory *srt_trajectory_line(struct srt_vec3 a, struct srt_vec3 b,
						   struct srt_vec3 up, int n, double fps,
						   struct srt_error *err);
SRT_API void srt_trajectory_destroy(struct srt_trajectory *traj);
SRT_API size_t srt_trajectory_count(const struct srt_trajectory *traj);
/* Pose i: its time in seconds, its timestamp as the file wrote it (EuRoC:
 * integer nanoseconds; generated: seconds with 9 decimals), and
 * world_from_body. false out of range. */
SRT_API bool srt_trajectory_pose(const struct srt_trajectory *traj, size_t i, double *seconds,
				 const char **stamp, struct srt_pose *world_from_body);
/* How many quaternions SRT_TRAJECTORY_NORMALISE normalised, and the line
 * of the first (0: none). */
SRT_API size_t srt_trajectory_normalised(const struct srt_trajectory *traj, int *first_line);

/* Freeze the scene: apply pivots, compute bounds, validate, build the
 * BVH (which can fail for memory). Adding to a committed scene un-commits
 * it. */
SRT_API bool srt_scene_commit(struct srt_scene *scene, struct srt_error *err);

/* ---- images and rendering ---------------------------------------------- */

struct srt_image;

SRT_API struct srt_image *srt_image_create(int width, int height, struct srt_error *err);
SRT_API void srt_image_destroy(struct srt_image *img);
SRT_API int srt_image_width(const struct srt_image *img);
SRT_API int srt_image_height(const struct srt_image *img);
/* Linear RGB of pixel (x, y), y = 0 the top row. x and y must lie in
 * 0..width-1 and 0..height-1 (not checked: these are per-pixel calls). */
SRT_API struct srt_color srt_image_pixel(const struct srt_image *img, int x, int y);
SRT_API void srt_image_set_pixel(struct srt_image *img, int x, int y, struct srt_color c);
/* 1 where the camera produced a ray, 0 where it produced none. */
SRT_API uint8_t srt_image_mask(const struct srt_image *img, int x, int y);

/* Ground truth of one pixel's centre ray, for the AOVs the render kept
 * (the others read NaN / -1). */
struct srt_ground_truth {
	double distance, depth;
	struct srt_vec3 normal, position;
	int object_id;
};
SRT_API struct srt_ground_truth srt_image_ground_truth(const struct srt_image *img,
						       int x, int y);
SRT_API unsigned srt_image_aovs(const struct srt_image *img);

/* What an output file holds. */
enum srt_output_kind {
	SRT_OUTPUT_COLOR = 0, /* the image; PNG stores sRGB-encoded 8-bit values */
	SRT_OUTPUT_MASK,      /* the validity mask, 8-bit grey: 255 ray, 0 none */
	/* Ground truth (needs the matching SRT_AOV_ in the render). PFM holds
	 * the values as 32-bit floats; pixels with no ray hold NaN, rays that
	 * hit nothing +inf (distance, depth, position), 0 (normal) or -1
	 * (object id).
	 * PNG holds a preview for people. */
	SRT_OUTPUT_DISTANCE,
	SRT_OUTPUT_DEPTH,
	SRT_OUTPUT_NORMAL,
	SRT_OUTPUT_OBJECT_ID,
	SRT_OUTPUT_POSITION,
	/* The camera's file, as JSON (.json), as srt_camera_write_json
	 * writes it: with srt_write_outputs, written with the image's, all
	 * or nothing. */
	SRT_OUTPUT_CAMERA,
	/* Depth in the TUM RGB-D convention: a 16-bit grey PNG holding depth
	 * x depth_scale (default 5000 a scene unit, TUM's 5000 per metre),
	 * rounded, 0 where there is no ray, no hit, or the value is negative
	 * (behind the camera) or passes 65535. Needs SRT_AOV_DEPTH. */
	SRT_OUTPUT_DEPTH16
};

/* A whole plane of img as doubles, row-major from the top row,
 * srt_image_channels(kind) a pixel: COLOR linear RGB (3), MASK 1 or 0,
 * DISTANCE and DEPTH (1), NORMAL (3), OBJECT_ID (1), POSITION (3), with
 * the values the PFM outputs hold (NaN where there is no ray, +inf, 0 or
 * -1 where the ray hits nothing). n is dst's length in doubles, at least
 * width x height x channels. Refused (SRT_ERR_INVALID) for a kind that is not
 * a plane (SRT_OUTPUT_CAMERA, SRT_OUTPUT_DEPTH16), a plane the render did
 * not keep, or a short dst. */
SRT_API int srt_image_channels(enum srt_output_kind kind);
SRT_API bool srt_image_copy(const struct srt_image *img, enum srt_output_kind kind,
			    double *dst, size_t n, struct srt_error *err);
/* The 8-bit picture of a plane for people, 3 bytes (RGB) a pixel,
 * row-major from the top row: COLOR sRGB-encoded as the PNG output,
 * the others as their PNG previews (docs/rendering.md, "Ground truth").
 * n is dst's length in bytes, at least width x height x 3. */
SRT_API bool srt_image_picture(const struct srt_image *img, enum srt_output_kind kind,
			       uint8_t *dst, size_t n, struct srt_error *err);
/* The same picture of the rectangle [x, x + w) x [y, y + h) alone (dst
 * w x h x 3 bytes, n at least that), reading no pixel outside it, so a
 * progress callback may draw the tile just finished. COLOR, MASK, NORMAL
 * and OBJECT_ID give the bytes srt_image_picture gives there; DISTANCE,
 * DEPTH and POSITION, which it scales over the image's range, are scaled
 * over the rectangle's. Refused as srt_image_picture, and for a
 * rectangle that is empty or not inside the image. */
SRT_API bool srt_image_picture_rect(const struct srt_image *img, enum srt_output_kind kind,
				    int x, int y, int w, int h, uint8_t *dst, size_t n,
				    struct srt_error *err);

/* A rectangle of pixels: x0 <= x < x1, y0 <= y < y1. */
struct srt_rect {
	int x0, y0, x1, y1;
};
/* The render's tiles: 64 x 64 pixels (smaller at the right and bottom
 * edges), numbered row by row from the top left. */
SRT_API int srt_render_tile_count(int width, int height);
SRT_API struct srt_rect srt_render_tile(int width, int height, int tile);
/* Every plane of img inside r, as bytes to carry to another image of the
 * same size (between processes: the MPI driver sends them): a small
 * header (the rectangle, the planes) and each plane's pixels as stored.
 * srt_image_pack_size gives the bytes, 0 for a rectangle that is empty or
 * not inside the image. srt_image_unpack writes them into img at the same
 * place. img must be of the same size and hold no ground truth yet (its
 * planes are then made, as "no ray") or the same planes; refused
 * otherwise, and when the bytes are not a packed rectangle of this size.
 * Packed and unpacked on one machine, or machines of one byte order. */
SRT_API size_t srt_image_pack_size(const struct srt_image *img, struct srt_rect r);
SRT_API bool srt_image_pack(const struct srt_image *img, struct srt_rect r, void *buf,
			    size_t n, struct srt_error *err);
SRT_API bool srt_image_unpack(struct srt_image *img, const void *buf, size_t n,
			      struct srt_error *err);

/* srt_output.flags */
#define SRT_OUTPUT_HALF 1u /* OpenEXR: 16-bit half floats, not 32-bit floats */

/* The format follows the path's extension: .png, .pfm, .exr (OpenEXR),
 * .json for the camera; SRT_OUTPUT_DEPTH16 is a .png alone. An .exr of
 * SRT_OUTPUT_COLOR is the whole frame in one file: channels R, G, B
 * (linear), mask (1 ray, 0 none), and each ground truth the render kept:
 * Z (depth), distance, N.x N.y N.z, P.x P.y P.z, id; the camera in its
 * header when the set has one (worldToCamera, sewerrt/model,
 * sewerrt/camera, sewerrt/fx fy cx cy; docs/exr.md). An .exr of one
 * ground truth (or the mask) holds its channels alone. Values as the PFM
 * holds them. 32-bit floats; SRT_OUTPUT_HALF makes R G B, mask and N.*
 * half, while Z, distance, P.* and id stay 32-bit (half would step
 * positions by 1/1024 of their size and lose ids past 2048). SRT_OUTPUT_HALF
 * on another format, and depth_scale on another kind or < 0, are refused. */
struct srt_output {
	enum srt_output_kind kind;
	const char *path;
	unsigned flags;     /* SRT_OUTPUT_* */
	double depth_scale; /* SRT_OUTPUT_DEPTH16; 0: 5000 */
};

/* Writes n outputs of img. Each goes to a temporary file beside its path;
 * only when all are written are they renamed into place, so a failed write
 * leaves no partial file and replaces no existing one. (A rename that
 * fails after an earlier one succeeded, which takes a change to the
 * folders during the call, leaves the earlier outputs in place.) Two
 * outputs may not name the same file. As cp does, a symbolic link is
 * written through: the temporary goes beside its final target, which is
 * replaced, and the link stays. A file without write permission (by its
 * mode bits, so for root too) is refused unless SRT_WRITE_FORCE is
 * given (srt_write_outputs_flags); the replacement keeps the permission bits of the file it replaces.
 * Devices, FIFOs and sockets are refused: an image goes to a regular
 * file. Temporaries NAME.tmp-PID-N left beside an output by a process
 * that no longer runs (killed mid-write) are removed. */
SRT_API bool srt_image_write_outputs(const struct srt_image *img,
				     const struct srt_output *outputs, size_t n,
				     struct srt_error *err);
/* The same for a set that may hold the camera's file too
 * (SRT_OUTPUT_CAMERA): cam writes it. img may be NULL when every output is
 * the camera's, cam when none is. */
SRT_API bool srt_write_outputs(const struct srt_image *img, const struct srt_camera *cam,
			       const struct srt_output *outputs, size_t n,
			       struct srt_error *err);
/* Flags of srt_write_outputs_flags and srt_image_check_outputs_flags. */
#define SRT_WRITE_FORCE 1u /* replace read-only files too */
/* Leave the scan for stale temporaries out: for a caller writing many
 * files into one folder, which removes them once (srt_dataset_write). */
#define SRT_WRITE_KEEP_STALE 2u
SRT_API bool srt_write_outputs_flags(const struct srt_image *img, const struct srt_camera *cam,
				     const struct srt_output *outputs, size_t n, unsigned flags,
				     struct srt_error *err);
/* One output: the image, or its mask. */
SRT_API bool srt_image_write(const struct srt_image *img, const char *path,
			     struct srt_error *err);
SRT_API bool srt_image_write_mask(const struct srt_image *img, const char *path,
				  struct srt_error *err);

/* Can these outputs of a width x height image be written? Checks names,
 * formats, size limits and the rules of srt_write_outputs, and whether a
 * file can be created beside each, so a long render does not end in
 * "cannot write". The probe leaves no name behind at any moment (an
 * unnamed O_TMPFILE file where the system has them, else access()), so no
 * signal can leave a probe file. Removes stale temporaries as
 * srt_write_outputs does. */
SRT_API bool srt_image_check_outputs(const struct srt_output *outputs, size_t n,
				     int width, int height, struct srt_error *err);
SRT_API bool srt_image_check_outputs_flags(const struct srt_output *outputs, size_t n,
					   int width, int height, unsigned flags,
					   struct srt_error *err);

/* ---- calibration and pose exports -------------------------------------- */

/* The files vision tools read a camera rig and its poses from. Each
 * writes only models its format expresses exactly; any other is refused,
 * naming the model and the format. docs/datasets.md gives each file. */
enum srt_export_format {
	SRT_EXPORT_OPENCV = 0, /* OpenCV FileStorage YAML: camera_matrix, distortion_coefficients */
	SRT_EXPORT_KALIBR,     /* Kalibr's camchain YAML */
	SRT_EXPORT_BASALT,     /* basalt's calibration JSON */
	SRT_EXPORT_COLMAP,     /* COLMAP's text model: cameras, images, points3D */
	SRT_EXPORT_NERFSTUDIO, /* nerfstudio's transforms.json */
	SRT_EXPORT_TUM         /* each camera's trajectory, TUM format */
};
#define SRT_EXPORT_COUNT 6

/* "opencv", "kalibr", ...; NULL out of range. */
SRT_API const char *srt_export_name(enum srt_export_format format);
SRT_API bool srt_export_find(const char *name, enum srt_export_format *format);

/* One camera of the rig: its intrinsics are cam's (its own pose is not
 * read), its place in the body frame body_from_camera. name, 1 to
 * SRT_RIG_NAME_MAX - 1 of [A-Za-z0-9_-] and unique in the rig, names its
 * files (poses/NAME.txt). */
struct srt_export_camera {
	const char *name;
	const struct srt_camera *cam;
	struct srt_pose body_from_camera;
};
/* One time step: the body's pose, and each camera's image path relative
 * to the dataset's folder (images[c] for camera c; NULL entries where a
 * format needs no images). */
struct srt_export_frame {
	const char *stamp; /* as the trajectory wrote it */
	double seconds;
	struct srt_pose world_from_body;
	const char *const *images;
};

/* Can format express every camera exactly? false (err names the camera,
 * its model and the format) when not. TUM holds poses only: it takes
 * every camera. */
SRT_API bool srt_export_check(enum srt_export_format format,
			      const struct srt_export_camera *cameras, size_t ncameras,
			      struct srt_error *err);
/* Writes format's files under dir, the dataset's root folder (which must
 * exist), all or nothing, each at its fixed place under dir (the folders
 * made as needed):
 *   opencv      calibration/opencv/NAME.yaml, one a camera
 *   kalibr      calibration/kalibr/camchain.yaml
 *   basalt      calibration/basalt/calibration.json
 *   colmap      colmap/sparse/0/cameras.txt, images.txt, points3D.txt
 *   nerfstudio  transforms.json
 *   tum         poses/NAME.txt, one a camera
 * The frames' image paths (COLMAP's NAMEs, nerfstudio's file_path) are
 * relative to dir; COLMAP and nerfstudio need each camera's image at each
 * frame. The calibration formats ignore the frames. docs/datasets.md
 * gives each file. */
SRT_API bool srt_export_write(enum srt_export_format format, const char *dir,
			      const struct srt_export_camera *cameras, size_t ncameras,
			      const struct srt_export_frame *frames, size_t nframes,
			      struct srt_error *err);

struct srt_render_stats {
	uint64_t primary_rays;
	uint64_t secondary_rays; /* reflected + refracted */
	uint64_t shadow_rays;
	uint64_t pixels_traced;  /* pixels with a ray whose colour was traced, not
				    interpolated (adaptive subsampling) */
	uint64_t pixels_with_ray; /* pixels whose centre the camera gives a ray */
	double seconds;          /* wall time of srt_render */
};

/* An upper bound on a render's work, from the settings and the scene's
 * materials and lights alone: nothing is traced, the scene need not be
 * committed, and it takes microseconds. Doubles, as exponential ray trees
 * reach 10^19 and more. docs/rendering.md ("Bounded work") derives it. */
struct srt_work_estimate {
	double primary_rays;     /* pixels x samples (+ a ground-truth ray a pixel) */
	double rays_per_primary; /* bound on the rays of one ray tree, shadow rays apart */
	int depth;               /* deepest level a branch can reach (primary: 0) */
	double branching;        /* most children of one hit (0, 1 or 2) */
	double ray_tests;        /* primary_rays x rays_per_primary x (1 + shadow
				    rays a hit: 1 a point light, samples an area one) */
};
SRT_API bool srt_render_estimate(const struct srt_scene *scene,
				 const struct srt_render_settings *settings,
				 struct srt_work_estimate *estimate, struct srt_error *err);
/* The bound beyond which the program refuses a render unless asked
 * (--allow-long): ray tests (docs/rendering.md gives the reasoning). */
#define SRT_WORK_LIMIT 1e12

/* Render a committed scene through cam (made by srt_camera_create for
 * the settings' width x height) with settings. */
SRT_API struct srt_image *srt_render(const struct srt_scene *scene,
				     const struct srt_camera *cam,
				     const struct srt_render_settings *settings,
				     struct srt_render_stats *stats, struct srt_error *err);

/* ---- datasets ---------------------------------------------------------- */

/* A dataset: every frame of a trajectory through every camera of the
 * scene's rig, written into one folder with the calibration and poses the
 * vision tools read. docs/datasets.md gives the layout:
 *   dataset.json                       what the folder holds (written first)
 *   CAMERA/color/INDEX_STAMP.png       colour, 8-bit sRGB
 *   CAMERA/exr/INDEX_STAMP.exr         colour and ground truth, OpenEXR
 *   CAMERA/depth/INDEX_STAMP.png       TUM 16-bit depth
 *   CAMERA/mask/INDEX_STAMP.png        where the camera gives a ray
 *   and the exports (srt_export_write) at their places.
 * INDEX is the frame's, from 000000; STAMP the trajectory's timestamp. */

/* The most frames, and frames x cameras, a dataset holds: dataset.json
 * lists every frame, and is read back whole by a resume. */
#define SRT_DATASET_MAX_FRAMES 100000
#define SRT_DATASET_MAX_IMAGES 1000000

/* What each image of a dataset writes (srt_dataset_settings.files). */
enum srt_dataset_file {
	SRT_DATASET_PNG = 1,
	SRT_DATASET_EXR = 2,
	SRT_DATASET_DEPTH16 = 4,
	SRT_DATASET_MASK = 8
};
#define SRT_DATASET_FILES_DEFAULT (SRT_DATASET_PNG | SRT_DATASET_EXR | SRT_DATASET_DEPTH16)

/* srt_dataset_settings.exports: 1u << SRT_EXPORT_*; or this, for every
 * format that expresses every camera of the rig (the others are left out
 * and dataset.json says why). */
#define SRT_DATASET_EXPORTS_AUTO (1u << 31)

/* srt_dataset_settings.flags */
#define SRT_DATASET_OVERWRITE 1u /* replace the dataset the folder holds */
#define SRT_DATASET_RESUME 2u    /* go on with it: render the images missing */
#define SRT_DATASET_HALF 4u      /* OpenEXR colour and normals as half floats */
/* Images alone: the folder must hold this dataset already (its
 * dataset.json, as a resume needs); neither dataset.json nor the exports
 * are written, and an image the folder holds complete is kept, as on a
 * resume. For the workers of a run spread over processes, while one
 * process writes the rest. */
#define SRT_DATASET_IMAGES_ONLY 8u

struct srt_dataset_progress {
	size_t images_done, images; /* images (frames x cameras) finished, of all */
	size_t images_kept;         /* of those, found complete by a resume */
	double image_share;         /* how far the image being rendered is, 0..1 */
	uint64_t rays;              /* rays traced in this run */
	double seconds;             /* since the run started */
};

struct srt_dataset_settings {
	const char *dir;     /* the dataset's folder; made if missing */
	unsigned files;      /* SRT_DATASET_* for each image; 0: SRT_DATASET_FILES_DEFAULT */
	unsigned exports;    /* see SRT_DATASET_EXPORTS_AUTO; 0: none */
	unsigned flags;      /* SRT_DATASET_OVERWRITE, _RESUME, _HALF */
	double depth_scale;  /* TUM depth units a scene unit; 0: 5000 */
	/* Recorded in dataset.json, so a resume can tell the same dataset
	 * from another: what the caller made it from (the program writes
	 * the scene's and the trajectory's paths and checksums). */
	const char *source;
	/* Called after each 64 x 64 tile and each image (serialised, as the
	 * render's); false stops the run, which then fails (SRT_ERR_STATE,
	 * "cancelled") leaving the images finished so far, each complete. */
	bool (*progress)(void *ctx, const struct srt_dataset_progress *progress);
	void *progress_ctx;
	/* Which images this call renders, to spread a dataset over processes
	 * (docs/distributed.md): NULL renders them all, in order. Otherwise
	 * it is called for the next image (from the calling thread) and the
	 * image it returns is rendered, frame = image / cameras, camera =
	 * image % cameras, until it returns -1 (or any value outside 0 ..
	 * frames x cameras - 1), each once, as next_tile's. An image the
	 * folder already holds complete is kept under SRT_DATASET_RESUME (and
	 * SRT_DATASET_IMAGES_ONLY), as always. */
	long (*next_image)(void *ctx);
	void *image_ctx;
};

struct srt_dataset_stats {
	size_t frames, cameras, images;
	size_t images_rendered, images_kept;
	unsigned exports;       /* the formats written, 1u << SRT_EXPORT_* */
	uint64_t rays;
	double seconds;         /* the whole run */
	double render_seconds;  /* inside srt_render */
	double write_seconds;   /* encoding and writing the images */
};

/* Renders the dataset of a committed scene along traj (NULL: one frame,
 * the body where srt_scene_rig_body puts it) with settings st (each rig
 * camera's width and height where it gives them). Refused before anything
 * is written: an export format that cannot express a camera, a folder
 * holding another dataset without SRT_DATASET_OVERWRITE, a non-empty
 * folder holding none without it, a resume of a folder with no dataset or
 * a different one (its dataset.json differs). Each image's files are
 * written together, all or nothing; a resumed run writes the same bytes
 * an uninterrupted one would. */
SRT_API bool srt_dataset_write(const struct srt_scene *scene, const struct srt_trajectory *traj,
			       const struct srt_render_settings *st,
			       const struct srt_dataset_settings *ds,
			       struct srt_dataset_stats *stats, struct srt_error *err);

#ifdef __cplusplus
}
#endif

#endif /* SEWERRT_H */
