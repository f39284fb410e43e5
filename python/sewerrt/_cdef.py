"""The declarations of include/sewerrt/sewerrt.h that the package uses, for
cffi's ABI mode (``ffi.cdef``), written once here.

Written by hand rather than generated from the header: the header's
preprocessor work (the camera models' X-macro list, the SRT_API visibility
attribute, the system headers it includes) is what cffi's parser does not
read, and a generated file would be one more build product to install
beside the package. What makes a hand-written copy safe is
tests/python/test_cdef.py: it compiles a C program against the real
header that prints the size and every field offset of each struct below,
the value of each enumerator and ``#define`` below, and compiles the
FUNCTIONS below after the header, where C refuses any prototype that
differs from the header's; each is compared with what cffi makes of this
text. A layout that drifts from the header fails that test, not a render.

Only the first camera model is named in ``enum srt_camera_kind``: the
package reads the models from the registry (srt_camera_model_name over
kinds 0, 1, ... until NULL), so a new model needs no change here.
"""

TYPES = r"""
/* ---- errors ---- */
enum srt_status {
	SRT_OK = 0,
	SRT_ERR_IO,
	SRT_ERR_PARSE,
	SRT_ERR_INVALID,
	SRT_ERR_NOMEM,
	SRT_ERR_STATE
};

struct srt_error {
	enum srt_status code;
	char message[1024];
	char file[256];
	int line, column;
	char path[128];
	char field[64];
	int detail;
};

/* ---- plain values ---- */
struct srt_vec3 { double x, y, z; };
struct srt_color { double r, g, b; };

/* ---- cameras ---- */
enum srt_camera_kind { SRT_CAMERA_PLAIN = 0 };

enum srt_fisheye_law {
	SRT_FISHEYE_ORTHOGRAPHIC = 0,
	SRT_FISHEYE_EQUIDISTANT,
	SRT_FISHEYE_EQUISOLID,
	SRT_FISHEYE_STEREOGRAPHIC
};

enum srt_image_circle {
	SRT_CIRCLE_INSCRIBED = 0,
	SRT_CIRCLE_FILL_WIDTH,
	SRT_CIRCLE_DIAGONAL
};

#define SRT_CAMERA_MAX_PARAMS 48

enum srt_camera_anchor {
	SRT_ANCHOR_RECTANGLE = 0,
	SRT_ANCHOR_CENTER
};

struct srt_camera_desc {
	enum srt_camera_kind kind;
	struct srt_vec3 position;
	struct srt_vec3 look_at;
	struct srt_vec3 up;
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
	double params[48];
};

struct srt_camera;

/* ---- poses ---- */
struct srt_pose {
	struct srt_vec3 t;
	double q[4];
};

/* ---- the camera-model registry ---- */
enum srt_param_type {
	SRT_PARAM_NUMBER = 0,
	SRT_PARAM_CHOICE,
	SRT_PARAM_LIST
};

struct srt_camera_param {
	const char *key;
	const char *group;
	enum srt_param_type type;
	size_t offset;
	double min, max;
	bool min_open, max_open;
	double def;
	const char *def_doc;
	bool zero_default;
	const char *const *choices;
	int nchoices;
	const char *const *choice_aliases;
	int max_count;
	bool optional;
	const char *doc;
};

/* ---- rendering ---- */
enum srt_filter { SRT_FILTER_BOX = 0, SRT_FILTER_TENT };
enum srt_accel { SRT_ACCEL_BVH = 0, SRT_ACCEL_LINEAR };

enum srt_aov {
	SRT_AOV_DISTANCE = 1,
	SRT_AOV_DEPTH = 2,
	SRT_AOV_NORMAL = 4,
	SRT_AOV_OBJECT_ID = 8,
	SRT_AOV_POSITION = 16
};
#define SRT_AOV_ALL 31

struct srt_progress {
	int tiles_done, tiles;
	uint64_t rays;
	double seconds;
	int tile_x, tile_y, tile_width, tile_height;
	const struct srt_image *image;
};

struct srt_render_settings {
	int width, height;
	int max_depth;
	struct srt_color background;
	struct srt_color ambient;
	bool bounding_spheres;
	int threads;
	double min_weight;
	int samples;
	enum srt_filter filter;
	uint64_t seed;
	double adaptive;
	enum srt_accel accel;
	unsigned aovs;
	bool (*progress)(void *ctx, const struct srt_progress *progress);
	void *progress_ctx;
	int (*next_tile)(void *ctx);
	void *tile_ctx;
};

#define SRT_MAX_IMAGE_SIDE 65536
#define SRT_MAX_DEPTH 64
#define SRT_MAX_SAMPLES 4096

struct srt_scene;
struct srt_image;

enum srt_output_kind {
	SRT_OUTPUT_COLOR = 0,
	SRT_OUTPUT_MASK,
	SRT_OUTPUT_DISTANCE,
	SRT_OUTPUT_DEPTH,
	SRT_OUTPUT_NORMAL,
	SRT_OUTPUT_OBJECT_ID,
	SRT_OUTPUT_POSITION,
	SRT_OUTPUT_CAMERA,
	SRT_OUTPUT_DEPTH16
};

#define SRT_OUTPUT_HALF 1

struct srt_output {
	enum srt_output_kind kind;
	const char *path;
	unsigned flags;
	double depth_scale;
};

#define SRT_WRITE_FORCE 1

struct srt_render_stats {
	uint64_t primary_rays;
	uint64_t secondary_rays;
	uint64_t shadow_rays;
	uint64_t pixels_traced;
	uint64_t pixels_with_ray;
	double seconds;
};

struct srt_work_estimate {
	double primary_rays;
	double rays_per_primary;
	int depth;
	double branching;
	double ray_tests;
};

/* ---- trajectories and datasets ---- */
struct srt_trajectory;

#define SRT_TRAJECTORY_NORMALISE 1

enum srt_export_format {
	SRT_EXPORT_OPENCV = 0,
	SRT_EXPORT_KALIBR,
	SRT_EXPORT_BASALT,
	SRT_EXPORT_COLMAP,
	SRT_EXPORT_NERFSTUDIO,
	SRT_EXPORT_TUM
};
#define SRT_EXPORT_COUNT 6

enum srt_dataset_file {
	SRT_DATASET_PNG = 1,
	SRT_DATASET_EXR = 2,
	SRT_DATASET_DEPTH16 = 4,
	SRT_DATASET_MASK = 8
};

#define SRT_DATASET_EXPORTS_AUTO 2147483648
#define SRT_DATASET_OVERWRITE 1
#define SRT_DATASET_RESUME 2
#define SRT_DATASET_HALF 4
#define SRT_DATASET_IMAGES_ONLY 8

struct srt_dataset_progress {
	size_t images_done, images;
	size_t images_kept;
	double image_share;
	uint64_t rays;
	double seconds;
};

struct srt_dataset_settings {
	const char *dir;
	unsigned files;
	unsigned exports;
	unsigned flags;
	double depth_scale;
	const char *source;
	bool (*progress)(void *ctx, const struct srt_dataset_progress *progress);
	void *progress_ctx;
	long (*next_image)(void *ctx);
	void *image_ctx;
};

struct srt_dataset_stats {
	size_t frames, cameras, images;
	size_t images_rendered, images_kept;
	unsigned exports;
	uint64_t rays;
	double seconds;
	double render_seconds;
	double write_seconds;
};
"""

