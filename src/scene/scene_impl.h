/* The scene's inside: objects (a shape as given, its material and
 * pivot), materials, lights, the scene's own camera and settings; commit
 * places the shapes (geometry/shape.h) and builds the BVH over them. */
#ifndef SRT_SCENE_IMPL_H
#define SRT_SCENE_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "accel/view.h"
#include "geometry/shape.h"
#include "sewerrt/sewerrt.h"

struct object {
	int material;            /* scene material index */
	struct srt_pivot pivot;
	struct shape_desc shape; /* as given, its mesh owned */
};

struct light_buffer;
struct texture;
struct texture_cache;
/* a calibration target's board (srt_scene_add_target), for its corners */
struct scene_target {
	int object;
	struct srt_target target;
};

struct srt_scene {
	struct srt_material *materials;
	size_t nmaterials, cap_materials;
	struct object *objects;
	size_t nobjects, cap_objects;
	struct srt_light *lights;
	size_t nlights, cap_lights;
	struct srt_camera_desc camera;
	struct srt_render_settings settings;
	/* srt_scene_set_environment's (scene_environment.c); texture 0: none */
	struct srt_environment environment;
	/* the rig (scene/rig.c); nrig 0: the one-camera rig of camera */
	struct srt_rig_camera rig[SRT_RIG_MAX_CAMERAS];
	int nrig;
	struct srt_pose rig_body; /* world_from_body */
	/* made by commit: the placed shapes, one an object (their index is
	 * the object's), and the BVH over them */
	struct shape *shapes;
	size_t nshapes;
	struct bvh *bvh;
	/* the point lights' light buffer (accel/light_buffer.h), for scenes
	 * of few shapes; NULL: shadow rays walk the hierarchy */
	struct light_buffer *light_buffer;
	bool committed;
	/* triangles mesh files had that were dropped at load
	 * (load/mesh_clean.h), for srt_scene_dropped_triangles */
	size_t dropped_zero_area, dropped_duplicates;
	/* While set, a mesh file's texture that cannot be read becomes the
	 * visible fallback and a warning, not an error (load/mesh_file.c).
	 * The scene loader sets it around srt_scene_add_mesh_file for a mesh
	 * object's "texture_fallback", so that the call keeps its public
	 * signature (and the fuzz harnesses' stand-in for it). */
	bool mesh_texture_fallback;
	/* textures (scene/scene_texture.c): id i is textures[i - 1]; files
	 * decoded once through the cache; the warnings of fallbacks; the
	 * targets' boards, for their corners */
	struct texture **textures;
	size_t ntextures, cap_textures;
	struct texture_cache *texture_cache;
	char **warnings;
	size_t nwarnings, cap_warnings;
	struct scene_target *targets;
	size_t ntargets, cap_targets;
};

/* The texture of id (>= 1) for the tracer; NULL for 0 (none) and any id
 * the scene does not have. */
static inline const struct texture *scene_texture(const struct srt_scene *s, int id)
{
	return id > 0 && (size_t)id <= s->ntextures ? s->textures[id - 1] : NULL;
}

/* The scene model's side of textures (scene/scene_texture.c); making
 * them from files is the loader's (load/texture_file.c), and targets'
 * boards scene/target.c's. */
/* Grows *arr (of elements of size elem, *cap of them) to hold n + 1;
 * false when out of memory or past INT32_MAX elements. */
bool scene_room_for(void **arr, size_t *cap, size_t n, size_t elem);
/* Finite and >= 0 in every channel. */
bool scene_color_ok(struct srt_color c);
/* Is desc a texture srt_scene_add_texture may make? Errors name the field. */
bool scene_texture_desc_valid(const struct srt_texture *desc, struct srt_error *err);
/* Appends tx (taking it; NULL or on failure destroyed) as the next id:
 * the id, or -1. */
int scene_append_texture(struct srt_scene *scene, struct texture *tx, struct srt_error *err);
/* Keeps the warning that a fallback stands in for the image path, which
 * could not be read for the reason why. */
bool scene_add_image_warning(struct srt_scene *scene, const char *path,
			     const struct srt_error *why, struct srt_error *err);

/* Frees the textures, the cache, the warnings and the targets. */
void scene_textures_free(struct srt_scene *scene);

/* Defaults used by srt_scene_create and the JSON loader. */
struct srt_camera_desc scene_default_camera(void);
struct srt_render_settings scene_default_settings(void);

/* Adds an object that takes ownership of mesh (freed on failure too). */
int scene_add_mesh(struct srt_scene *scene, struct mesh *mesh, int material,
		   const struct srt_pivot *pivot, struct srt_error *err);

/* Appends the n materials m, all or none; the index of the first, or -1. */
int scene_add_materials(struct srt_scene *scene, const struct srt_material *m, size_t n,
			struct srt_error *err);

/* A rig camera's name ([A-Za-z0-9_-], 1 to SRT_RIG_NAME_MAX - 1
 * characters), size and pose, and its model's parameters as
 * srt_camera_create checks them (at its size, else the settings'). Errors
 * name the field: "name", "width", "height", "body_from_camera", or the
 * model's. */
bool rig_camera_valid(const struct srt_rig_camera *c, const struct srt_render_settings *st,
		      struct srt_error *err);
/* A rigid pose of finite parts within SRT_MAX_COORD whose quaternion's
 * norm is 1 to 1e-6; field names it in errors. */
bool rig_pose_valid(struct srt_pose p, const char *field, struct srt_error *err);

bool pivot_valid(const struct srt_pivot *p, struct srt_error *err);
bool material_valid(const struct srt_material *m, struct srt_error *err);

/* What the queries see of a committed scene (accel/view.h). */
static inline struct accel_view scene_view(const struct srt_scene *s)
{
	return (struct accel_view){s->shapes, s->nshapes, s->bvh};
}

#endif
