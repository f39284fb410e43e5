/* Triangle meshes from files (OBJ, PLY, and whatever else assimp reads)
 * through assimp's C API. Every triangle of every mesh that the file's node
 * hierarchy places ends up in one struct mesh, in the file's coordinates
 * with each node's transformation applied; the object's pivot is applied
 * later, by commit.
 *
 * What is taken from the file:
 * - positions; per-vertex normals, colour set 0 and texture coordinate
 *   set 0 where any placed mesh has them. A mesh without one of them gets
 *   the renderer's fallback in the merged arrays: normal (0, 0, 0), which
 *   shape_surface() replaces by the flat face normal, colour white, uv 0.
 *   Normals are never generated: no normals means flat shading.
 * - lines and points are skipped.
 * - materials, when asked (see material_from_ai()). assimp invents a
 *   material when the file has none: OBJ, STL and assimp's own
 *   preprocessor call it AI_DEFAULT_MATERIAL_NAME, PLY leaves it unnamed.
 *   Those stand-ins map to srt_material_default(), like a mesh whose
 *   material is not given; when every triangle has a stand-in,
 *   tri_material stays NULL and the object's material decides.
 * - triangles of zero area and repeats of a triangle are dropped
 *   (load/mesh_clean.c), counted in struct mesh_import.
 *
 * This file runs assimp in the calling process; mesh_import_file
 * (load/mesh_isolated.c) runs it in a child process, which is what the
 * library does. Polygons are triangulated only after their sizes are
 * checked: assimp's ear clipping is quadratic in a polygon's corners.
 */
#define _GNU_SOURCE /* madvise, MADV_HUGEPAGE */
#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/mman.h>
#include <sys/stat.h>

#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "core/error.h"
#include "load/file_check.h"
#include "load/mesh_clean.h"
#include "load/mesh_import.h"

/* No aiProcess_GenNormals (see above), no aiProcess_FindDegenerates (its
 * absolute area threshold drops the small triangles of small models). */
/* far beyond the largest scanned models (the dragon PLY is ~30 MB) */
#define MAX_MESH_FILE_BYTES (8ull << 30)

/* Read with only the validation, so that polygon sizes can be checked
 * before aiApplyPostProcessing triangulates: assimp runs the validation
 * first and then the other steps in its own fixed order, whether they are
 * asked for in one call or, as here, in two, so the result is the same. */
#define READ_FLAGS aiProcess_ValidateDataStructure
#define POST_FLAGS (aiProcess_Triangulate | aiProcess_SortByPType)

/* Files whose faces index shared vertices already: joining identical
 * vertices, which hashes every vertex, would find nothing to join and
 * took two thirds of loading the 871k-triangle dragon. Every other format
 * is joined, so that a mesh's triangles share their corners. */
static unsigned import_flags(const char *path)
{
	const char *dot = strrchr(path, '.');
	bool indexed = dot && (!strcasecmp(dot, ".ply") || !strcasecmp(dot, ".off"));
	return POST_FLAGS | (indexed ? 0u : (unsigned)aiProcess_JoinIdenticalVertices);
}

/* assimp 5 keeps the last error in one process-wide string; imports from
 * several threads must not interleave between the failure and reading it.
 * (A child process, single-threaded, needs no lock: see import_assimp.) */
static pthread_mutex_t import_lock = PTHREAD_MUTEX_INITIALIZER;

/* A node's placement accumulated down the hierarchy: p' = m p + t. */
struct affine {
	double m[3][3];
	double t[3];
};

struct import {
	const char *path;
	const struct aiScene *ai;
	struct mesh *out;       /* NULL while counting */
	uint64_t nvert, ntri;   /* counted, or filled so far */
	bool normals, colors, uvs;
	struct srt_error *err;
};

static struct affine affine_of_ai(const struct aiMatrix4x4 *a)
{
	return (struct affine){
		.m = {{a->a1, a->a2, a->a3}, {a->b1, a->b2, a->b3}, {a->c1, a->c2, a->c3}},
		.t = {a->a4, a->b4, a->c4},
	};
}

/* parent after child: x -> p(c(x)) */
static struct affine affine_mul(const struct affine *p, const struct affine *c)
{
	struct affine r;
	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < 3; j++)
			r.m[i][j] = p->m[i][0] * c->m[0][j] + p->m[i][1] * c->m[1][j] +
				    p->m[i][2] * c->m[2][j];
		r.t[i] = p->m[i][0] * c->t[0] + p->m[i][1] * c->t[1] +
			 p->m[i][2] * c->t[2] + p->t[i];
	}
	return r;
}

