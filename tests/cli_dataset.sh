#!/bin/sh
# End-to-end tests of `sewerrt dataset`: the folder's layout, the refusals
# (one line naming the place, exit 1 bad input / 2 bad usage, nothing
# written), and a run stopped by SIGINT midway that --resume finishes into
# the same bytes as an uninterrupted run. Prints "ok NAME" / "FAIL NAME"
# and ends with "N passed, N failed".
#
#   SEWERRT_BIN=build/sewerrt sh tests/cli_dataset.sh
set -u

BIN=${SEWERRT_BIN:-build/sewerrt}
case $BIN in /*) ;; *) BIN=$(pwd)/$BIN ;; esac # a case runs from another folder
ROOT=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -x "$BIN" ]; then
	echo "cli_dataset: $BIN is not an executable (set SEWERRT_BIN)" >&2
	exit 1
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/sewerrt-dataset.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
trap 'exit 1' INT TERM HUP

passed=0
failed=0
# bad, run, says, one_error_line, end
. "$ROOT/tests/cli_common.sh"
SMALL="--width 32 --height 24 --quiet"

begin() {
	name=$1
	ok=1
	why=
	out=$TMP/$name
	stdout=$TMP/$name.stdout
	stderr=$TMP/$name.stderr
}

has() {
	[ -f "$1" ] || bad "missing: $1"
}

# The layout of a three-frame orbit of the built-in scene.
begin layout
run 0 dataset -o "$out" --orbit 0,0,0,6,3 --frames 3 $SMALL
has "$out/dataset.json"
for i in 0 1 2; do
	stamp=$(awk -v i="$i" 'BEGIN { printf "%06d_%.9f", i, i / 30 }')
	has "$out/cam0/color/$stamp.png"
	has "$out/cam0/exr/$stamp.exr"
	has "$out/cam0/depth/$stamp.png"
done
[ "$(ls "$out/cam0/color" | wc -l)" -eq 3 ] || bad "not 3 colour images"
/usr/bin/python3 - "$out" 2>"$TMP/py.err" <<'EOF' || bad "dataset.json: $(cat "$TMP/py.err")"
import json, sys
m = json.load(open(sys.argv[1] + "/dataset.json"))
assert m["format"] == "sewerrt dataset", m["format"]
assert len(m["frames"]) == 3 and len(m["cameras"]) == 1
assert m["cameras"][0]["name"] == "cam0"
assert [f["folder"] for f in m["files"]] == ["color", "exr", "depth"]
EOF
end

# A second run into the same folder is refused; nothing there changes.
begin refuses_existing
run 0 dataset -o "$out" --orbit 0,0,0,6 --frames 2 $SMALL
before=$(cd "$out" && find . -type f -exec md5sum {} + | sort)
run 1 dataset -o "$out" --orbit 0,0,0,6 --frames 2 $SMALL
says "already holds a dataset"
one_error_line
after=$(cd "$out" && find . -type f -exec md5sum {} + | sort)
[ "$before" = "$after" ] || bad "the refused run changed the folder"
# a resume of another dataset (more samples) is refused too
run 1 dataset -o "$out" --orbit 0,0,0,6 --frames 2 --samples 4 $SMALL --resume
says "holds a different dataset"
end

# --overwrite with a shorter trajectory leaves none of the old frames.
begin overwrite_shorter
run 0 dataset -o "$out" --orbit 0,0,0,6 --frames 4 $SMALL
run 0 dataset -o "$out" --orbit 0,0,0,6 --frames 2 $SMALL --overwrite
[ "$(ls "$out/cam0/color" | wc -l)" -eq 2 ] || bad "old frames left: $(ls "$out/cam0/color")"
end

# A folder holding something else is not written into.
begin not_empty
mkdir -p "$out"
echo keep >"$out/notes.txt"
run 1 dataset -o "$out" --orbit 0,0,0,6 --frames 2 $SMALL
says "is not empty"
[ "$(ls "$out")" = "notes.txt" ] || bad "wrote into a foreign folder: $(ls "$out")"
end

# Bad usage: options of the other mode, missing folder, two trajectories.
begin usage
run 2 dataset --orbit 0,0,0,6 $SMALL
says "-o FOLDER"
run 2 dataset -o "$out" --orbit 0,0,0,6 --line 0,0,0,1,1,1 $SMALL
says "one of --trajectory, --orbit, --line"
run 2 dataset -o "$out" --mask m.png $SMALL
says "--mask: not for"
run 2 --frames 3 $SMALL
says "only for \`sewerrt dataset\`"
run 2 dataset -o "$out" --export bogus $SMALL
says "'bogus' is not one of"
[ ! -e "$out" ] || bad "a usage error wrote $out"
end

# A malformed trajectory: one line naming the file and line, nothing written.
begin bad_trajectory
printf '# t x y z qx qy qz qw\n0 0 0 5 0 0 0 1\n1 0 0 5 0 0 zero 1\n' >"$TMP/bad.tum"
run 1 dataset -o "$out" --trajectory "$TMP/bad.tum" $SMALL
says "bad.tum:3"
one_error_line
[ ! -e "$out" ] || bad "a refused trajectory wrote $out"
end

# An export the rig's camera cannot be written in is refused before anything.
begin export_refused
run 1 dataset -o "$out" --camera equirectangular --export opencv --orbit 0,0,0,6 --frames 2 $SMALL
says "equirectangular"
says "opencv"
one_error_line
[ ! -e "$out" ] || bad "a refused export wrote $out"
end

# The generators' values are bad usage, named by their option; a rate so
# slow that a stamp would not fit is refused.
begin generator_usage
run 2 dataset -o "$out" --orbit 0,1,0,1e300 $SMALL
says "--orbit: radius:"
one_error_line
run 2 dataset -o "$out" --line 0,0,0,0,5,0 $SMALL
says "--line: the scene camera's up is parallel"
run 2 dataset -o "$out" --orbit 0,1,0,5 --fps 1e-300 --frames 3 $SMALL
says "--fps: 1e-300 puts pose 2"
run 2 dataset -o "" --orbit 0,1,0,5 $SMALL
says "-o FOLDER"
[ ! -e "$out" ] || bad "a usage error wrote $out"
end

# Without a colour image COLMAP has nothing to name: left out, saying
# why, and the dataset is whole.
begin no_colour_image
run 0 dataset -o "$out" --orbit 0,0,0,6 --frames 2 --files mask $SMALL
/usr/bin/python3 - "$out" 2>"$TMP/py.err" <<'EOF' || bad "dataset.json: $(cat "$TMP/py.err")"
import json, os, sys
m = json.load(open(sys.argv[1] + "/dataset.json"))
left = {e["format"] for e in m["exports"]["left_out"]}
assert "colmap" in left and "nerfstudio" in left, left
assert "colmap" not in m["exports"]["written"]
assert os.path.exists(sys.argv[1] + "/poses/cam0.txt")
EOF
run 1 dataset -o "$out.asked" --orbit 0,0,0,6 --frames 2 --files mask --export colmap $SMALL
says "colmap export: names each frame's image"
[ ! -e "$out.asked" ] || bad "a refused export wrote $out.asked"
end

# A resume writes the exports again, so one a stopped run lacks is there;
# and the scene's path may be spelled another way.
begin resume_rewrites_exports
cp "$ROOT/scenes/rig.json" "$TMP/rig.json"
run 0 dataset "$TMP/rig.json" -o "$out" --orbit 0,1,0,8,3 --frames 2 --files png --quiet
rm -f "$out/colmap/sparse/0/images.txt"
cp "$out/poses/left.txt" "$TMP/left.before"
(cd "$TMP" && "$BIN" dataset ./rig.json -o "$out" --orbit 0,1,0,8,3 --frames 2 --files png \
	--quiet --resume) >"$stdout" 2>"$stderr" || bad "the resume failed: $(cat "$stderr")"
has "$out/colmap/sparse/0/images.txt"
cmp -s "$TMP/left.before" "$out/poses/left.txt" || bad "the resume changed poses/left.txt"
end

# A rig of one camera named cam0 is a rig: camera options are refused.
begin rig_named_cam0
cat >"$TMP/cam0.json" <<'EOF'
{"rig": {"cameras": [{"name": "cam0", "type": "pinhole", "width": 16, "height": 12,
  "intrinsics": {"fx": 10, "fy": 10}}]}}
EOF
run 2 dataset "$TMP/cam0.json" -o "$out" --camera fisheye --fov 90 --quiet
says "has a rig of its own"
[ ! -e "$out" ] || bad "a refused run wrote $out"
end

# Stopped by SIGINT midway, then --resume: the same bytes as one whole run.
begin sigint_resume
ARGS="--orbit 0,0,0,6,2 --frames 12 --width 96 --height 72 --samples 4 --quiet"
run 0 dataset -o "$out.whole" $ARGS
"$BIN" dataset -o "$out" $ARGS >"$stdout" 2>"$stderr" &
pid=$!
# wait for a few images, then interrupt
n=0
while [ "$n" -lt 200 ]; do
	done_images=$(ls "$out/cam0/color" 2>/dev/null | grep -c '\.png$')
	[ "$done_images" -ge 3 ] && break
	sleep 0.05
	n=$((n + 1))
done
kill -INT "$pid"
wait "$pid"
got=$?
if [ "$got" -eq 0 ]; then
	bad "the run ended before the interrupt (exit 0): make it longer"
else
	[ "$got" -eq 130 ] || bad "interrupted: exit $got, wanted 130"
	says "--resume goes on"
	partial=$(ls "$out/cam0/color" | wc -l)
	[ "$partial" -lt 12 ] || bad "all 12 images written before the interrupt"
	# every image is whole: each colour image has its EXR and depth
	for f in "$out"/cam0/color/*.png; do
		b=$(basename "$f" .png)
		has "$out/cam0/exr/$b.exr"
		has "$out/cam0/depth/$b.png"
	done
	[ -z "$(find "$out" -name '*.tmp-*')" ] || bad "temporaries left: $(find "$out" -name '*.tmp-*')"
	run 0 dataset -o "$out" $ARGS --resume
	diff -r "$out.whole" "$out" >"$TMP/diff" 2>&1 || bad "resumed != whole: $(head -5 "$TMP/diff")"
fi
end

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
