/* Heap bytes held by sewerrt's code (bench/alloc_count.c). */
#ifndef BENCH_ALLOC_COUNT_H
#define BENCH_ALLOC_COUNT_H

long long alloc_count_bytes(void);

#endif