static struct vec3 affine_point(const struct affine *a, struct vec3 p)
{
	return v3(a->m[0][0] * p.x + a->m[0][1] * p.y + a->m[0][2] * p.z + a->t[0],
		  a->m[1][0] * p.x + a->m[1][1] * p.y + a->m[1][2] * p.z + a->t[1],
		  a->m[2][0] * p.x + a->m[2][1] * p.y + a->m[2][2] * p.z + a->t[2]);
}

static double affine_det(const struct affine *a)
{
	const double (*m)[3] = a->m;
	return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
	       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
	       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/* Normals go by the inverse transpose, which is the cofactor matrix over
 * the determinant; only its sign matters as the result is normalised. */
static void normal_matrix(const struct affine *a, double det, double n[3][3])
{
	const double (*m)[3] = a->m;
	double s = det < 0 ? -1.0 : 1.0;
	for (int i = 0; i < 3; i++) {
		int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
		for (int j = 0; j < 3; j++) {
			int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
			n[i][j] = s * (m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]);
		}
	}
}

static size_t mesh_triangles(const struct aiMesh *am)
{
	size_t n = 0;
	if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE))
		return 0;
	for (unsigned f = 0; f < am->mNumFaces; f++)
		n += am->mFaces[f].mNumIndices == 3;
	return n;
}

static bool fail_vertex(struct import *im, unsigned mi, unsigned v, const char *what)
{
	const struct aiMesh *am = im->ai->mMeshes[mi];
	return error_fail(im->err, SRT_ERR_INVALID,
			"%s: mesh %u '%s', vertex %u: %s is not finite",
			im->path, mi, am->mName.data, v, what);
}

/* Counts (im->out NULL) or copies one placed mesh. */
static bool place_mesh(struct import *im, unsigned mi, const struct affine *xf)
{
	const struct aiMesh *am = im->ai->mMeshes[mi];
	size_t ntri = mesh_triangles(am);
	if (ntri == 0)
		return true;
	if (!im->out) {
		im->nvert += am->mNumVertices;
		im->ntri += ntri;
		if (im->nvert > UINT32_MAX)
			return error_fail(im->err, SRT_ERR_INVALID,
					"%s: more than %lu vertices", im->path,
					(unsigned long)UINT32_MAX);
		if (im->ntri > SIZE_MAX / sizeof(uint32_t[3]))
			return error_fail(im->err, SRT_ERR_NOMEM,
					"%s: too many triangles", im->path);
		im->normals |= am->mNormals != NULL;
		im->colors |= am->mColors[0] != NULL;
		im->uvs |= am->mTextureCoords[0] != NULL;
		return true;
	}

	struct mesh *m = im->out;
	double det = affine_det(xf), nm[3][3];
	normal_matrix(xf, det, nm);
	size_t base = (size_t)im->nvert;
	for (unsigned v = 0; v < am->mNumVertices; v++) {
		size_t o = base + v;
		const struct aiVector3D *p = &am->mVertices[v];
		m->pos[o] = affine_point(xf, v3(p->x, p->y, p->z));
		if (!v3_finite(m->pos[o]))
			return fail_vertex(im, mi, v, "position");
		if (m->normal) {
			struct vec3 n = v3(0, 0, 0); /* flat fallback */
			if (am->mNormals) {
				const struct aiVector3D *a = &am->mNormals[v];
				n = v3(nm[0][0] * a->x + nm[0][1] * a->y + nm[0][2] * a->z,
				       nm[1][0] * a->x + nm[1][1] * a->y + nm[1][2] * a->z,
				       nm[2][0] * a->x + nm[2][1] * a->y + nm[2][2] * a->z);
				n = v3_norm(n);
				if (!v3_finite(n))
					return fail_vertex(im, mi, v, "normal");
			}
			m->normal[o] = n;
		}
		if (m->color) {
			struct rgb c = rgb(1, 1, 1);
			if (am->mColors[0]) {
				const struct aiColor4D *a = &am->mColors[0][v];
				if (!isfinite(a->r) || !isfinite(a->g) || !isfinite(a->b))
					return fail_vertex(im, mi, v, "colour");
				/* alpha ignored; a negative colour means nothing */
				c = rgb(fmax(a->r, 0.0), fmax(a->g, 0.0), fmax(a->b, 0.0));
			}
			m->color[o] = c;
		}
		if (m->uv) {
			double u = 0.0, w = 0.0;
			if (am->mTextureCoords[0]) {
				u = am->mTextureCoords[0][v].x;
				w = am->mTextureCoords[0][v].y;
				if (!isfinite(u) || !isfinite(w))
					return fail_vertex(im, mi, v, "texture coordinate");
			}
			m->uv[o][0] = u;
			m->uv[o][1] = w;
		}
	}

	/* A mirroring placement reverses the winding; swap two corners so the
	 * face normal by winding keeps pointing out. */
	bool flip = det < 0;
	size_t t = (size_t)im->ntri;
	for (unsigned f = 0; f < am->mNumFaces; f++) {
		const struct aiFace *face = &am->mFaces[f];
		if (face->mNumIndices != 3)
			continue;
		for (int k = 0; k < 3; k++)
			if (face->mIndices[k] >= am->mNumVertices)
				return error_fail(im->err, SRT_ERR_PARSE,
						"%s: mesh %u, face %u: vertex index out of range",
						im->path, mi, f);
		m->tri[t][0] = (uint32_t)(base + face->mIndices[0]);
		m->tri[t][1] = (uint32_t)(base + face->mIndices[flip ? 2 : 1]);
		m->tri[t][2] = (uint32_t)(base + face->mIndices[flip ? 1 : 2]);
		if (m->tri_material)
			m->tri_material[t] = (int)am->mMaterialIndex; /* file index for now */
		t++;
	}
	im->nvert += am->mNumVertices;
	im->ntri = t;
	return true;
}

