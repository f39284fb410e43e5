# The MPI rows of make bench, sourced by bench/run.sh (its helpers and
# variables: BUILD, OUT, LOGS, DEPTH, row, fail, skip, floor, timed, ratio,
# key). sewerrt-mpi on 2 ranks x 1 thread against 1 rank x 1 thread, whole
# processes under mpirun, medians of BENCH_MPI_REPEAT (3): a 64-frame
# dataset at 640 x 480 (the default scene along --orbit) and one
# 3840 x 2160 image at BENCH_MPI_SAMPLES (16) samples a pixel; then the
# per-message costs docs/distributed.md models a cluster from
# (bench/mpi_costs.c).

MPI_BIN=$BUILD/sewerrt-mpi
MPI_REPEAT=${BENCH_MPI_REPEAT:-3}
MPI_SAMPLES=${BENCH_MPI_SAMPLES:-16}
MPIRUN_BIN=${MPIRUN:-mpirun}
if [ ! -x "$MPI_BIN" ] || ! command -v "$MPIRUN_BIN" >/dev/null 2>&1; then
	skip "mpi: 2 ranks / 1 rank" "no $MPI_BIN or $MPIRUN_BIN (Debian libopenmpi-dev, openmpi-bin)"
	floor "mpi: dataset, 2 ranks x 1 thread / 1 rank x 1 thread" "" ">=" 1.8
	floor "mpi: 3840x2160 image, 2 ranks x 1 thread / 1 rank x 1 thread" "" ">=" 1.8
else
	# each rank on a core of its own (Open MPI's --bind-to core): one rank
	# x 1 thread is then one core, its PNG writer thread included, not one
	# core and a share of the other; 2 ranks, two cores
	MPI_FLAGS=""
	if "$MPIRUN_BIN" --version 2>&1 | grep -q "Open MPI"; then
		MPI_FLAGS="--allow-run-as-root --bind-to core"
		[ "$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)" -ge 2 ] ||
			MPI_FLAGS="--allow-run-as-root --oversubscribe"
	fi
	mpi_ds() {
		# shellcheck disable=SC2086
		"$MPIRUN_BIN" $MPI_FLAGS -np "$1" "$MPI_BIN" dataset -o "$OUT/mpi-set" \
			--orbit 0,7,1,15 --frames 64 --width 640 --height 480 --depth "$DEPTH" \
			--files png --export none --threads 1 --overwrite
	}
	ds1=$(timed "$MPI_REPEAT" "$LOGS/mpi_ds1.log" mpi_ds 1) || {
		fail "mpi: dataset, 1 rank" "$(last_err "$LOGS/mpi_ds1.log")"; ds1=""; }
	ds2=$(timed "$MPI_REPEAT" "$LOGS/mpi_ds2.log" mpi_ds 2) || {
		fail "mpi: dataset, 2 ranks" "$(last_err "$LOGS/mpi_ds2.log")"; ds2=""; }
	if [ -n "$ds1" ] && [ -n "$ds2" ]; then
		r=$(ratio "$ds1" "$ds2")
		row "mpi: 64 frames 640x480, 2 ranks x 1 thread (s)" "$ds2" "1 rank: $ds1" "$r" \
			"whole mpirun, median of $MPI_REPEAT; $(grep 'images each' "$LOGS/mpi_ds2.log" | sed 's/sewerrt-mpi: //')"
		floor "mpi: dataset, 2 ranks x 1 thread / 1 rank x 1 thread" "$r" ">=" 1.8
	else
		floor "mpi: dataset, 2 ranks x 1 thread / 1 rank x 1 thread" "" ">=" 1.8
	fi
	mpi_img() {
		# shellcheck disable=SC2086
		"$MPIRUN_BIN" $MPI_FLAGS -np "$1" "$MPI_BIN" --width 3840 --height 2160 \
			--samples "$MPI_SAMPLES" --depth "$DEPTH" --threads 1 -o "$OUT/mpi-$1.png"
	}
	im1=$(timed "$MPI_REPEAT" "$LOGS/mpi_im1.log" mpi_img 1) || {
		fail "mpi: image, 1 rank" "$(last_err "$LOGS/mpi_im1.log")"; im1=""; }
	im2=$(timed "$MPI_REPEAT" "$LOGS/mpi_im2.log" mpi_img 2) || {
		fail "mpi: image, 2 ranks" "$(last_err "$LOGS/mpi_im2.log")"; im2=""; }
	if [ -n "$im1" ] && [ -n "$im2" ]; then
		r=$(ratio "$im1" "$im2")
		same="the images differ"
		cmp -s "$OUT/mpi-1.png" "$OUT/mpi-2.png" && same="the same bytes"
		row "mpi: 3840x2160 at $MPI_SAMPLES samples, 2 ranks x 1 thread (s)" "$im2" "1 rank: $im1" "$r" \
			"whole mpirun, median of $MPI_REPEAT; $same; $(grep 'tiles each' "$LOGS/mpi_im2.log" | sed 's/sewerrt-mpi: //')"
		floor "mpi: 3840x2160 image, 2 ranks x 1 thread / 1 rank x 1 thread" "$r" ">=" 1.8
		[ "$same" = "the same bytes" ] || fail "mpi: 2 ranks' image" "differs from 1 rank's"
	else
		floor "mpi: 3840x2160 image, 2 ranks x 1 thread / 1 rank x 1 thread" "" ">=" 1.8
	fi
	# shellcheck disable=SC2086
	if "$MPIRUN_BIN" $MPI_FLAGS -np 2 "$BUILD/bench/mpi_costs" >"$LOGS/mpi_costs.log" 2>&1; then
		row "mpi: one hand-out (MPI_Fetch_and_op)" "$(key "$LOGS/mpi_costs.log" fetch_and_op_us) µs" "" "" \
			"rank 1 on rank 0's counter, median of 21 batches of 1000"
		row "mpi: one tile back, every plane" "$(key "$LOGS/mpi_costs.log" tile_all_us) µs" "" "" \
			"$(key "$LOGS/mpi_costs.log" tile_all_bytes) B, $(key "$LOGS/mpi_costs.log" tile_all_mb_s) MB/s"
		row "mpi: one tile back, colour alone" "$(key "$LOGS/mpi_costs.log" tile_colour_us) µs" "" "" \
			"$(key "$LOGS/mpi_costs.log" tile_colour_bytes) B, $(key "$LOGS/mpi_costs.log" tile_colour_mb_s) MB/s"
	else
		fail "mpi: per-message costs" "$(last_err "$LOGS/mpi_costs.log")"
	fi
fi
