/* What the JSON scene loader's files share: the loader's state, the path
 * stack and messages (json_report.c), strict key checking and suggestions
 * (json_keys.c) and syntax-error diagnosis (json_syntax.c), used by the
 * schema walk (scene_json.c). Not part of the library's interface; the
 * loader_ prefix keeps these names apart from everything else. */
#ifndef SRT_LOAD_JSON_INTERNAL_H
#define SRT_LOAD_JSON_INTERNAL_H

#include <cJSON.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/error.h"
#include "load/json_locate.h"

struct named_material {
	const char *name; /* points into the cJSON tree */
	int index;
};

struct loader {
	const char *text;
	size_t len;
	const char *name;     /* labels messages */
	const char *base_dir; /* for relative mesh paths, may be NULL */
	struct srt_error *err;
	struct srt_scene *scene;
	struct json_path path; /* where we are */
	struct named_material *materials;
	size_t nmaterials;
	struct named_material *textures; /* "textures": name and texture id */
	size_t ntextures;
};

/* One member of a JSON object, looked up by key in a table of known keys. */
struct member {
	const char *key;
	const cJSON *node; /* NULL: absent */
	size_t ordinal;    /* position among the object's members */
};

/* ---- the path stack (json_report.c) -------------------------------------- */

/* A failing reader returns without popping: the first error ends the load,
 * and the path still says where it happened. */
void loader_push_key(struct loader *ld, const char *key, size_t ordinal);
void loader_push_index(struct loader *ld, size_t index);
/* An absent member (node NULL) is pushed to be found by key. */
void loader_push_member(struct loader *ld, const struct member *m);
void loader_pop(struct loader *ld);

/* The line of the member with the given ordinal in the current object. */
int loader_line_of_member(struct loader *ld, const char *key, size_t ordinal);

/* ---- messages (json_report.c) -------------------------------------------- */

/* Sets the one message, "name:line:col: path: what", for the value at the
 * current path (or its key, at_key), and returns false. */
bool loader_fail(struct loader *ld, bool at_key, enum srt_status code,
		 const char *fmt, ...) SRT_PRINTF(4, 5);

/* The same at a place in the text with no path (a syntax error). */
bool loader_fail_loc(struct loader *ld, struct json_loc loc, enum srt_status code,
		     const char *fmt, ...) SRT_PRINTF(4, 5);

/* "must be <expected>, got <what node is>" at the current path. */
bool loader_fail_type(struct loader *ld, const cJSON *node, const char *expected);

/* What the value at the current path is, for "got ...": its own text for
 * scalars (so 1e999 reads 1e999, not inf), its shape for containers. */
const char *loader_describe(const struct loader *ld, const cJSON *node, char *buf,
			    size_t size);

/* Copies source text for a message, control characters made visible as
 * '?', cut with "..." when longer than the buffer allows. */
void loader_quote_source(const char *src, size_t n, char *buf, size_t size);

/* ---- keys and suggestions (json_keys.c) ---------------------------------- */

/* Keeps in *best the candidate closest to s, if close enough to be a
 * likely typo: one edit for short words, two for longer ones, or a long
 * shared start ("translation" for "translate"), ranked last. *best_d
 * starts at SIZE_MAX. */
void loader_consider(const char *s, const char *candidate, const char **best,
		     size_t *best_d);

/* " (did you mean "x"?)" or " (expected one of: a, b, c)". */
void loader_hint(const char *s, const char *const *names, size_t n, char *buf,
		 size_t size);

/* Sorts the members of the object node into out[k] for keys[k]. Any other
 * key is an error, as is a repeated one; "comment" (a string) is allowed
 * everywhere and ignored. what names the object for messages. */
bool loader_read_members(struct loader *ld, const cJSON *node, const char *what,
			 const char *const *keys, size_t nkeys, struct member *out);

/* Fails with "missing "key", which <what> needs" when m is absent. */
bool loader_require(struct loader *ld, const struct member *m, const char *what);

/* ---- values (json_values.c): each at the current path, its error located;
 * the get_* read an optional member (absent: *out keeps its default) ---- */

