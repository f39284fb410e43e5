/* A mesh file's materials as assimp gives them (load/mesh_import.c calls
 * this once the triangles are in): each used file material becomes a
 * scene material (material_from_ai()), with its colour texture's
 * reference (a file beside the mesh, or an embedded image) for the
 * parent to load. assimp invents a material when the file has none: OBJ,
 * STL and assimp's own preprocessor call it AI_DEFAULT_MATERIAL_NAME,
 * PLY leaves it unnamed. Those stand-ins map to srt_material_default(),
 * like a mesh whose material is not given; when every triangle has a
 * stand-in, tri_material stays NULL and the object's material decides. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <assimp/material.h>
#include <assimp/scene.h>

#include "core/error.h"
#include "load/assimp_api.h"
#include "load/mesh_material.h"

static bool get_color(const struct aiMaterial *am, const char *key, unsigned type,
		      unsigned index, struct srt_color *out)
{
	const struct assimp_api *A = assimp_api_loaded();
	struct aiColor4D c;
	if (A->GetMaterialColor(am, key, type, index, &c) != AI_SUCCESS ||
	    !isfinite(c.r) || !isfinite(c.g) || !isfinite(c.b))
		return false;
	*out = (struct srt_color){fmax(c.r, 0.0), fmax(c.g, 0.0), fmax(c.b, 0.0)};
	return true;
}

static bool get_float(const struct aiMaterial *am, const char *key, unsigned type,
		      unsigned index, double *out)
{
	const struct assimp_api *A = assimp_api_loaded();
	ai_real v;
	unsigned int n = 1;
	if (A->GetMaterialFloatArray(am, key, type, index, &v, &n) != AI_SUCCESS ||
	    n < 1 || !isfinite(v))
		return false;
	*out = v;
	return true;
}

static double clamp01(double x)
{
	return fmin(fmax(x, 0.0), 1.0);
}

static bool is_stand_in(const struct aiMaterial *am)
{
	const struct assimp_api *A = assimp_api_loaded();
	struct aiString name;
	if (A->GetMaterialString(am, AI_MATKEY_NAME, &name) != AI_SUCCESS ||
	    name.length == 0)
		return true;
	return strcmp(name.data, AI_DEFAULT_MATERIAL_NAME) == 0;
}

/* A file's (Phong-style) material in ours. Starts from the default, so
 * ambient 0.1 + diffuse 0.9 keep a lit surface at its colour; then
 * diffuse colour -> color (PBR base colour if there is no diffuse),
 * mean of the specular colour (times shininess strength) -> specular,
 * shininess -> h (0 means no highlight, as assimp documents it),
 * 1 - opacity -> transparency, refracti -> ior, reflectivity ->
 * reflection. The file's ambient colour and emission are not used, its
 * colour texture is read by texture_from_ai(). Values are clamped into
 * the ranges material_valid() accepts. */
static struct srt_material material_from_ai(const struct aiMaterial *am)
{
	struct srt_material m = srt_material_default();
	struct srt_color c;
	double f;

	if (get_color(am, AI_MATKEY_COLOR_DIFFUSE, &c) ||
	    get_color(am, AI_MATKEY_BASE_COLOR, &c))
		m.color = c;
	if (get_color(am, AI_MATKEY_COLOR_SPECULAR, &c)) {
		m.specular = (c.r + c.g + c.b) / 3.0;
		if (get_float(am, AI_MATKEY_SHININESS_STRENGTH, &f))
			m.specular *= fmax(f, 0.0);
	}
	if (get_float(am, AI_MATKEY_SHININESS, &f)) {
		if (f > 0.0)
			m.shininess = f;
		else
			m.specular = 0.0;
	}
	if (get_float(am, AI_MATKEY_OPACITY, &f))
		m.transparency = clamp01(1.0 - f);
	if (get_float(am, AI_MATKEY_REFRACTI, &f) && f > 0.0)
		m.ior = f;
	if (get_float(am, AI_MATKEY_REFLECTIVITY, &f))
		m.reflection = clamp01(f);
	return m;
}

/* The texture types a colour texture comes as: glTF's baseColorTexture
 * is BASE_COLOR (assimp 5.2 gives it as DIFFUSE too), OBJ/MTL's map_Kd
 * DIFFUSE. */
static const enum aiTextureType colour_types[] = {aiTextureType_BASE_COLOR,
						  aiTextureType_DIFFUSE};

static bool has_texture(const struct aiMaterial *am)
{
	const struct assimp_api *A = assimp_api_loaded();
	for (size_t k = 0; k < sizeof colour_types / sizeof colour_types[0]; k++)
		if (A->GetMaterialTextureCount(am, colour_types[k]) > 0)
			return true;
	return false;
}

/* assimp's mapping mode in ours: wrap, clamp, mirror; a decal (nothing
 * outside [0, 1]) is clamped, the nearest we have. */
