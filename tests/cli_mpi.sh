#!/bin/sh
# sewerrt-mpi end to end (docs/distributed.md): the same bytes as one
# process for 1 to 4 ranks (oversubscribed on this machine), a rank that
# cannot read the scene, a rank killed mid-run. SEWERRT_BIN (the
# single-process program), SEWERRT_MPI (the MPI driver), MPIRUN (its
# launcher), SEWERRT_MPICH (optional: the driver built with MPICH, and
# MPIRUN_MPICH its launcher). SEWERRT_MPI_QUICK=1 (the sanitizer run)
# runs 2 and 3 ranks alone and leaves out the tile count, the killed ranks
# and MPICH.
BIN=${SEWERRT_BIN:-build/sewerrt}
MPI=${SEWERRT_MPI:-build/sewerrt-mpi}
MPIRUN=${MPIRUN:-mpirun}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
TMP=$(mktemp -d /tmp/sewerrt-mpi-test.XXXXXX)
trap 'rm -rf "$TMP"' EXIT
passed=0
failed=0
. "$ROOT/tests/cli_common.sh"

# Open MPI refuses root without being told, and more ranks than cores
# without --oversubscribe; MPICH needs neither.
launcher_flags() {
	if "$1" --version 2>&1 | grep -q "Open MPI"; then
		echo "--allow-run-as-root --oversubscribe"
	fi
}
FLAGS=$(launcher_flags "$MPIRUN")
RANKS="1 2 3 4"
[ "${SEWERRT_MPI_QUICK:-0}" = 1 ] && RANKS="2 3"

# mpi N ARGS...: the driver on N ranks, bounded in time (a hang fails).
mpi() {
	n=$1
	shift
	# shellcheck disable=SC2086
	timeout -k 5 120 "$MPIRUN" $FLAGS -np "$n" "$MPI" "$@" >"$stdout" 2>"$stderr"
}

# mpmd "ARGS0" "ARGS1": rank 0 and rank 1 given other arguments (mpirun's
# "A : B" form), bounded in time (a hang fails).
mpmd() {
	# shellcheck disable=SC2086
	timeout -k 5 30 "$MPIRUN" $FLAGS -np 1 "$MPI" $1 : -np 1 "$MPI" $2 >"$stdout" 2>"$stderr"
}

same_files() {
	for f in "$@"; do
		cmp -s "$out/one/$f" "$out/n$n/$f" || bad "$n ranks: $f differs from one process's"
	done
}

# One image, each output, for 1..4 ranks: adaptive subsampling with the
# whole frame as OpenEXR (every ground truth) and the camera file; then
# 4 tent samples a pixel with PNG and PFM ground truth.
image_case() {
	label=$1
	shift
	mkdir -p "$out/one"
	"$BIN" "$@" -o "$out/one/c.exr" --aov depth:"$out/one/d.pfm" \
		--camera-file "$out/one/cam.json" --mask "$out/one/m.png" >/dev/null 2>&1 ||
		bad "$label: the single-process render failed"
	for n in $RANKS; do
		mkdir -p "$out/n$n"
		mpi "$n" "$@" -o "$out/n$n/c.exr" --aov depth:"$out/n$n/d.pfm" \
			--camera-file "$out/n$n/cam.json" --mask "$out/n$n/m.png" ||
			bad "$label: $n ranks: exit status $?"
		same_files c.exr d.pfm cam.json m.png
		grep -q "^sewerrt-mpi: $n ranks, tiles each:" "$stdout" ||
			bad "$label: $n ranks: no line of the tiles each took"
	done
}

begin image_same_bytes_for_any_rank_count
image_case adaptive --width 128 --height 96 --adaptive=0.05 --threads 2
rm -rf "$out/one" "$out"/n*
image_case samples --width 128 --height 96 --samples 4 --filter tent --threads 1
end

# With 80 tiles and two ranks, both take some: the work is handed out.
if [ "${SEWERRT_MPI_QUICK:-0}" != 1 ]; then
begin tiles_go_to_every_rank
mpi 2 --width 640 --height 480 --threads 1 -o "$out/x.png" || bad "exit status $?"
line=$(grep "tiles each:" "$stdout")
set -- $(echo "$line" | sed 's/.*tiles each://')
[ "$#" -eq 2 ] && [ "$1" -gt 0 ] && [ "$2" -gt 0 ] && [ $(($1 + $2)) -eq 80 ] ||
	bad "tiles not shared: $line"
