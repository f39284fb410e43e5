/* Memory for big arrays: 64-byte aligned (cache lines, aligned vector
 * loads), and from 4 MB up on 2 MB boundaries marked for transparent
 * huge pages. Faulting in hundreds of megabytes 4 KB at a time cost a
 * quarter of a million-triangle BVH build, and a serial tenth of a 1080p
 * render. free() frees it. */
#ifndef SRT_CORE_BIG_ALLOC_H
#define SRT_CORE_BIG_ALLOC_H

#include <stddef.h>

void *big_alloc(size_t size);

/* Zeroed memory for a big buffer that threads fill in parallel: calloc's
 * (only 16-byte aligned), whose fresh pages the system gives already zero,
 * so nothing here touches them; the 2 MB blocks inside are marked for huge
 * pages. Each page is then zeroed by the kernel where it is first written,
 * by the thread writing it, not all by the allocating one. free() frees it. */
void *big_calloc(size_t size);

#endif
