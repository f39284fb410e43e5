/* Heap bytes held by sewerrt's own code, for bench/rays: the harness is
 * linked with -Wl,--wrap for the allocation functions, so every call from
 * the library's objects (and the harness's) comes here first. Each block
 * counts its malloc_usable_size, so the figure is exact whichever thread
 * or arena allocates, which mallinfo2 (the main arena only) is not.
 * Blocks that libc allocates inside a call (strdup) and our code frees
 * are subtracted without having been added: none are made during a
 * commit. */
#include <malloc.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdlib.h>

#include "alloc_count.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t count, size_t n);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
void *__real_aligned_alloc(size_t align, size_t n);
int __real_posix_memalign(void **out, size_t align, size_t n);

void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t count, size_t n);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);
void *__wrap_aligned_alloc(size_t align, size_t n);
int __wrap_posix_memalign(void **out, size_t align, size_t n);

static atomic_llong held;

static void *counted(void *p)
{
	if (p)
		atomic_fetch_add(&held, (long long)malloc_usable_size(p));
	return p;
}

void *__wrap_malloc(size_t n)
{
	return counted(__real_malloc(n));
}

void *__wrap_calloc(size_t count, size_t n)
{
	return counted(__real_calloc(count, n));
}

void *__wrap_realloc(void *p, size_t n)
{
	size_t old = p ? malloc_usable_size(p) : 0;
	void *q = __real_realloc(p, n);
	if (q || n == 0)
		atomic_fetch_sub(&held, (long long)old);
	return counted(q);
}

void __wrap_free(void *p)
{
	if (p)
		atomic_fetch_sub(&held, (long long)malloc_usable_size(p));
	__real_free(p);
}

void *__wrap_aligned_alloc(size_t align, size_t n)
{
	return counted(__real_aligned_alloc(align, n));
}

int __wrap_posix_memalign(void **out, size_t align, size_t n)
{
	int e = __real_posix_memalign(out, align, n);
	if (e == 0)
		counted(*out);
	return e;
}

long long alloc_count_bytes(void)
{
	return atomic_load(&held);
}