end

# Where the window is not shared memory (Open MPI's UCX one-sided layer),
# a hand-out needs rank 0 inside MPI: its answering thread must serve the
# others while it renders (before it, 3 ranks took 80, 0 and 0 tiles, and
# 2 ranks 80 and 0).
if [ -n "$FLAGS" ] && "$MPIRUN" $FLAGS -np 1 --mca osc ucx true >/dev/null 2>&1; then
	begin tiles_go_to_every_rank_over_ucx
	FLAGS_SAVED=$FLAGS
	FLAGS="$FLAGS --mca osc ucx"
	mpi 2 --width 640 --height 480 --threads 1 -o "$out/x.png" || bad "exit status $?"
	FLAGS=$FLAGS_SAVED
	line=$(grep "tiles each:" "$stdout")
	set -- $(echo "$line" | sed 's/.*tiles each://')
	[ "$#" -eq 2 ] && [ "$1" -gt 0 ] && [ "$2" -gt 0 ] ||
		bad "tiles not shared over ucx: $line"
	end
fi
fi

# scenes/rig.json's three cameras, each at a tenth of its size
sed -e 's/"width": 640, "height": 480/"width": 64, "height": 48/' \
	-e 's/"width": 480, "height": 480/"width": 48, "height": 48/' \
	"$ROOT/scenes/rig.json" >"$TMP/rig.json"
# and at a quarter, for a run long enough to be killed in
sed -e 's/"width": 640, "height": 480/"width": 160, "height": 120/' \
	-e 's/"width": 480, "height": 480/"width": 120, "height": 120/' \
	"$ROOT/scenes/rig.json" >"$TMP/rig4.json"

begin dataset_same_bytes_for_any_rank_count
"$BIN" dataset "$TMP/rig.json" --orbit 0,1,0,6 --frames 2 --files png,exr,depth16 \
	-o "$out/one" >/dev/null 2>&1 || bad "the single-process dataset failed"
for n in $RANKS; do
	mpi "$n" dataset "$TMP/rig.json" --orbit 0,1,0,6 --frames 2 --files png,exr,depth16 \
		-o "$out/n$n" || bad "$n ranks: exit status $?"
	diff -r "$out/one" "$out/n$n" >/dev/null || bad "$n ranks: the folder differs"
	grep -q "^sewerrt-mpi: $n ranks, images each:" "$stdout" || bad "$n ranks: no share line"
done
end

# A rank that cannot read the scene (MPMD: rank 1 is given a path that
# is not there) fails the run at the start with its message, on rank 0's
# stderr, and nothing is written; with --broadcast-scene rank 0's bytes
# reach it and the run succeeds with the same image.
begin rank_without_the_scene_fails_the_run
cp "$ROOT/scenes/thesis.json" "$TMP/thesis.json"
"$BIN" "$TMP/thesis.json" --width 96 --height 72 -o "$out/one.png" >/dev/null 2>&1
# shellcheck disable=SC2086
timeout -k 5 60 "$MPIRUN" $FLAGS -np 1 "$MPI" "$TMP/thesis.json" --width 96 --height 72 \
	-o "$out/two.png" : -np 1 "$MPI" "$TMP/missing.json" --width 96 --height 72 \
	-o "$out/two.png" >"$stdout" 2>"$stderr"
got=$?
[ "$got" -eq 1 ] || bad "exit status $got, wanted 1"
says "sewerrt: rank 1: "
says "missing.json"
[ -e "$out/two.png" ] && bad "an image was written"
# shellcheck disable=SC2086
timeout -k 5 60 "$MPIRUN" $FLAGS -np 1 "$MPI" --broadcast-scene "$TMP/thesis.json" --width 96 \
	--height 72 -o "$out/two.png" : -np 1 "$MPI" --broadcast-scene "$TMP/missing.json" \
	--width 96 --height 72 -o "$out/two.png" >"$stdout" 2>"$stderr" ||
	bad "--broadcast-scene: exit status $?"
cmp -s "$out/one.png" "$out/two.png" || bad "--broadcast-scene: another image"
end