static bool walk(struct import *im, const struct aiNode *node, const struct affine *parent)
{
	struct affine local = affine_of_ai(&node->mTransformation);
	struct affine xf = affine_mul(parent, &local);
	for (unsigned i = 0; i < node->mNumMeshes; i++) {
		unsigned mi = node->mMeshes[i];
		if (mi >= im->ai->mNumMeshes)
			return error_fail(im->err, SRT_ERR_PARSE,
					"%s: node '%s' names mesh %u of %u", im->path,
					node->mName.data, mi, im->ai->mNumMeshes);
		if (!place_mesh(im, mi, &xf))
			return false;
	}
	for (unsigned i = 0; i < node->mNumChildren; i++)
		if (!walk(im, node->mChildren[i], &xf))
			return false;
	return true;
}

static bool get_color(const struct aiMaterial *am, const char *key, unsigned type,
		      unsigned index, struct srt_color *out)
{
	struct aiColor4D c;
	if (aiGetMaterialColor(am, key, type, index, &c) != AI_SUCCESS ||
	    !isfinite(c.r) || !isfinite(c.g) || !isfinite(c.b))
		return false;
	*out = (struct srt_color){fmax(c.r, 0.0), fmax(c.g, 0.0), fmax(c.b, 0.0)};
	return true;
}

