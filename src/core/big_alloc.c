#define _DEFAULT_SOURCE /* madvise's MADV_HUGEPAGE (Linux) */
#include "core/big_alloc.h"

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