# Ranks given other options (mpirun's "A : B" form) fail the run with a
# message, never hang: an option one rank refuses (before the first
# collective), and images of another size or other ground truth (rank 0
# used to wait for tiles no rank sends, or stop taking them while a rank
# was still sending). Each ran past the 30 s bound before.
begin ranks_with_other_options_fail_not_hang
mpmd "--width 64 --height 64 -o $out/u.png" "--width 64 --height 64 --camera bogus -o $out/u.png"
got=$?
[ "$got" -eq 2 ] || bad "a refused option on rank 1: exit status $got, wanted 2"
says "another rank's arguments were refused"
mpmd "--width 1 --height 1 --threads 1 -o $out/w.png" "--width 640 --height 480 --threads 2 -o $out/w.png"
got=$?
[ "$got" -eq 1 ] || bad "another size on rank 1: exit status $got, wanted 1"
says "the ranks would render different images"
mpmd "--width 640 --height 480 --threads 1 -o $out/w.png --aov depth:$out/w.pfm" \
	"--width 640 --height 480 --threads 1 -o $out/w.png"
got=$?
[ "$got" -eq 1 ] || bad "other ground truth on rank 1: exit status $got, wanted 1"
says "the ranks would render different images"
# another camera or sample count: refused before anything is rendered,
# not joined into a patchwork of two images
mpmd "--width 64 --height 48 -o $out/m.png" "--width 64 --height 48 --camera fisheye -o $out/m.png"
got=$?
[ "$got" -eq 1 ] || bad "another camera on rank 1: exit status $got, wanted 1"
says "the ranks would render different images"
mpmd "--width 64 --height 48 -o $out/m.png" "--width 64 --height 48 --samples 4 -o $out/m.png"
got=$?
[ "$got" -eq 1 ] || bad "other samples on rank 1: exit status $got, wanted 1"
mpmd "--width 64 --height 48 --threads 1 -o $out/m.png" "--width 64 --height 48 --threads 2 -o $out/m.png" ||
	bad "another thread count on rank 1 was refused: it changes no pixel"
rm -f "$out/m.png"
[ -z "$(ls -A "$out")" ] || bad "left behind: $(ls -A "$out")"
end

# A rank that does not see the folder rank 0 laid out (another file
# system; here another -o) fails the run before any image is rendered,
# not once the others have rendered them all.
begin dataset_rank_without_the_folder_fails_at_the_start
mpmd "dataset $TMP/rig.json --orbit 0,1,0,6 --frames 2 --files png -o $out/a" \
	"dataset $TMP/rig.json --orbit 0,1,0,6 --frames 2 --files png -o $out/b"
got=$?
[ "$got" -eq 1 ] || bad "exit status $got, wanted 1"
says "sewerrt: rank 1: $out/b: holds no dataset"
[ -z "$(find "$out/a" -name '*.png')" ] || bad "images were rendered: $(find "$out/a" -name '*.png' | wc -l)"
end

# --broadcast-scene for a dataset: a rank that cannot read the scene file
# describes the dataset by rank 0's checksum of it (it used to describe
# "the built-in scene" and refuse rank 0's dataset.json); and rank 0's
# choice to send the scene holds for every rank (given on rank 0 alone,
# the ranks' collectives did not match and the job hung).
begin broadcast_scene_for_a_dataset_and_from_rank_0
"$BIN" dataset "$TMP/rig.json" --orbit 0,1,0,6 --frames 2 --files png -o "$out/one" >/dev/null 2>&1 ||
	bad "the single-process dataset failed"
mpmd "--broadcast-scene dataset $TMP/rig.json --orbit 0,1,0,6 --frames 2 --files png -o $out/two" \
	"--broadcast-scene dataset $TMP/missing.json --orbit 0,1,0,6 --frames 2 --files png -o $out/two" ||
	bad "a dataset with --broadcast-scene: exit status $?"
diff -r "$out/one" "$out/two" >/dev/null || bad "the folder differs from one process's"
"$BIN" "$TMP/rig.json" --width 48 --height 32 -o "$out/one.png" >/dev/null 2>&1
mpmd "--broadcast-scene $TMP/rig.json --width 48 --height 32 -o $out/two.png" \
	"$TMP/rig.json --width 48 --height 32 -o $out/two.png" || bad "on rank 0 alone: exit status $?"
cmp -s "$out/one.png" "$out/two.png" || bad "on rank 0 alone: another image"
end

# "--" ends the options, the scene after it (it used to be dropped with
# everything after "--", and the built-in scene rendered instead).
begin scene_after_double_dash
"$BIN" --width 48 --height 32 -o "$out/one.png" -- "$ROOT/scenes/meshes.json" >/dev/null 2>&1 ||
	bad "the single-process render failed"