# Pasted verbatim after #include <sewerrt/sewerrt.h> by the test, so each
# must be the header's prototype (parameter names aside).
FUNCTIONS = r"""
const char *srt_status_name(enum srt_status code);
const char *srt_error_detail(const struct srt_error *err);

struct srt_camera *srt_camera_create(const struct srt_camera_desc *desc, int width, int height,
				     struct srt_error *err);
void srt_camera_destroy(struct srt_camera *cam);
size_t srt_camera_rays(const struct srt_camera *cam, size_t n, const double *pixels,
		       double *origins, double *dirs, uint8_t *valid);
size_t srt_camera_project_points(const struct srt_camera *cam, size_t n, const double *points,
				 double *pixels, uint8_t *valid);
bool srt_camera_write_json(const struct srt_camera *cam, const char *path,
			   struct srt_error *err);
bool srt_camera_set_direction(struct srt_camera_desc *cam, struct srt_vec3 dir);

struct srt_pose srt_pose_identity(void);
void srt_pose_matrix(struct srt_pose pose, double m[4][4]);
bool srt_pose_from_matrix(const double rows[16], struct srt_pose *pose, struct srt_error *err);
bool srt_camera_desc_place(struct srt_camera_desc *d, struct srt_pose world_from_camera);
struct srt_pose srt_camera_pose(const struct srt_camera *cam);
int srt_camera_width(const struct srt_camera *cam);
int srt_camera_height(const struct srt_camera *cam);
enum srt_camera_kind srt_camera_kind_of(const struct srt_camera *cam);

const char *srt_camera_model_name(enum srt_camera_kind kind);
const char *srt_camera_model_title(enum srt_camera_kind kind);
const char *srt_camera_model_doc(enum srt_camera_kind kind);
const char *const *srt_camera_model_aliases(enum srt_camera_kind kind);
bool srt_camera_model_find(const char *name, enum srt_camera_kind *kind);
int srt_camera_model_param_count(enum srt_camera_kind kind);
const struct srt_camera_param *srt_camera_model_param(enum srt_camera_kind kind, int index);
const struct srt_camera_param *srt_camera_model_find_param(enum srt_camera_kind kind,
							   const char *key);
bool srt_camera_model_exclusive(enum srt_camera_kind kind, int index, const char **a,
				const char **b);
bool srt_camera_param_check_explicit(const struct srt_camera_param *p, double v,
				     struct srt_error *err);
void srt_camera_desc_reset(struct srt_camera_desc *d, enum srt_camera_kind kind);
bool srt_camera_desc_set(struct srt_camera_desc *d, const char *key, const double *values,
			 int n, struct srt_error *err);
bool srt_camera_desc_set_choice(struct srt_camera_desc *d, const char *key, const char *name,
				struct srt_error *err);
int srt_camera_desc_get(const struct srt_camera_desc *d, const char *key, double *values,
			int max);
bool srt_camera_check_given(enum srt_camera_kind kind, const char *const *keys, size_t n,
			    struct srt_error *err);

struct srt_scene *srt_scene_create_default(struct srt_error *err);
struct srt_scene *srt_scene_load_json(const char *text, size_t len, const char *name,
				      const char *base_dir, struct srt_error *err);
struct srt_scene *srt_scene_load_file(const char *path, struct srt_error *err);
void srt_scene_destroy(struct srt_scene *scene);
size_t srt_scene_object_count(const struct srt_scene *scene);
size_t srt_scene_light_count(const struct srt_scene *scene);
struct srt_camera_desc srt_scene_camera(const struct srt_scene *scene);
void srt_scene_set_camera(struct srt_scene *scene, const struct srt_camera_desc *cam);
struct srt_render_settings srt_scene_settings(const struct srt_scene *scene);
void srt_scene_set_settings(struct srt_scene *scene, const struct srt_render_settings *settings);
bool srt_scene_commit(struct srt_scene *scene, struct srt_error *err);

void srt_image_destroy(struct srt_image *img);
int srt_image_width(const struct srt_image *img);
int srt_image_height(const struct srt_image *img);
unsigned srt_image_aovs(const struct srt_image *img);
int srt_image_channels(enum srt_output_kind kind);
bool srt_image_copy(const struct srt_image *img, enum srt_output_kind kind, double *dst, size_t n,
		    struct srt_error *err);
bool srt_image_picture(const struct srt_image *img, enum srt_output_kind kind, uint8_t *dst,
		       size_t n, struct srt_error *err);
bool srt_write_outputs_flags(const struct srt_image *img, const struct srt_camera *cam,
			     const struct srt_output *outputs, size_t n, unsigned flags,
			     struct srt_error *err);

bool srt_render_estimate(const struct srt_scene *scene, const struct srt_render_settings *settings,
			 struct srt_work_estimate *estimate, struct srt_error *err);
struct srt_image *srt_render(const struct srt_scene *scene, const struct srt_camera *cam,
			     const struct srt_render_settings *settings,
			     struct srt_render_stats *stats, struct srt_error *err);

const char *srt_export_name(enum srt_export_format format);
bool srt_export_find(const char *name, enum srt_export_format *format);
struct srt_trajectory *srt_trajectory_load(const char *path, unsigned flags,
					   struct srt_error *err);
struct srt_trajectory *srt_trajectory_orbit(struct srt_vec3 center, double radius, double height,
					    struct srt_vec3 up, int n, double fps,
					    struct srt_error *err);
struct srt_trajectory *srt_trajectory_line(struct srt_vec3 a, struct srt_vec3 b,
					   struct srt_vec3 up, int n, double fps,
					   struct srt_error *err);
void srt_trajectory_destroy(struct srt_trajectory *traj);
size_t srt_trajectory_count(const struct srt_trajectory *traj);
bool srt_trajectory_pose(const struct srt_trajectory *traj, size_t i, double *seconds,
			 const char **stamp, struct srt_pose *world_from_body);
bool srt_dataset_write(const struct srt_scene *scene, const struct srt_trajectory *traj,
		       const struct srt_render_settings *st, const struct srt_dataset_settings *ds,
		       struct srt_dataset_stats *stats, struct srt_error *err);
"""

# The one floating-point constant the package reads (cffi's cdef takes
# integer #defines only); test_cdef.py checks it against the header.
SRT_WORK_LIMIT = 1e12