bool loader_read_number(struct loader *ld, const cJSON *node, double *out);
bool loader_read_int(struct loader *ld, const cJSON *node, int lo, int hi, int *out);
bool loader_read_range(struct loader *ld, const cJSON *node, double lo, bool lo_open,
                       double hi, bool hi_open, double *out);
bool loader_read_triple(struct loader *ld, const cJSON *node, double v[3],
                        const char *expected, bool non_negative);
bool loader_read_vec3(struct loader *ld, const cJSON *node, struct srt_vec3 *out);
bool loader_read_color(struct loader *ld, const cJSON *node, struct srt_color *out);
bool loader_read_choice(struct loader *ld, const cJSON *node, const char *what,
                        const char *const *names, size_t n, int *out);
bool loader_get_number(struct loader *ld, const struct member *m, double *out);
bool loader_get_range(struct loader *ld, const struct member *m, double lo,
                      bool lo_open, double hi, bool hi_open, double *out);
bool loader_get_int(struct loader *ld, const struct member *m, int lo, int hi, int *out);
bool loader_get_vec3(struct loader *ld, const struct member *m, struct srt_vec3 *out);
bool loader_get_color(struct loader *ld, const struct member *m, struct srt_color *out);
bool loader_get_bool(struct loader *ld, const struct member *m, bool *out);
bool loader_get_choice(struct loader *ld, const struct member *m, const char *what,
                       const char *const *names, size_t n, int *out);
bool loader_fail_at_field(struct loader *ld, const struct srt_error *e,
                          const struct member *m, size_t n);
bool loader_get_u64(struct loader *ld, const struct member *m, uint64_t *out);
/* A rigid pose a_from_b: {"translation": [x, y, z], "rotation": [qx, qy,
 * qz, qw]} (0 and the identity when left out; the quaternion's norm 1 to
 * 1e-6) or {"matrix": [[r00, r01, r02, tx], .., [0, 0, 0, 1]]} (checked
 * by srt_pose_from_matrix). what names the object for messages. */
bool loader_read_pose(struct loader *ld, const cJSON *node, const char *what,
		      struct srt_pose *out);
bool loader_get_pose(struct loader *ld, const struct member *m, const char *what,
		     struct srt_pose *out);

/* ---- textures and the environment (json_texture.c) ----------------------- */

/* "dir/file" for a relative file and a base directory, else file; NULL
 * when out of memory. */
char *loader_resolve_path(const char *base_dir, const char *file);
/* The "textures" section: each texture added, its name kept in
 * ld->textures. */
bool loader_read_textures(struct loader *ld, const cJSON *node);
/* A member naming a texture of "textures", or holding a texture object:
 * *id its texture id (absent: *id unchanged). */
bool loader_get_texture_ref(struct loader *ld, const struct member *m, int *id);
/* The "environment" object, set on the scene. */
bool loader_read_environment(struct loader *ld, const cJSON *node);
/* The entry of list (n of them) the string node names: *index its
 * index; else "unknown WHAT "x" (did you mean ...)" at the current path,
 * section naming where they are defined. */
bool loader_find_name(struct loader *ld, const cJSON *node, const struct named_material *list,
		      size_t n, const char *what, const char *section, int *index);

/* ---- the camera (json_camera.c) ------------------------------------------ */

/* A rig camera as read: the camera, and where its name stands among its
 * object's members (for "repeated name" messages). */
struct loader_rig_camera {
	struct srt_rig_camera cam;
	size_t name_ordinal;
};

/* The scene's camera (rig NULL): its pose by position or center, look_at
 * or direction, and up, then its model's keys. A rig camera (rig not
 * NULL): the same model keys, its name, width, height and pose (body_from
 * camera) instead of position, look_at and up; cam is its description. */
bool loader_read_camera(struct loader *ld, const cJSON *node,
			const struct srt_render_settings *st, struct srt_camera_desc *cam,
			struct loader_rig_camera *rig);

/* ---- syntax (json_syntax.c) ---------------------------------------------- */

/* Parses ld->text; on failure sets the message and returns NULL. */
cJSON *loader_parse(struct loader *ld);

#endif
