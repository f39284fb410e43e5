/* Mesh files into a scene: the import (load/mesh_import.c) reads a file
 * into a mesh, a material list and each material's colour texture; the
 * scene then makes the textures (srt_scene_add_texture: paths relative to
 * the mesh file's folder, embedded images from their bytes), takes the
 * list, and the mesh's per-triangle indices move to where the list
 * landed. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "load/mesh_file.h"
#include "load/mesh_import.h"
#include "load/texture_file.h"
#include "scene/scene_impl.h"

/* path's folder joined with file ('/'-separated), or file when it is
 * absolute or path has no folder. */
static char *beside(const char *path, const char *file)
{
	const char *slash = strrchr(path, '/');
	size_t nd = file[0] == '/' || !slash ? 0 : (size_t)(slash - path) + 1;
	size_t nf = strlen(file);
	char *p = malloc(nd + nf + 1);
	if (p) {
		memcpy(p, path, nd);
		memcpy(p + nd, file, nf + 1);
	}
	return p;
}

/* An embedded image, from its bytes: named "MESH#*0" (assimp's name for
 * it) in messages and the texture cache. */
static int add_embedded(struct srt_scene *s, const char *path, struct srt_texture *tex,
			const struct mesh_texture_ref *ref, struct srt_error *err)
{
	size_t len = strlen(path) + strlen(ref->file) + 2;
	char *name = malloc(len);
	if (!name) {
		error_fail(err, SRT_ERR_NOMEM, "out of memory");
		return -1;
	}
	snprintf(name, len, "%s#%s", path, ref->file);
	int id = scene_add_texture_memory(s, tex, ref->data, (size_t)ref->size, name, err);
	free(name);
	return id;
}

/* Puts "MESH: material "NAME": texture "FILE": " before the scene's
 * last warning. */
static bool name_warning(struct srt_scene *s, const char *path, const char *material,
			 const char *file, struct srt_error *err)
{
	char *old = s->warnings[s->nwarnings - 1];
	size_t len = strlen(path) + strlen(material) + strlen(file) + strlen(old) + 40;
	char *w = malloc(len);
	if (!w)
		return error_fail(err, SRT_ERR_NOMEM, "out of memory for a warning");
	snprintf(w, len, "%s: material \"%s\": texture \"%s\": %s", path, material, file, old);
	free(old);
	s->warnings[s->nwarnings - 1] = w;
	return true;
}

/* Makes the import's textures and sets each material's texture id. */
static bool make_textures(struct srt_scene *s, const char *path, struct mesh_import *im,
			  struct srt_error *err)
{
	for (size_t i = 0; im->textures && i < im->nmaterials; i++) {
		const struct mesh_texture_ref *ref = &im->textures[i];
		if (ref->kind == MESH_TEXTURE_NONE)
			continue;
		struct srt_texture tex = srt_texture_default();
		tex.wrap = (enum srt_wrap)ref->wrap;
		tex.fallback = s->mesh_texture_fallback;
		struct srt_error e = {0};
		size_t warned = s->nwarnings;
		int id;
		if (ref->kind == MESH_TEXTURE_EMBEDDED) {
			id = add_embedded(s, path, &tex, ref, &e);
		} else {
			char *file = beside(path, ref->file);
			if (!file)
				return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
			tex.path = file;
			id = srt_scene_add_texture(s, &tex, &e);
			free(file);
		}
		if (id < 0)
			return error_fail(err, e.code, "%s: material \"%s\": texture \"%s\": %s", path,
					  ref->material, ref->file, srt_error_detail(&e));
		im->materials[i].texture = id;
		/* a stand-in's warning names the mesh and material too */
		if (s->nwarnings == warned + 1 &&
		    !name_warning(s, path, ref->material, ref->file, err))
			return false;
	}
	return true;
}

struct mesh *mesh_file_load(struct srt_scene *s, const char *path,
			    bool use_file_materials, struct srt_error *err)
{
	struct mesh_import im;
	if (!mesh_import_file(path, use_file_materials, &im, err))
		return NULL;
	if (!make_textures(s, path, &im, err)) {
		mesh_import_release(&im);
		return NULL;
	}
	int base = scene_add_materials(s, im.materials, im.nmaterials, err);
	if (base < 0) {
		error_prefix(err, "%s: material: ", path);
		mesh_import_release(&im);
		return NULL;
	}
	struct mesh *m = im.mesh;
	s->dropped_zero_area += im.zero_area;
	s->dropped_duplicates += im.duplicates;
	if (m->tri_material)
		for (size_t t = 0; t < m->ntri; t++)
			m->tri_material[t] += base;
	im.mesh = NULL;
	mesh_import_release(&im);
	return m;
}

int srt_scene_add_mesh_file(struct srt_scene *s, const char *path, int material,
			    const struct srt_pivot *pivot, struct srt_error *err)
{
	if (material >= 0 && (size_t)material >= s->nmaterials) {
		error_fail_field(err, SRT_ERR_INVALID, "material", "index %d does not exist",
				 material);
		return -1;
	}
	struct srt_pivot pv = pivot ? *pivot : srt_pivot_identity();
	if (!pivot_valid(&pv, err)) /* before the file's materials are added */
		return -1;
	struct mesh *m = mesh_file_load(s, path, material < 0, err);
	if (!m)
		return -1;
	/* the file's own textured materials are checked by the import; a
	 * given one here: without uvs a texture would be one texel */
	if (material >= 0 && s->materials[material].texture > 0 && !m->uv) {
		mesh_destroy(m);
		error_fail_field(err, SRT_ERR_INVALID, "material",
				 "%s: the mesh has no texture coordinates, which the material's "
				 "texture needs", path);
		return -1;
	}
	return scene_add_mesh(s, m, material, pivot, err);
}

size_t srt_scene_dropped_triangles(const struct srt_scene *s, size_t *zero_area,
				   size_t *duplicates)
{
	if (zero_area)
		*zero_area = s->dropped_zero_area;
	if (duplicates)
		*duplicates = s->dropped_duplicates;
	return s->dropped_zero_area + s->dropped_duplicates;
}
