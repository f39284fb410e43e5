/* Mesh import in a child process (load/isolate.c says why and how): the
 * child runs mesh_import_assimp and writes the result to a pipe; the
 * parent reads it straight into a new mesh and believes none of it
 * unchecked, since a file that corrupts assimp's memory may have made the
 * child write anything: counts within their limits, every index in range,
 * every number finite, every normal of length 0 or 1, every material
 * index in the list, every texture reference of a known kind, its
 * strings ended, its bytes within their limit. The scene then checks the
 * materials' ranges as it does for any caller's (srt_scene_add_material)
 * and decodes the textures in a child of its own (srt_scene_add_texture).
 *
 * The message, in the byte order and layout of this very binary (the
 * child is a fork): a head; then either a struct srt_error, or the
 * arrays pos, normal, color, uv, tri, tri_material (those the flags name),
 * the materials, their texture references (struct mesh_texture_ref, the
 * data pointer meaningless) and each embedded image's bytes in material
 * order; then the tail, so that a child that stops half-way
 * is never mistaken for one that had less to say. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "load/assimp_api.h"
#include "load/isolate.h"
#include "load/mesh_import.h"
#include "load/mesh_isolated.h"

struct child_arg {
	const char *path;
	bool use_file_materials;
};

static bool send_textures(int fd, const struct mesh_import *im)
{
	if (!im->nmaterials)
		return true;
	if (!isolate_send_frozen(fd, im->textures, im->nmaterials * sizeof *im->textures))
		return false;
	for (size_t i = 0; i < im->nmaterials; i++) {
		const struct mesh_texture_ref *t = &im->textures[i];
		if (t->kind == MESH_TEXTURE_EMBEDDED &&
		    !isolate_send_frozen(fd, t->data, (size_t)t->size))
			return false;
	}
	return true;
}

/* The arrays are not touched again: the child ends after sending. */
static bool send_mesh(int fd, const struct mesh_import *im)
{
	const struct mesh *m = im->mesh;
	size_t nv = m->nvert, nt = m->ntri;
	return isolate_send_frozen(fd, m->pos, nv * sizeof *m->pos) &&
	       (!m->normal || isolate_send_frozen(fd, m->normal, nv * sizeof *m->normal)) &&
	       (!m->color || isolate_send_frozen(fd, m->color, nv * sizeof *m->color)) &&
	       (!m->uv || isolate_send_frozen(fd, m->uv, nv * sizeof *m->uv)) &&
	       isolate_send_frozen(fd, m->tri, nt * sizeof *m->tri) &&
	       (!m->tri_material ||
		isolate_send_frozen(fd, m->tri_material, nt * sizeof *m->tri_material)) &&
	       isolate_send_frozen(fd, im->materials, im->nmaterials * sizeof *im->materials) &&
	       send_textures(fd, im);
}

/* In the child. Nothing is freed: the child's end returns it all. */
static void import_child(int fd, void *arg)
{
	const struct child_arg *a = arg;
	struct mesh_import im;
	struct srt_error err = {0};
	bool ok = mesh_import_assimp(a->path, a->use_file_materials, true, &im, &err);
	struct wire_head h = {.magic = WIRE_MAGIC, .ok = ok};
	if (ok) {
		const struct mesh *m = im.mesh;
		h.flags = (m->normal ? HAS_NORMAL : 0) | (m->color ? HAS_COLOR : 0) |
			  (m->uv ? HAS_UV : 0) | (m->tri_material ? HAS_TRI_MATERIAL : 0);
		h.nvert = m->nvert;
		h.ntri = m->ntri;
		h.nmaterials = im.nmaterials;
		h.zero_area = im.zero_area;
		h.duplicates = im.duplicates;
	}
	const uint32_t tail = WIRE_TAIL;
	if (isolate_write_all(fd, &h, sizeof h) &&
	    (ok ? send_mesh(fd, &im) : isolate_write_all(fd, &err, sizeof err)))
		isolate_write_all(fd, &tail, sizeof tail);
}

static bool bad(struct isolate *iso, struct srt_error *err, const char *what)
{
	isolate_abandon(iso);
	return error_fail(err, SRT_ERR_PARSE, "%s: the importer's result is invalid: %s",
			iso->path, what);
}