mpi 2 --width 48 --height 32 -o "$out/two.png" -- "$ROOT/scenes/meshes.json" || bad "exit status $?"
cmp -s "$out/one.png" "$out/two.png" || bad "another image than one process's"
end

if [ "${SEWERRT_MPI_QUICK:-0}" = 1 ]; then
	echo "$passed passed, $failed failed"
	[ "$failed" -eq 0 ]
	exit
fi

# A rank killed mid-dataset: the run ends non-zero, mpirun names the rank,
# rank 0 says what is lost; every image there is whole; --resume on two
# ranks finishes, and the folder is the one-process run's.
begin killed_rank_then_resume
"$BIN" dataset "$TMP/rig4.json" --orbit 0,1,0,6 --frames 4 --samples 16 --files png -o "$out/one" \
	>/dev/null 2>&1 || bad "the single-process dataset failed"
# shellcheck disable=SC2086
"$MPIRUN" $FLAGS -np 3 "$MPI" dataset "$TMP/rig4.json" --orbit 0,1,0,6 --frames 4 --samples 16 \
	--files png --threads 1 -o "$out/run" >"$stdout" 2>"$stderr" &
job=$!
k=0
while [ "$k" -lt 300 ] && [ -z "$(find "$out/run" -name '*.png' 2>/dev/null | head -n 1)" ]; do
	sleep 0.1
	k=$((k + 1))
done
# the newest of the launcher's children: a rank, not rank 0 (the first)
victim=$(pgrep -n -P "$job")
[ -n "$victim" ] && kill -KILL "$victim"
wait "$job"
got=$?
[ "$got" -ne 0 ] || bad "the killed run exited 0"
says "mpirun noticed that process rank"
says "sewerrt-mpi: rank 0: the job was stopped"
says "--resume"
left=$(find "$out/run" -name '*.png' | wc -l)
[ "$left" -lt 12 ] || bad "all 12 images were done before the kill: nothing tested"
# shellcheck disable=SC2046
/usr/bin/python3 -c "import cv2, sys; sys.exit(any(cv2.imread(f) is None for f in sys.argv[1:]))" \
	$(find "$out/run" -name '*.png') || bad "an image left by the killed run is not whole"
mpi 2 dataset "$TMP/rig4.json" --orbit 0,1,0,6 --frames 4 --samples 16 --files png --resume \
	-o "$out/run" || bad "--resume: exit status $?"
diff -r "$out/one" "$out/run" >/dev/null || bad "the resumed folder differs from one process's"
end

# A rank killed mid-image: no image, and rank 0 says so.
begin killed_rank_leaves_no_image
# shellcheck disable=SC2086
"$MPIRUN" $FLAGS -np 3 "$MPI" --width 1280 --height 960 --samples 16 --threads 1 \
	-o "$out/big.png" >"$stdout" 2>"$stderr" &
job=$!
sleep 2
victim=$(pgrep -n -P "$job")
[ -n "$victim" ] && kill -KILL "$victim"
wait "$job"
got=$?
[ "$got" -ne 0 ] || bad "the killed run exited 0 (did it finish before the kill?)"
says "the image is not written"
[ -z "$(ls -A "$out")" ] || bad "left behind: $(ls -A "$out")"
end

# The same driver built against MPICH (the MPI standard's calls alone).
if [ -n "$SEWERRT_MPICH" ]; then
	begin mpich_build_same_bytes
	"$BIN" --width 160 --height 120 -o "$out/one.png" >/dev/null 2>&1
	MPI=$SEWERRT_MPICH MPIRUN=${MPIRUN_MPICH:-mpirun.mpich} FLAGS=$(launcher_flags "${MPIRUN_MPICH:-mpirun.mpich}")
	mpi 2 --width 160 --height 120 -o "$out/two.png" || bad "exit status $?"
	cmp -s "$out/one.png" "$out/two.png" || bad "MPICH's run gave another image"
	end
	# MPICH progresses a passive target only inside its calls: rank 0's
	# answering thread lets the others take tiles while it renders
	begin mpich_tiles_go_to_every_rank
	mpi 2 --width 640 --height 480 --threads 1 -o "$out/x.png" || bad "exit status $?"
	line=$(grep "tiles each:" "$stdout")
	set -- $(echo "$line" | sed 's/.*tiles each://')
	[ "$#" -eq 2 ] && [ "$1" -gt 0 ] && [ "$2" -gt 0 ] ||
		bad "tiles not shared under MPICH: $line"
	end
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