static uint32_t wrap_of_ai(int mode)
{
	switch (mode) {
	case aiTextureMapMode_Clamp: case aiTextureMapMode_Decal: return SRT_WRAP_CLAMP;
	case aiTextureMapMode_Mirror: return SRT_WRAP_MIRROR;
	default: return SRT_WRAP_REPEAT;
	}
}

/* An embedded image as an image file's bytes: a compressed one (PNG,
 * JPEG, ...) as the file holds it; assimp's raw texels (BGRA, 8 bits)
 * as a binary PPM, which the texture decoder reads too. */
static bool embedded_bytes(const struct aiTexture *t, struct mesh_texture_ref *ref)
{
	if (t->mHeight == 0) {
		if (t->mWidth == 0 || t->mWidth > MESH_EMBEDDED_MAX || !t->pcData)
			return false;
		ref->size = t->mWidth;
		ref->data = malloc(t->mWidth);
		if (!ref->data)
			return false;
		memcpy(ref->data, t->pcData, t->mWidth);
		snprintf(ref->hint, sizeof ref->hint, "%.15s", t->achFormatHint);
		return true;
	}
	uint64_t n = (uint64_t)t->mWidth * t->mHeight;
	if (n == 0 || n * 3 + 64 > MESH_EMBEDDED_MAX || !t->pcData)
		return false;
	char head[64];
	int nh = snprintf(head, sizeof head, "P6\n%u %u\n255\n", t->mWidth, t->mHeight);
	ref->size = (uint64_t)nh + 3 * n;
	ref->data = malloc((size_t)ref->size);
	if (!ref->data)
		return false;
	memcpy(ref->data, head, (size_t)nh);
	unsigned char *o = ref->data + nh;
	for (uint64_t i = 0; i < n; i++) {
		const struct aiTexel *x = &t->pcData[i];
		*o++ = x->r;
		*o++ = x->g;
		*o++ = x->b;
	}
	snprintf(ref->hint, sizeof ref->hint, "ppm");
	return true;
}

/* The material's colour texture into *ref (kind NONE when it has none).
 * False (err naming the material and the texture) for a reference to an
 * embedded image the file does not hold. */
static bool texture_from_ai(const struct aiScene *ai, const struct aiMaterial *am,
			    const char *path, struct mesh_texture_ref *ref,
			    struct srt_error *err)
{
	const struct assimp_api *A = assimp_api_loaded();
	struct aiString name;
	*ref = (struct mesh_texture_ref){.kind = MESH_TEXTURE_NONE, .wrap = SRT_WRAP_REPEAT};
	if (A->GetMaterialString(am, AI_MATKEY_NAME, &name) == AI_SUCCESS)
		snprintf(ref->material, sizeof ref->material, "%.127s", name.data);
	for (size_t k = 0; k < sizeof colour_types / sizeof colour_types[0]; k++) {
		enum aiTextureType type = colour_types[k];
		struct aiString file;
		if (A->GetMaterialTextureCount(am, type) == 0 ||
		    A->GetMaterialTexture(am, type, 0, &file, NULL, NULL, NULL, NULL, NULL, NULL) !=
			    AI_SUCCESS ||
		    file.length == 0)
			continue;
		snprintf(ref->file, sizeof ref->file, "%s", file.data);
		/* one wrap mode a texture: the file's u mode (glTF may give
		 * v another; docs/scene-format.md) */
		int mode;
		unsigned one = 1;
		if (A->GetMaterialIntegerArray(am, _AI_MATKEY_MAPPINGMODE_U_BASE, type, 0, &mode,
					      &one) == AI_SUCCESS)
			ref->wrap = wrap_of_ai(mode);
		/* "*N": the file's N-th embedded image; a glTF image may go
		 * by its own name too (assimp's GetEmbeddedTexture) */
		long index = -1;
		if (file.data[0] == '*') {
			char *end;
			index = strtol(file.data + 1, &end, 10);
			if (end == file.data + 1 || *end || index < 0 ||
			    (unsigned long)index >= ai->mNumTextures)
				return error_fail(err, SRT_ERR_PARSE,
						  "%s: material \"%s\": texture \"%s\": the file holds "
						  "no such embedded image (it has %u)",
						  path, ref->material, ref->file, ai->mNumTextures);
		} else {
			for (unsigned i = 0; i < ai->mNumTextures && index < 0; i++)
				if (ai->mTextures[i]->mFilename.length &&
				    !strcmp(ai->mTextures[i]->mFilename.data, file.data))
					index = (long)i;
		}
		if (index >= 0) {
			ref->kind = MESH_TEXTURE_EMBEDDED;
			if (!embedded_bytes(ai->mTextures[index], ref))
				return error_fail(err, SRT_ERR_PARSE,
						  "%s: material \"%s\": texture \"%s\": the embedded "
						  "image is empty, too large or out of memory",
						  path, ref->material, ref->file);
			return true;
		}
		/* MTL files written on Windows separate folders with '\\' */
		for (char *c = ref->file; *c; c++)
			if (*c == '\\')
				*c = '/';
		ref->kind = MESH_TEXTURE_FILE;
		return true;
	}
	return true;
}

