#define _DEFAULT_SOURCE /* madvise's MADV_HUGEPAGE (Linux) */
#include "core/big_alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>

void *big_alloc(size_t size)
{
	const size_t huge = (size_t)2 << 20;
	if (size < 2 * huge)
		return aligned_alloc(64, (size + 63) / 64 * 64 + (size == 0) * 64);
	size = (size + huge - 1) / huge * huge;
	void *p = aligned_alloc(huge, size);
#ifdef MADV_HUGEPAGE
	if (p)
		madvise(p, size, MADV_HUGEPAGE); /* only a hint: failure is fine */
#endif
	return p;
}

void *big_calloc(size_t size)
{
	void *p = calloc(1, size + (size == 0));
#ifdef MADV_HUGEPAGE
	const uintptr_t huge = (uintptr_t)2 << 20;
	if (p && size >= 2 * huge) {
		uintptr_t a = ((uintptr_t)p + huge - 1) & ~(huge - 1);
		uintptr_t e = ((uintptr_t)p + size) & ~(huge - 1);
		if (e > a)
			madvise((void *)a, e - a, MADV_HUGEPAGE); /* a hint */
	}
#endif
	return p;
}
