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
 * - materials and their colour textures, when asked (load/mesh_material.c
 *   says what of them is read).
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
#include "load/assimp_api.h"
#include "load/file_check.h"
#include "load/mesh_clean.h"
#include "load/mesh_import.h"
#include "load/mesh_material.h"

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
	size_t ntri = mesh_ai_triangles(am);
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
	const struct assimp_api *A = assimp_api_load(path, err);
	if (!A)
		return NULL;
	struct aiPropertyStore *props = A->CreatePropertyStore();
	if (!props) {
		error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
		return NULL;
	}
	/* a bones-only file must not turn into a made-up bone mesh */
	A->SetImportPropertyInteger(props, AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);

	/* assimp logs only through log streams we never attach, so it
	 * stays silent. A child process runs one thread: no lock there, as
	 * a parent thread might have held it at the fork. */
	char why[512];
	if (!in_child)
		pthread_mutex_lock(&import_lock);
	const struct aiScene *ai = A->ImportFileExWithProperties(path, READ_FLAGS, NULL, props);
	bool too_big = ai && !polygons_bounded(ai, path, err);
	if (ai && !too_big) {
		const struct aiScene *done = A->ApplyPostProcessing(ai, import_flags(path));
		if (!done) /* assimp has released the scene */
			ai = NULL;
	}
	if (!ai)
		copy_trimmed(why, sizeof why, A->GetErrorString());
	if (!in_child)
		pthread_mutex_unlock(&import_lock);
	A->ReleasePropertyStore(props);
	if (!ai) {
		if (strstr(why, "bad_alloc"))
			error_fail(err, SRT_ERR_NOMEM, "%s: cannot read mesh: out of memory", path);
		else
			error_fail(err, SRT_ERR_PARSE, "%s: cannot read mesh: %s", path, why);
		return NULL;
	}
	if (too_big) {
		A->ReleaseImport(ai);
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
	if (use_file_materials) {
		struct mesh_materials list = {0};
		bool ok = mesh_material_uvs_present(ai, path, err) &&
			  mesh_material_map(&list, ai, m, path, err);
		out->materials = list.materials;
		out->textures = list.textures;
		out->nmaterials = list.nmaterials;
		if (!ok)
			goto fail;
	}
	A->ReleaseImport(ai);
	return m;
fail:
	mesh_destroy(m);
	A->ReleaseImport(ai);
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