/* Appends m and its texture to the import's material list; its index
 * there, or -1. The list owns ref's data then (also on failure). */
static int add_material(struct mesh_materials *out, const struct srt_material *m,
			struct mesh_texture_ref *ref, struct srt_error *err)
{
	if (out->nmaterials >= INT32_MAX) {
		free(ref->data);
		error_fail(err, SRT_ERR_NOMEM, "out of memory adding a material");
		return -1;
	}
	void *p = realloc(out->materials, (out->nmaterials + 1) * sizeof *out->materials);
	if (p)
		out->materials = p;
	void *q = p ? realloc(out->textures, (out->nmaterials + 1) * sizeof *out->textures)
		    : NULL;
	if (q)
		out->textures = q;
	if (!p || !q) {
		free(ref->data);
		error_fail(err, SRT_ERR_NOMEM, "out of memory adding a material");
		return -1;
	}
	out->materials[out->nmaterials] = *m;
	out->textures[out->nmaterials] = *ref;
	return (int)out->nmaterials++;
}

/* A mesh whose material has a texture needs texture coordinates: none
 * would map the whole texture to one texel. */
bool mesh_material_uvs_present(const struct aiScene *ai, const char *path,
			       struct srt_error *err)
{
	const struct assimp_api *A = assimp_api_loaded();
	for (unsigned mi = 0; mi < ai->mNumMeshes; mi++) {
		const struct aiMesh *am = ai->mMeshes[mi];
		if (am->mTextureCoords[0] || !mesh_ai_triangles(am) ||
		    am->mMaterialIndex >= ai->mNumMaterials)
			continue;
		const struct aiMaterial *mat = ai->mMaterials[am->mMaterialIndex];
		if (is_stand_in(mat) || !has_texture(mat))
			continue;
		struct aiString name;
		if (A->GetMaterialString(mat, AI_MATKEY_NAME, &name) != AI_SUCCESS)
			name.data[0] = '\0';
		return error_fail(err, SRT_ERR_INVALID,
				  "%s: mesh %u '%s': material \"%.127s\" has a texture, but the "
				  "mesh has no texture coordinates", path, mi, am->mName.data,
				  name.data);
	}
	return true;
}

/* Turns the file material indices in m->tri_material into indices of the
 * list out->materials, which gets each used file material once, in the
 * order of first use (the scene appends the list as it is, so that the
 * indices only shift by where it starts). */
bool mesh_material_map(struct mesh_materials *out, const struct aiScene *ai, struct mesh *m,
		       const char *path, struct srt_error *err)
{
	enum { UNSEEN = -2, STAND_IN = -1 };
	int fallback = -1;
	bool any_real = false;
	int *map = malloc((ai->mNumMaterials ? ai->mNumMaterials : 1) * sizeof *map);
	if (!map)
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
	for (unsigned i = 0; i < ai->mNumMaterials; i++)
		map[i] = UNSEEN;

	for (size_t t = 0; t < m->ntri; t++) {
		unsigned fm = (unsigned)m->tri_material[t];
		if (fm >= ai->mNumMaterials) {
			m->tri_material[t] = STAND_IN; /* no such material */
			continue;
		}
		if (map[fm] == UNSEEN) {
			const struct aiMaterial *am = ai->mMaterials[fm];
			if (is_stand_in(am)) {
				map[fm] = STAND_IN;
			} else {
				struct srt_material sm = material_from_ai(am);
				struct mesh_texture_ref ref;
				if (!texture_from_ai(ai, am, path, &ref, err)) {
					free(map);
					return false;
				}
				map[fm] = add_material(out, &sm, &ref, err);
				if (map[fm] < 0)
					goto fail;
			}
		}
		m->tri_material[t] = map[fm];
		any_real |= map[fm] >= 0;
	}

	if (!any_real) {
		free(m->tri_material);
		m->tri_material = NULL;
	} else {
		for (size_t t = 0; t < m->ntri; t++) {
			if (m->tri_material[t] != STAND_IN)
				continue;
			if (fallback < 0) {
				struct srt_material def = srt_material_default();
				struct mesh_texture_ref none = {.kind = MESH_TEXTURE_NONE};
				fallback = add_material(out, &def, &none, err);
				if (fallback < 0)
					goto fail;
			}
			m->tri_material[t] = fallback;
		}
	}
	free(map);
	return true;
fail:
	error_prefix(err, "%s: material: ", path);
	free(map);
	return false;
}

