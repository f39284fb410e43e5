# The MPI rows of make bench, sourced by bench/run.sh (its helpers and
# variables: BUILD, OUT, LOGS, DEPTH, row, fail, skip, floor, timed, ratio,
# key). sewerrt-mpi on 2 ranks x 1 thread against 1 rank x 1 thread, whole
# processes under mpirun, medians of BENCH_MPI_DS_REPEAT (7) and
# BENCH_MPI_REPEAT (3): a 64-frame
# dataset at 640 x 480 (the default scene along --orbit) and one
# 3840 x 2160 image at BENCH_MPI_SAMPLES (16) samples a pixel; then the
# per-message costs docs/distributed.md models a cluster from
# (bench/mpi_costs.c).

MPI_BIN=$BUILD/sewerrt-mpi
MPI_REPEAT=${BENCH_MPI_REPEAT:-3}
# the dataset's runs take seconds and move by a fifth between runs here
MPI_DS_REPEAT=${BENCH_MPI_DS_REPEAT:-7}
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
	# mpi_timed N LOG CMD...: N runs; prints the medians of the whole
	# mpirun process and of the run's own time (the summary's "..., T s":
	# the slowest rank's render for an image, its whole dataset run for a
	# dataset), which leaves out the launcher's start-up (MPI_Init, the
	# scene) and rank 0's writing of one image.
	mpi_timed() {
		n=$1 log=$2
		shift 2
		whole="" own=""
		k=0
		while [ "$k" -lt "$n" ]; do
			t0=$(now)
			"$@" >"$log" 2>&1 || return 1
			t1=$(now)
			whole="$whole $(elapsed "$t0" "$t1")"
			t=$(sed -n 's/.*rays (.*), \([0-9.][0-9.]*\) s$/\1/p; s/.* rays, \([0-9.][0-9.]*\) s (render.*/\1/p' "$log" | tail -n 1)
			[ -n "$t" ] || return 1
			own="$own $t"
			k=$((k + 1))
		done
		# shellcheck disable=SC2086
		echo "$(median $whole) $(median $own)"
	}
	# mpi_rows WHAT FLOOR-NAME LOG1 LOG2 CMD...: the 1-rank and 2-rank runs
	mpi_rows() {
		reps=$1 what=$2 fname=$3 log=$4
		shift 4
		one=$(mpi_timed "$reps" "$LOGS/$log-1.log" "$@" 1) || {
			fail "$what, 1 rank" "$(last_err "$LOGS/$log-1.log")"; one=""; }
		two=$(mpi_timed "$reps" "$LOGS/$log-2.log" "$@" 2) || {
			fail "$what, 2 ranks" "$(last_err "$LOGS/$log-2.log")"; two=""; }
		if [ -z "$one" ] || [ -z "$two" ]; then
			floor "$fname" "" ">=" 1.8
			return
		fi
		set -- $one $two
		rw=$(ratio "$1" "$3") ro=$(ratio "$2" "$4")
		shares=$(grep -h 'each:' "$LOGS/$log-2.log" | sed 's/sewerrt-mpi: //')
		row "$what, 2 ranks x 1 thread: whole mpirun (s)" "$3" "1 rank: $1" "$rw" \
			"median of $reps; with the launcher's start-up and rank 0's writing; $shares"
		row "$what, 2 ranks x 1 thread: the run (s)" "$4" "1 rank: $2" "$ro" \
			"the summary's time, median of $reps"
		floor "$fname (the run)" "$ro" ">=" 1.8
		floor "$fname (whole mpirun)" "$rw" ">=" 1.8
	}
	mpi_ds() {
		# shellcheck disable=SC2086
		"$MPIRUN_BIN" $MPI_FLAGS -np "$1" "$MPI_BIN" dataset -o "$OUT/mpi-set" \
			--orbit 0,7,1,15 --frames 64 --width 640 --height 480 --depth "$DEPTH" \
			--files png --export none --threads 1 --overwrite
	}
	mpi_img() {
		# shellcheck disable=SC2086
		"$MPIRUN_BIN" $MPI_FLAGS -np "$1" "$MPI_BIN" --width 3840 --height 2160 \
			--samples "$MPI_SAMPLES" --depth "$DEPTH" --threads 1 -o "$OUT/mpi-$1.png"
	}
	mpi_rows "$MPI_DS_REPEAT" "mpi: 64 frames 640x480" "mpi: dataset, 2 ranks x 1 thread / 1 rank x 1 thread" \
		mpi_ds mpi_ds
	mpi_rows "$MPI_REPEAT" "mpi: 3840x2160 at $MPI_SAMPLES samples" \
		"mpi: 3840x2160 image, 2 ranks x 1 thread / 1 rank x 1 thread" mpi_img mpi_img
	[ -f "$OUT/mpi-1.png" ] && [ -f "$OUT/mpi-2.png" ] && ! cmp -s "$OUT/mpi-1.png" "$OUT/mpi-2.png" &&
		fail "mpi: 2 ranks' image" "differs from 1 rank's"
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