static bool finite3(struct vec3 v)
{
	return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

/* A texture reference as the child sent it, before its bytes: a known
 * kind and wrap, strings ended within their arrays, a size in bounds. */
static const char *check_texture_ref(struct mesh_texture_ref *t, uint64_t *embedded)
{
	t->data = NULL; /* the child's pointer means nothing here */
	if (t->kind > MESH_TEXTURE_EMBEDDED || t->wrap > SRT_WRAP_MIRROR)
		return "a texture reference of no known kind";
	if (!memchr(t->material, 0, sizeof t->material) || !memchr(t->file, 0, sizeof t->file) ||
	    !memchr(t->hint, 0, sizeof t->hint))
		return "a texture reference's name does not end";
	if (t->kind != MESH_TEXTURE_NONE && !t->file[0])
		return "a texture reference names no file";
	if (t->kind != MESH_TEXTURE_EMBEDDED ? t->size != 0
					      : t->size == 0 || t->size > MESH_EMBEDDED_MAX)
		return "an embedded image's size is out of range";
	*embedded += t->size;
	if (*embedded > MESH_EMBEDDED_MAX)
		return "the embedded images' sizes are out of range";
	return NULL;
}

static const char *check_mesh(const struct mesh *m, size_t nmaterials,
			      const struct mesh_texture_ref *textures)
{
	for (size_t i = 0; i < m->nvert; i++) {
		if (!finite3(m->pos[i]))
			return "a position is not finite";
		if (m->normal) {
			struct vec3 n = m->normal[i];
			double l = n.x * n.x + n.y * n.y + n.z * n.z;
			if (!finite3(n) || (l != 0 && fabs(l - 1) > 1e-6))
				return "a normal is neither zero nor of length 1";
		}
		if (m->color) {
			struct rgb c = m->color[i];
			if (!(isfinite(c.r) && isfinite(c.g) && isfinite(c.b) && c.r >= 0 &&
			      c.g >= 0 && c.b >= 0))
				return "a colour is not finite and >= 0";
		}
		if (m->uv && !(isfinite(m->uv[i][0]) && isfinite(m->uv[i][1])))
			return "a texture coordinate is not finite";
	}
	for (size_t t = 0; t < m->ntri; t++) {
		if (m->tri[t][0] >= m->nvert || m->tri[t][1] >= m->nvert ||
		    m->tri[t][2] >= m->nvert)
			return "a vertex index is out of range";
		if (m->tri_material && (m->tri_material[t] < 0 ||
					(size_t)m->tri_material[t] >= nmaterials))
			return "a material index is out of range";
		/* the child refuses a textured material on a mesh without
		 * texture coordinates; a merged mesh with none has uv NULL */
		if (m->tri_material && !m->uv &&
		    textures[m->tri_material[t]].kind != MESH_TEXTURE_NONE)
			return "a textured material on triangles without texture coordinates";
	}
	return NULL;
}

bool mesh_import_receive(struct isolate *iso, bool use_file_materials, struct mesh_import *out,
		    struct srt_error *err)
{
	struct wire_head h;
	uint32_t tail;
	if (!isolate_read(iso, &h, sizeof h, err))
		return false;
	if (h.magic != WIRE_MAGIC || (h.ok != 0 && h.ok != 1))
		return bad(iso, err, "no header");
	if (!h.ok)
		return isolate_receive_failure(iso, WIRE_TAIL, "the importer", err);
	bool tri_mat = h.flags & HAS_TRI_MATERIAL;
	if (h.flags & ~(unsigned)(HAS_NORMAL | HAS_COLOR | HAS_UV | HAS_TRI_MATERIAL) ||
	    h.nvert == 0 || h.nvert > UINT32_MAX || h.ntri == 0 ||
	    h.ntri > SIZE_MAX / sizeof(uint32_t[3]) / 2 ||
	    (tri_mat && !use_file_materials) || (tri_mat != (h.nmaterials > 0)) ||
	    h.nmaterials > h.ntri + 1 || h.nmaterials > INT32_MAX)
		return bad(iso, err, "impossible counts");
	/* what a lying child can make the parent allocate is bounded by the
	 * limits above; untouched pages cost nothing, and the memory goes
	 * back at the first failed check */
	struct mesh *m = mesh_create((size_t)h.nvert, (size_t)h.ntri, h.flags & HAS_NORMAL,
				     h.flags & HAS_COLOR, h.flags & HAS_UV, tri_mat);
	struct srt_material *mats = NULL;
	struct mesh_texture_ref *texs = NULL;
	if (h.nmaterials) {
		mats = malloc((size_t)h.nmaterials * sizeof *mats);
		texs = calloc((size_t)h.nmaterials, sizeof *texs);
	}
	if (!m || (h.nmaterials && (!mats || !texs))) {
		mesh_destroy(m);
		free(mats);
		free(texs);
		isolate_abandon(iso);
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory for %llu vertices",
				iso->path, (unsigned long long)h.nvert);
	}
	size_t nv = m->nvert, nt = m->ntri;
	mesh_want_huge_pages(m);
	bool ok = isolate_read(iso, m->pos, nv * sizeof *m->pos, err) &&
		  (!m->normal || isolate_read(iso, m->normal, nv * sizeof *m->normal, err)) &&
		  (!m->color || isolate_read(iso, m->color, nv * sizeof *m->color, err)) &&
		  (!m->uv || isolate_read(iso, m->uv, nv * sizeof *m->uv, err)) &&
		  isolate_read(iso, m->tri, nt * sizeof *m->tri, err) &&
		  (!m->tri_material ||
		   isolate_read(iso, m->tri_material, nt * sizeof *m->tri_material, err)) &&
		  (!mats || isolate_read(iso, mats, (size_t)h.nmaterials * sizeof *mats, err)) &&
		  (!texs || isolate_read(iso, texs, (size_t)h.nmaterials * sizeof *texs, err));
	const char *why = NULL;
	uint64_t embedded = 0;
	for (size_t i = 0; ok && !why && i < (size_t)h.nmaterials; i++)
		why = check_texture_ref(&texs[i], &embedded);
	/* each embedded image's bytes, read into memory once its size is
	 * known to be in bounds */
	for (size_t i = 0; ok && !why && i < (size_t)h.nmaterials; i++) {
		if (texs[i].kind != MESH_TEXTURE_EMBEDDED)
			continue;
		texs[i].data = malloc((size_t)texs[i].size);
		if (!texs[i].data) {
			why = "out of memory for an embedded image";
			break;
		}
		ok = isolate_read(iso, texs[i].data, (size_t)texs[i].size, err);
	}
	ok = ok && !why && isolate_read(iso, &tail, sizeof tail, err);
	if (ok && !why)
		why = tail != WIRE_TAIL ? "no end" : check_mesh(m, h.nmaterials, texs);
	if (why)
		ok = bad(iso, err, why);
	if (ok)
		ok = isolate_finish(iso, err);
	if (!ok) {
		mesh_destroy(m);
		for (size_t i = 0; texs && i < (size_t)h.nmaterials; i++)
			free(texs[i].data);
		free(texs);
		free(mats);
		return false;
	}
	*out = (struct mesh_import){
		.mesh = m, .materials = mats, .textures = texs, .nmaterials = (size_t)h.nmaterials,
		.zero_area = (size_t)h.zero_area, .duplicates = (size_t)h.duplicates,
	};
	return true;
}

bool mesh_import_file_limited(const char *path, bool use_file_materials,
			      const struct isolate_limits *lim, struct mesh_import *out,
			      struct srt_error *err)
{
	*out = (struct mesh_import){0};
	size_t size;
	struct isolate_limits defaults;
	/* assimp is loaded here, before the fork, so that the child
	 * inherits it instead of running the dynamic loader itself */
	if (!mesh_import_checks(path, &size, err) || !assimp_api_load(path, err))
		return false;
	if (!lim) {
		if (!isolate_default_limits(size, &defaults, err))
			return false;
		lim = &defaults;
	}
	struct child_arg arg = {.path = path, .use_file_materials = use_file_materials};
	struct isolate iso;
	if (!isolate_start(&iso, path, lim, import_child, &arg, err))
		return false;
	return mesh_import_receive(&iso, use_file_materials, out, err);
}

bool mesh_import_file(const char *path, bool use_file_materials, struct mesh_import *out,
		      struct srt_error *err)
{
	return mesh_import_file_limited(path, use_file_materials, NULL, out, err);
}
