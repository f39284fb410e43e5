/* Memory for big arrays: 64-byte aligned (cache lines, aligned vector
 * loads), and from 4 MB up on 2 MB boundaries marked for transparent
 * huge pages. Faulting in hundreds of megabytes 4 KB at a time cost a
 * quarter of a million-triangle BVH build, and a serial tenth of a 1080p
 * render. free() frees it. */
#ifndef SRT_CORE_BIG_ALLOC_H
#define SRT_CORE_BIG_ALLOC_H

#include <stddef.h>

void *big_alloc(size_t size);

#endif
