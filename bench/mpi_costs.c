/* What one message of sewerrt-mpi costs on this machine's MPI
 * (docs/distributed.md models a cluster from these): the hand-out of one
 * tile or image (a passive-target MPI_Fetch_and_op on rank 0's counter,
 * from rank 1, as cli/mpi.c takes it) and the return of one tile (a
 * 64 x 64 tile with every plane packed, 283 KB; colour alone, 53 KB),
 * rank 1 to rank 0. Run on 2 ranks; prints NAME=VALUE lines, medians of
 * batches. */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BATCHES 21

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static double median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, cmp_double);
	return v[n / 2];
}

int main(int argc, char **argv)
{
	int provided, rank, size;
	MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
	MPI_Comm_rank(MPI_COMM_WORLD, &rank);
	MPI_Comm_size(MPI_COMM_WORLD, &size);
	if (size != 2) {
		if (rank == 0)
			fprintf(stderr, "mpi_costs: run on 2 ranks\n");
		MPI_Finalize();
		return 1;
	}
	long *counter;
	MPI_Win win;
	MPI_Win_allocate(rank == 0 ? (MPI_Aint)sizeof(long) : 0, sizeof(long), MPI_INFO_NULL,
			 MPI_COMM_WORLD, &counter, &win);
	if (rank == 0) {
		MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win);
		*counter = 0;
		MPI_Win_unlock(0, win);
	}
	MPI_Barrier(MPI_COMM_WORLD);

	/* the hand-out: rank 1 takes, rank 0 waits at the barrier */
	double fetch[BATCHES];
	const int ops = 1000;
	for (int b = 0; b < BATCHES; b++) {
		MPI_Barrier(MPI_COMM_WORLD);
		double t0 = MPI_Wtime();
		if (rank == 1)
			for (int k = 0; k < ops; k++) {
				long one = 1, got;
				MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win);
				MPI_Fetch_and_op(&one, &got, MPI_LONG, 0, 0, MPI_SUM, win);
				MPI_Win_unlock(0, win);
			}
		fetch[b] = (MPI_Wtime() - t0) / ops;
		MPI_Barrier(MPI_COMM_WORLD);
	}
	double fetch_us = 0;
	if (rank == 1)
		fetch_us = median(fetch, BATCHES) * 1e6;

	/* the return of tiles, every plane and colour alone */
	const int sizes[2] = {64 * 64 * (12 + 1 + 8 + 8 + 12 + 4 + 24) + 32, 64 * 64 * 13 + 32};
	double tile_us[2] = {0, 0};
	char *buf = malloc((size_t)sizes[0]);
	memset(buf, 1, (size_t)sizes[0]);
	for (int s = 0; s < 2; s++) {
		double t[BATCHES];
		const int msgs = 100;
		for (int b = 0; b < BATCHES; b++) {
			MPI_Barrier(MPI_COMM_WORLD);
			double t0 = MPI_Wtime();
			for (int k = 0; k < msgs; k++) {
				if (rank == 1)
					MPI_Send(buf, sizes[s], MPI_BYTE, 0, 1, MPI_COMM_WORLD);
				else
					MPI_Recv(buf, sizes[s], MPI_BYTE, 1, 1, MPI_COMM_WORLD,
						 MPI_STATUS_IGNORE);
			}
			/* the last message in, on rank 0's clock */
			t[b] = (MPI_Wtime() - t0) / msgs;
		}
		if (rank == 0)
			tile_us[s] = median(t, BATCHES) * 1e6;
	}
	free(buf);
	MPI_Win_free(&win);
	double fu = 0;
	MPI_Reduce(&fetch_us, &fu, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
	if (rank == 0) {
		printf("fetch_and_op_us=%.3f\n", fu);
		printf("tile_all_bytes=%d\ntile_all_us=%.3f\ntile_all_mb_s=%.1f\n", sizes[0],
		       tile_us[0], sizes[0] / tile_us[0]);
		printf("tile_colour_bytes=%d\ntile_colour_us=%.3f\ntile_colour_mb_s=%.1f\n", sizes[1],
		       tile_us[1], sizes[1] / tile_us[1]);
	}
	MPI_Finalize();
	return 0;
}
