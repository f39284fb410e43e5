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
 * Threads: srt_render uses its own worker threads. Several renders of one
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

struct srt_error {
	enum srt_status code;
	char message[1024]; /* "file:line: field: what is wrong" where known */
};

SRT_API const char *srt_status_name(enum srt_status code);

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
};

SRT_API struct srt_material srt_material_default(void);

enum srt_falloff {
	SRT_FALLOFF_NONE = 0,
	SRT_FALLOFF_INVERSE_SQUARE /* I = intensity / r^2 (thesis eq. 2, 4*pi folded in) */
};

struct srt_light {
	struct srt_vec3 position;
	struct srt_color color;
	double intensity;
	enum srt_falloff falloff;
};

enum srt_camera_kind {
	SRT_CAMERA_PLAIN = 0,
	SRT_CAMERA_PINHOLE,
	SRT_CAMERA_FISHEYE180,
	SRT_CAMERA_FISHEYE360
};

/* Camera description. position is P_k, the centre of the projection
 * rectangle; look_at fixes the view direction s_k; up need only be
 * non-parallel to s_k. real_height <= 0 means "real_width * height / width"
 * (square pixels). For the pinhole, fov_deg > 0 sets pinhole_distance from
 * tan(fov/2) = (real_width/2) / pinhole_distance (thesis 4.2.2). */
struct srt_camera_desc {
	enum srt_camera_kind kind;
	struct srt_vec3 position;
	struct srt_vec3 look_at;
	struct srt_vec3 up;
	double real_width;
	double real_height;
	double pinhole_distance;
	double fov_deg;
};

/* Points cam along dir (the view direction s_k) from its position:
 * look_at = position + dir / max|component|. false for a zero or
 * non-finite dir, cam unchanged. */
SRT_API bool srt_camera_set_direction(struct srt_camera_desc *cam, struct srt_vec3 dir);

struct srt_render_settings {
	int width, height;        /* pixels */
	int max_depth;            /* recursion limit; 0 = primary rays only */
	struct srt_color background;
	struct srt_color ambient; /* I_A of eq. 18 */
	bool bounding_spheres;    /* test each object's bounding sphere first */
	int threads;              /* worker threads; 0 = one per online core */
	/* A secondary ray whose weight in the pixel (the product of the
	 * reflection and transparency weights above it) is below this is not
	 * traced; 0 traces every ray to max_depth. 0..1, default 1/512. */
	double min_weight;
};

#define SRT_MAX_IMAGE_SIDE 65536
/* Largest coordinate, size or scale a scene may hold: squares (in dot
 * products) stay finite in double precision. */
#define SRT_MAX_COORD 1e150
#define SRT_MAX_DEPTH 64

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
SRT_API int srt_scene_add_light(struct srt_scene *scene, const struct srt_light *light,
			struct srt_error *err);

SRT_API size_t srt_scene_object_count(const struct srt_scene *scene);
SRT_API size_t srt_scene_light_count(const struct srt_scene *scene);

/* The scene's own camera and settings (from its file, or defaults). */
SRT_API struct srt_camera_desc srt_scene_camera(const struct srt_scene *scene);
SRT_API void srt_scene_set_camera(struct srt_scene *scene, const struct srt_camera_desc *cam);
SRT_API struct srt_render_settings srt_scene_settings(const struct srt_scene *scene);
SRT_API void srt_scene_set_settings(struct srt_scene *scene,
			    const struct srt_render_settings *settings);

/* Freeze the scene: apply pivots, compute bounds, validate. Adding to a
 * committed scene un-commits it. */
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

/* What an output file holds. */
enum srt_output_kind {
	SRT_OUTPUT_COLOR = 0, /* the image; PNG stores sRGB-encoded 8-bit values */
	SRT_OUTPUT_MASK       /* the validity mask, 8-bit grey: 255 ray, 0 none */
};

struct srt_output {
	enum srt_output_kind kind;
	const char *path; /* the format follows the extension (.png) */
};

/* Writes n outputs of img. Each goes to a temporary file beside its path;
 * only when all are written are they renamed into place, so a failed write
 * leaves no partial file and replaces no existing one. (A rename that
 * fails after an earlier one succeeded, which takes a change to the
 * folders during the call, leaves the earlier outputs in place.) Two
 * outputs may not name the same file. */
SRT_API bool srt_image_write_outputs(const struct srt_image *img,
				     const struct srt_output *outputs, size_t n,
				     struct srt_error *err);
/* One output: the image, or its mask. */
SRT_API bool srt_image_write(const struct srt_image *img, const char *path,
			     struct srt_error *err);
SRT_API bool srt_image_write_mask(const struct srt_image *img, const char *path,
				  struct srt_error *err);

/* Can these outputs of a width x height image be written? Checks names,
 * formats and size limits, and creates (and removes) a file beside each,
 * so a long render does not end in "cannot write". */
SRT_API bool srt_image_check_outputs(const struct srt_output *outputs, size_t n,
				     int width, int height, struct srt_error *err);

struct srt_render_stats {
	uint64_t primary_rays;
	uint64_t secondary_rays; /* reflected + refracted */
	uint64_t shadow_rays;
	double seconds;          /* wall time of srt_render */
};

/* Render a committed scene through cam with settings. */
SRT_API struct srt_image *srt_render(const struct srt_scene *scene,
			     const struct srt_camera_desc *cam,
			     const struct srt_render_settings *settings,
			     struct srt_render_stats *stats, struct srt_error *err);

#ifdef __cplusplus
}
#endif

#endif /* SEWERRT_H */