static bool get_float(const struct aiMaterial *am, const char *key, unsigned type,
		      unsigned index, double *out)
{
	ai_real v;
	unsigned int n = 1;
	if (aiGetMaterialFloatArray(am, key, type, index, &v, &n) != AI_SUCCESS ||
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
	struct aiString name;
	if (aiGetMaterialString(am, AI_MATKEY_NAME, &name) != AI_SUCCESS ||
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
	for (size_t k = 0; k < sizeof colour_types / sizeof colour_types[0]; k++)
		if (aiGetMaterialTextureCount(am, colour_types[k]) > 0)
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
	struct aiString name;
	*ref = (struct mesh_texture_ref){.kind = MESH_TEXTURE_NONE, .wrap = SRT_WRAP_REPEAT};
	if (aiGetMaterialString(am, AI_MATKEY_NAME, &name) == AI_SUCCESS)
		snprintf(ref->material, sizeof ref->material, "%.127s", name.data);
	for (size_t k = 0; k < sizeof colour_types / sizeof colour_types[0]; k++) {
		enum aiTextureType type = colour_types[k];
		struct aiString file;
		if (aiGetMaterialTextureCount(am, type) == 0 ||
		    aiGetMaterialTexture(am, type, 0, &file, NULL, NULL, NULL, NULL, NULL, NULL) !=
			    AI_SUCCESS ||
		    file.length == 0)
			continue;
		snprintf(ref->file, sizeof ref->file, "%s", file.data);
		/* one wrap mode a texture: the file's u mode (glTF may give
		 * v another; docs/scene-format.md) */
		int mode;
		unsigned one = 1;
		if (aiGetMaterialIntegerArray(am, _AI_MATKEY_MAPPINGMODE_U_BASE, type, 0, &mode,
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
static int add_material(struct mesh_import *out, const struct srt_material *m,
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
static bool uvs_for_textures(const struct aiScene *ai, const char *path,
			     struct srt_error *err)
{
	for (unsigned mi = 0; mi < ai->mNumMeshes; mi++) {
		const struct aiMesh *am = ai->mMeshes[mi];
		if (am->mTextureCoords[0] || !mesh_triangles(am) ||
		    am->mMaterialIndex >= ai->mNumMaterials)
			continue;
		const struct aiMaterial *mat = ai->mMaterials[am->mMaterialIndex];
		if (is_stand_in(mat) || !has_texture(mat))
			continue;
		struct aiString name;
		if (aiGetMaterialString(mat, AI_MATKEY_NAME, &name) != AI_SUCCESS)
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
static bool map_materials(struct mesh_import *out, const struct aiScene *ai,
			  struct mesh *m, const char *path, struct srt_error *err)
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

/* assimp's messages sometimes end in blanks or a newline. */
static void copy_trimmed(char *dst, size_t size, const char *src)
{
	snprintf(dst, size, "%s", src && *src ? src : "unknown error");
	size_t n = strlen(dst);
	while (n > 0 && (dst[n - 1] == ' ' || dst[n - 1] == '\n' || dst[n - 1] == '\r'))
		dst[--n] = '\0';
}

/* A polygon with more corners is refused: assimp's ear clipping costs
 * time quadratic in the corners (8 concave 32,767-gons took 43 s), and
 * 1024 corners (about 5 ms each) is far beyond the caps and outlines real
 * models carry. */
static bool polygons_bounded(const struct aiScene *ai, const char *path,
			     struct srt_error *err)
{
	for (unsigned mi = 0; mi < ai->mNumMeshes; mi++) {
		const struct aiMesh *am = ai->mMeshes[mi];
		for (unsigned f = 0; f < am->mNumFaces; f++)
			if (am->mFaces[f].mNumIndices > MESH_MAX_POLYGON)
				return error_fail(err, SRT_ERR_INVALID,
						"%s: mesh %u, face %u: a polygon of %u corners, "
						"over the limit of %u", path, mi, f,
						am->mFaces[f].mNumIndices, MESH_MAX_POLYGON);
	}
	return true;
}

/* A mesh's arrays are new memory, and a page fault for each 4 KiB of it
 * cost as much as the import's copy into it (about 20 us a page on the
 * virtual machine of docs/testing.md: 0.1 s for the dragon's 21 MB, in
 * the child that fills a mesh and again in the parent that receives it).
 * Asking for transparent huge pages, where the kernel offers them on
 * request (Linux's "madvise" mode), makes that one fault each 2 MiB;
 * elsewhere the call fails and changes nothing. */
static void want_huge_pages(void *p, size_t n)
{
#ifdef MADV_HUGEPAGE
	const uintptr_t huge = (uintptr_t)2 << 20;
	uintptr_t a = ((uintptr_t)p + huge - 1) & ~(huge - 1);
	uintptr_t e = ((uintptr_t)p + n) & ~(huge - 1);
	if (p && e > a)
		madvise((void *)a, e - a, MADV_HUGEPAGE);
#else
	(void)p;
	(void)n;
#endif
}

void mesh_want_huge_pages(struct mesh *m)
{
	want_huge_pages(m->pos, m->nvert * sizeof *m->pos);
	want_huge_pages(m->normal, m->nvert * sizeof *m->normal);
	want_huge_pages(m->color, m->nvert * sizeof *m->color);
	want_huge_pages(m->uv, m->nvert * sizeof *m->uv);
	want_huge_pages(m->tri, m->ntri * sizeof *m->tri);
	want_huge_pages(m->tri_material, m->ntri * sizeof *m->tri_material);
}

static struct mesh *import_assimp(const char *path, bool use_file_materials, bool in_child,
				  struct mesh_import *out, struct srt_error *err)
{
	struct aiPropertyStore *props = aiCreatePropertyStore();
	if (!props) {
		error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
		return NULL;
	}
	/* a bones-only file must not turn into a made-up bone mesh */
	aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);

	/* assimp logs only through log streams we never attach, so it
	 * stays silent. A child process runs one thread: no lock there, as
	 * a parent thread might have held it at the fork. */
	char why[512];
	if (!in_child)
		pthread_mutex_lock(&import_lock);
	const struct aiScene *ai = aiImportFileExWithProperties(path, READ_FLAGS, NULL, props);
	bool too_big = ai && !polygons_bounded(ai, path, err);
	if (ai && !too_big) {
		const struct aiScene *done = aiApplyPostProcessing(ai, import_flags(path));
		if (!done) /* assimp has released the scene */
			ai = NULL;
	}
	if (!ai)
		copy_trimmed(why, sizeof why, aiGetErrorString());
	if (!in_child)
		pthread_mutex_unlock(&import_lock);
	aiReleasePropertyStore(props);
	if (!ai) {
		if (strstr(why, "bad_alloc"))
			error_fail(err, SRT_ERR_NOMEM, "%s: cannot read mesh: out of memory", path);
		else
			error_fail(err, SRT_ERR_PARSE, "%s: cannot read mesh: %s", path, why);
		return NULL;
	}
	if (too_big) {
		aiReleaseImport(ai);
		return NULL;
	}

	struct import im = {.path = path, .ai = ai, .err = err};
	const struct affine identity = {.m = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
	struct mesh *m = NULL;
	if (ai->mRootNode && !walk(&im, ai->mRootNode, &identity))
		goto fail;
	if (im.ntri == 0) {
		error_fail(err, SRT_ERR_INVALID, "%s: the file has no triangles", path);
		goto fail;
	}
	m = mesh_create((size_t)im.nvert, (size_t)im.ntri, im.normals, im.colors,
			im.uvs, use_file_materials);
	if (!m) {
		error_fail(err, SRT_ERR_NOMEM, "%s: out of memory for %llu vertices",
			 path, (unsigned long long)im.nvert);
		goto fail;
	}
	mesh_want_huge_pages(m);
	im.out = m;
	im.nvert = im.ntri = 0;
	if (!walk(&im, ai->mRootNode, &identity))
		goto fail;
	size_t ntri = m->ntri;
	if (!mesh_drop_degenerate(m, &out->zero_area, &out->duplicates)) {
		error_fail(err, SRT_ERR_NOMEM, "%s: out of memory for %zu triangles", path, ntri);
		goto fail;
	}
	if (m->ntri == 0) {
		error_fail(err, SRT_ERR_INVALID, "%s: the file has no triangles of non-zero "
			   "area (%zu of zero area, %zu repeated)", path, out->zero_area,
			   out->duplicates);
		goto fail;
	}
	if (use_file_materials &&
	    (!uvs_for_textures(ai, path, err) || !map_materials(out, ai, m, path, err)))
		goto fail;
	aiReleaseImport(ai);
	return m;
fail:
	mesh_destroy(m);
	aiReleaseImport(ai);
	return NULL;
}

bool mesh_import_checks(const char *path, size_t *size, struct srt_error *err)
{
	if (!path)
		return error_fail(err, SRT_ERR_INVALID, "mesh: no file name");
	/* no FIFOs or devices; no header that makes assimp allocate more
	 * than the file could fill, or that would send it into a loop */
	return file_check_regular(path, "mesh file", MAX_MESH_FILE_BYTES, size, err) &&
	       mesh_header_plausible(path, *size, err);
}

bool mesh_import_assimp(const char *path, bool use_file_materials, bool in_child,
			struct mesh_import *out, struct srt_error *err)
{
	*out = (struct mesh_import){0};
	out->mesh = import_assimp(path, use_file_materials, in_child, out, err);
	if (!out->mesh) {
		mesh_import_release(out);
		return false;
	}
	return true;
}

bool mesh_import_direct(const char *path, bool use_file_materials, struct mesh_import *out,
			struct srt_error *err)
{
	size_t size;
	*out = (struct mesh_import){0};
	return mesh_import_checks(path, &size, err) &&
	       mesh_import_assimp(path, use_file_materials, false, out, err);
}

void mesh_import_release(struct mesh_import *im)
{
	mesh_destroy(im->mesh);
	for (size_t i = 0; im->textures && i < im->nmaterials; i++)
		free(im->textures[i].data);
	free(im->textures);
	free(im->materials);
	*im = (struct mesh_import){0};
}
