#include <ctype.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "core/error.h"
#include "load/file_check.h"

bool file_check_regular(const char *path, const char *what, unsigned long long max_bytes,
			size_t *size, struct srt_error *err)
{
	struct stat st;
	if (stat(path, &st) != 0)
		return error_fail(err, SRT_ERR_IO, "%s: cannot open %s: %s", path, what,
				strerror(errno));
	if (S_ISDIR(st.st_mode))
		return error_fail(err, SRT_ERR_IO, "%s: cannot open %s: %s", path, what,
				strerror(EISDIR));
	if (!S_ISREG(st.st_mode))
		return error_fail(err, SRT_ERR_IO, "%s: cannot open %s: not a regular file",
				path, what);
	if ((unsigned long long)st.st_size > max_bytes)
		return error_fail(err, SRT_ERR_IO, "%s: cannot open %s: %lld bytes, over "
				"the limit of %llu", path, what, (long long)st.st_size,
				max_bytes);
	*size = (size_t)st.st_size;
	return true;
}

/* The bytes of a binary PLY scalar type, 0 if unknown. */
static unsigned ply_type_size(const char *t)
{
	static const struct { const char *name; unsigned size; } types[] = {
		{"char", 1}, {"uchar", 1}, {"int8", 1}, {"uint8", 1},
		{"short", 2}, {"ushort", 2}, {"int16", 2}, {"uint16", 2},
		{"int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4},
		{"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8},
	};
	for (size_t k = 0; k < sizeof types / sizeof types[0]; k++)
		if (!strcmp(t, types[k].name))
			return types[k].size;
	return 0;
}

/* a PLY header longer than this is not a mesh header */
#define HEADER_CAP ((size_t)1 << 20)

static double count_at_least_0(const char *text)
{
	double c = strtod(text, NULL);
	return c > 0 ? c : 0; /* a negative count must not cancel others */
}

/* The least number of bytes the PLY body needs, from its header (text[0..n)
 * holding at least the header). *header_len = 0 when end_header is not
 * there. */
static double ply_min_body(const char *text, size_t n, size_t *header_len)
{
	bool ascii = false;
	double total = 0, count = 0, per = 0;
	size_t i = 0;
	char line[256];
	*header_len = 0;
	while (i < n) {
		size_t e = i;
		while (e < n && text[e] != '\n')
			e++;
		size_t len = e - i < sizeof line - 1 ? e - i : sizeof line - 1;
		memcpy(line, text + i, len);
		line[len] = '\0';
		i = e + 1;
		char w1[64] = "", w2[64] = "", w3[64] = "";
		if (sscanf(line, "%63s %63s %63s", w1, w2, w3) < 1)
			continue;
		if (!strcmp(w1, "format")) {
			ascii = !strcmp(w2, "ascii");
		} else if (!strcmp(w1, "element")) {
			total += count * per;
			count = count_at_least_0(w3);
			per = 0;
		} else if (!strcmp(w1, "property")) {
			/* ascii: a digit and a separator at least; binary: the type's
			 * bytes (for a list, its count's) */
			unsigned sz = ply_type_size(!strcmp(w2, "list") ? w3 : w2);
			per += ascii ? 2 : sz;
		} else if (!strcmp(w1, "end_header")) {
			*header_len = i;
			return total + count * per;
		}
	}
	return 0;
}

static size_t skip_blank_and_comments(const char *t, size_t n, size_t i)
{
	for (;;) {
		while (i < n && isspace((unsigned char)t[i]))
			i++;
		if (i >= n || t[i] != '#')
			return i;
		while (i < n && t[i] != '\n')
			i++;
	}
}

/* The least number of bytes an ASCII OFF body needs ("x y z\n" a vertex,
 * "0\n" a face, the shortest forms), or 0 when text is not OFF. Variants
 * (COFF, NOFF, 4OFF, ...) end their keyword in OFF; the counts may share
 * its line. */
static double off_min_body(const char *text, size_t n)
{
	size_t i = skip_blank_and_comments(text, n, 0);
	size_t start = i;
	while (i < n && isalnum((unsigned char)text[i]))
		i++;
	if (i - start < 3 || strncmp(text + i - 3, "OFF", 3) != 0)
		return 0;
	double counts[2] = {0, 0};
	for (int k = 0; k < 2; k++) {
		i = skip_blank_and_comments(text, n, i);
		char num[32];
		size_t len = n - i < sizeof num - 1 ? n - i : sizeof num - 1;
		memcpy(num, text + i, len);
		num[len] = '\0';
		char *end;
		strtod(num, &end);
		if (end == num)
			return 0;
		counts[k] = count_at_least_0(num);
		i += (size_t)(end - num);
	}
	return counts[0] * 6 + counts[1] * 2;
}

static bool ends_with_stl(const char *path)
{
	size_t n = strlen(path);
	return n >= 4 && !strcasecmp(path + n - 4, ".stl");
}

static bool starts_with_word(const char *t, size_t n, const char *word)
{
	size_t i = 0, w = strlen(word);
	while (i < n && isspace((unsigned char)t[i]))
		i++;
	return n - i > w && !memcmp(t + i, word, w) && isspace((unsigned char)t[i + w]);
}

bool mesh_header_plausible(const char *path, size_t size, struct srt_error *err)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return error_fail(err, SRT_ERR_IO, "%s: cannot open mesh file: %s", path,
				strerror(errno));
	size_t cap = size < HEADER_CAP ? size : HEADER_CAP;
	char *head = malloc(cap + 1);
	if (!head) {
		fclose(f);
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
	}
	size_t n = fread(head, 1, cap, f);
	fclose(f);

	double need = 0;
	const char *kind = NULL;
	size_t header_len = 0;
	bool ok = true;
	if (starts_with_word(head, n, "ply")) {
		kind = "PLY";
		need = ply_min_body(head, n, &header_len);
		/* assimp's PLY reader, looking for the end of a header that has
		 * none, loops forever (a 36-byte file did): no end_header, no
		 * import, whatever the size */
		if (header_len == 0 && size > HEADER_CAP)
			ok = error_fail(err, SRT_ERR_PARSE, "%s: cannot read mesh: no PLY "
				      "end_header in its first %zu bytes", path, HEADER_CAP);
		else if (header_len == 0)
			ok = error_fail(err, SRT_ERR_PARSE, "%s: cannot read mesh: its PLY "
				      "header has no end_header line", path);
	} else if (ends_with_stl(path) && !starts_with_word(head, n, "solid")) {
		/* binary STL: 80-byte header, a 32-bit count, 50 bytes a triangle */
		kind = "binary STL";
		if (n >= 84) {
			uint32_t count = (uint32_t)(unsigned char)head[80] |
					 (uint32_t)(unsigned char)head[81] << 8 |
					 (uint32_t)(unsigned char)head[82] << 16 |
					 (uint32_t)(unsigned char)head[83] << 24;
			need = 50.0 * count;
			header_len = 84;
		}
	} else {
		kind = "OFF";
		need = off_min_body(head, n);
	}
	free(head);
	if (ok && need > (double)size - (double)header_len)
		ok = error_fail(err, SRT_ERR_PARSE,
			      "%s: cannot read mesh: its %s header promises at least "
			      "%.0f bytes of data, but the file has %zu",
			      path, kind, need, size);
	return ok;
}

char *file_read_text(const char *path, const char *what, size_t max_bytes, size_t *len,
		     struct srt_error *err)
{
	size_t size;
	if (!file_check_regular(path, what, max_bytes, &size, err))
		return NULL;
	FILE *f = fopen(path, "rb");
	if (!f) {
		error_fail(err, SRT_ERR_IO, "%s: cannot open %s: %s", path, what,
			 strerror(errno));
		return NULL;
	}
	size_t n = 0, cap = 0;
	char *buf = NULL;
	for (;;) {
		if (cap - n < 4096 && cap <= max_bytes) {
			/* up to max_bytes and the terminating NUL */
			size_t nc = cap ? cap * 2 : 65536;
			if (nc > max_bytes + 1)
				nc = max_bytes + 1;
			char *p = realloc(buf, nc);
			if (!p) {
				error_fail(err, SRT_ERR_NOMEM, "%s: %s is too large", path, what);
				goto fail;
			}
			buf = p;
			cap = nc;
		}
		if (n + 1 == cap) {
			/* full: the file grew past the limit since it was checked */
			char extra;
			if (fread(&extra, 1, 1, f) == 0)
				break;
			error_fail(err, SRT_ERR_IO, "%s: cannot open %s: over the limit of %zu bytes",
				   path, what, max_bytes);
			goto fail;
		}
		size_t got = fread(buf + n, 1, cap - n - 1, f);
		n += got;
		if (got == 0)
			break;
	}
	if (ferror(f)) {
		error_fail(err, SRT_ERR_IO, "%s: cannot read %s: %s", path, what,
			 strerror(errno));
		goto fail;
	}
	fclose(f);
	buf[n] = '\0';
	*len = n;
	return buf;
fail:
	free(buf);
	fclose(f);
	return NULL;
}
