#!/bin/sh
# End-to-end tests of the sewerrt program: bad input must give one line
# "sewerrt: MESSAGE" on stderr that names the place, exit 1 (bad input) or
# 2 (bad usage), and leave no image or temporary file behind; good input
# must exit 0 and write a PNG. Prints "ok NAME" / "FAIL NAME" per case and
# ends with "N passed, N failed".
#
#   SEWERRT_BIN=build/sewerrt sh tests/cli_test.sh
set -u

BIN=${SEWERRT_BIN:-build/sewerrt}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DATA=$ROOT/tests/data/json
THESIS=$ROOT/scenes/thesis.json

if [ ! -x "$BIN" ]; then
	echo "cli_test: $BIN is not an executable (set SEWERRT_BIN)" >&2
	exit 1
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/sewerrt-cli.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
trap 'exit 1' INT TERM HUP
mkdir "$TMP/scenes"

passed=0
failed=0
# begin, bad, run, says, one_error_line, end
. "$ROOT/tests/cli_common.sh"

# nothing_written: the output folder is still empty.
nothing_written() {
	left=$(ls -A "$out")
	[ -z "$left" ] || bad "left behind: $(echo $left)"
}

# is_png FILE: FILE starts with the 8-byte PNG signature.
is_png() {
	if [ ! -f "$1" ]; then
		bad "no file $1"
		return
	fi
	sig=$(od -An -tx1 -N8 "$1" | tr -d ' \n')
	[ "$sig" = 89504e470d0a1a0a ] || bad "$1 is not a PNG (starts $sig)"
}


# scene NAME: writes stdin to $TMP/scenes/NAME and prints the path.
scene() {
	cat >"$TMP/scenes/$1"
	echo "$TMP/scenes/$1"
}

# bad_input NAME SCENE TEXT...: the scene file is rejected with exit 1 and
# a message that contains every TEXT.
bad_input() {
	begin "$1"
	file=$2
	shift 2
	run 1 "$file" --width 64 --height 48 -o "$out/img.png"
	one_error_line
	for text in "$@"; do
		says "$text"
	done
	nothing_written
	end
}

# bad_usage NAME TEXT ARGS...: the command line is rejected with exit 2.
bad_usage() {
	begin "$1"
	text=$2
	shift 2
	run 2 "$THESIS" -o "$out/img.png" "$@"
	one_error_line
	says "$text"
	nothing_written
	end
}

# ---- bad scene files ------------------------------------------------------

bad_input missing_scene_file "$TMP/scenes/no-such-scene.json" \
	"no-such-scene.json" "cannot open"

f=$(scene not_json.json <<'EOF'
{
  "render": {"width": 64
  "height": 48}
}
EOF
)
bad_input not_json "$f" "not_json.json:3:3: not valid JSON"

bad_input mesh_file_as_scene "$DATA/broken.obj" "broken.obj:1:1: not valid JSON"

f=$(scene unknown_key.json <<'EOF'
{
  "render": {"width": 64},
  "objetcs": []
}
EOF
)
bad_input unknown_key "$f" "unknown_key.json:3:3: objetcs: unknown key" 'did you mean "objects"'

f=$(scene unknown_nested_key.json <<'EOF'
{
  "objects": [
    {"type": "sphere", "radius": 1,
     "pivot": {"scael": 2}}
  ]
}
EOF
)
bad_input unknown_nested_key "$f" "unknown_nested_key.json:4:16: objects[0].pivot.scael: unknown key"

f=$(scene wrong_type.json <<'EOF'
{
  "objects": [
    {"type": "sphere", "radius": "big"}
  ]
}
EOF
)
bad_input wrong_type "$f" 'wrong_type.json:3:34: objects[0].radius: must be a number, got "big"'

f=$(scene wrong_length.json <<'EOF'
{"camera": {"position": [0, 1]}}
EOF
)
bad_input wrong_length "$f" "wrong_length.json:1:25: camera.position: must be an array of 3 numbers"

f=$(scene infinite.json <<'EOF'
{
  "objects": [
    {"type": "sphere",
     "radius": 1e999}
  ]
}
EOF
)
bad_input infinite_number "$f" "infinite.json:4:16: objects[0].radius: must be a finite number, got 1e999"

f=$(scene negative_radius.json <<'EOF'
{
  "objects": [
    {"type": "sphere", "radius": 1},
    {"type": "sphere", "center": [2, 0, 0],
     "radius": -1}
  ]
}
EOF
)
bad_input negative_radius "$f" \
	"negative_radius.json:5:16: objects[1].radius: must be a finite number > 0, got -1"

f=$(scene zero_direction.json <<'EOF'
{
  "camera": {
    "position": [1, 2, 3],
    "look_at": [1, 2, 3]
  }
}
EOF
)
bad_input zero_direction "$f" "zero_direction.json:4:16: camera.look_at: equals position"

f=$(scene up_parallel.json <<'EOF'
{
  "camera": {"position": [0, 9, 0], "look_at": [0, 0, 0], "up": [0, -1, 0]}
}
EOF
)
bad_input up_parallel "$f" "up_parallel.json:2:65: camera.up:" "parallel"

f=$(scene file_width_zero.json <<'EOF'
{"render": {"width": 0}}
EOF
)
bad_input file_width_zero "$f" "file_width_zero.json:1:22: render.width: must be an integer from 1 to 65536, got 0"

f=$(scene unknown_material.json <<'EOF'
{
  "materials": {"gold": {"color": [1, 0.8, 0.2]}},
  "objects": [{"type": "sphere", "radius": 1, "material": "glod"}]
}
EOF
)
bad_input unknown_material "$f" "unknown_material.json:3:59: objects[0].material: unknown material" 'did you mean "gold"'

f=$(scene unknown_type.json <<'EOF'
{"objects": [{"type": "cube"}]}
EOF
)
bad_input unknown_object_type "$f" 'unknown_type.json:1:23: objects[0].type: unknown object type "cube"'

bad_input missing_mesh_file "$DATA/mesh_missing.json" \
	"mesh_missing.json:3:28: objects[0].file:" "tests/data/json/no-such-mesh.obj"

bad_input broken_mesh_file "$DATA/mesh_broken.json" \
	"mesh_broken.json:3:28: objects[0].file:" "tests/data/json/broken.obj"

# The mesh files that crashed, hung or leaked inside assimp
# (tests/data/reliability): each one error naming the scene and the mesh
# file, exit 1, no image, within a bounded time (a hang would be killed by
# the importer's time limit, shortened here to 5 s).
export SEWERRT_IMPORT_SECONDS=5
for f in "$ROOT"/tests/data/reliability/*.json; do
	mesh=$(sed -e 's/.*"file":"\([^"]*\)".*/\1/' "$f")
	t0=$(date +%s)
	bad_input "reliability_$(basename "$f" .json)" "$f" \
		"$(basename "$f"):1:35: objects[0].file: " "$mesh: "
	t1=$(date +%s)
	[ $((t1 - t0)) -le 20 ] || { echo "FAIL reliability_$(basename "$f" .json): took $((t1 - t0)) s"; failed=$((failed + 1)); }
done
unset SEWERRT_IMPORT_SECONDS

# ---- bad command lines ----------------------------------------------------

bad_usage width_zero "--width" --width 0
bad_usage width_huge "1000000000" --width 1000000000
bad_usage height_not_a_number "--height" --height 12abc
bad_usage unknown_option "--frobnicate" --frobnicate
bad_usage missing_value "-o" -o
bad_usage bad_position "--position" --position 1,2
bad_usage bad_position_nan "--position" --position 1,nan,3
bad_usage bad_camera "--camera" --camera fish
bad_usage bad_fov "--fov" --fov 0
bad_usage bad_law "--law" --camera fisheye --law fisheye
bad_usage bad_aov "--aov" --aov depth
bad_usage bad_aov_kind "--aov" --aov colour:x.pfm
bad_usage bad_intrinsics "--intrinsics" --intrinsics 1,2,3
bad_usage bad_adaptive "--adaptive" --adaptive=-1
bad_usage bad_samples "--samples" --samples 0
bad_usage bad_accel "--accel" --accel kd

# a value from the command line the camera model refuses: bad usage (exit
# 2), the option named
begin pinhole_fov_180
run 2 "$THESIS" --width 64 --height 48 -o "$out/img.png" --camera pinhole --fov 180
one_error_line
says "sewerrt: --fov: must be in [0, 180), got 180"
grep -q "camera: camera:" "$stderr" && bad "the field's prefix is doubled"
nothing_written
end

begin camera_file_same_as_image
run 1 --width 64 --height 48 -o "$out/img.png" --camera-file "$out/img.png"
one_error_line
says ".json"
nothing_written
end

begin camera_file_unwritable_writes_nothing
run 1 --width 64 --height 48 -o "$out/img.png" --camera-file "$out/none/cam.json"
one_error_line
says "none/cam.json"
nothing_written
end

bad_usage number_for_a_scene "--adaptive=0.05" --adaptive 0.05
bad_usage unknown_short_option "'-q'" --width 4 -qo x.png


begin adaptive_with_samples
run 1 "$THESIS" --width 64 --height 48 -o "$out/img.png" --adaptive --samples 4
one_error_line
says "adaptive"
nothing_written
end
bad_usage bad_depth "--depth" --depth -1
bad_usage two_scenes "one scene file" "$THESIS"

# ---- outputs that cannot be written ---------------------------------------

bad_usage zero_direction_option "zero vector" --direction 0,0,0
bad_usage look_at_and_direction "not both" --look-at 0,0,0 --direction 0,0,-1

begin unwritable_output
run 1 "$THESIS" --width 64 --height 48 -o "$out/no-such-dir/img.png"
one_error_line
says "no-such-dir/img.png"
nothing_written
end

begin output_is_a_folder
mkdir "$out/taken.png"
run 1 "$THESIS" --width 64 --height 48 -o "$out/taken.png"
one_error_line
says "taken.png"
left=$(ls -A "$out")
[ "$left" = taken.png ] || bad "left behind: $(echo $left)"
[ -z "$(ls -A "$out/taken.png")" ] || bad "wrote into the folder"
end

# a mask that cannot be written: the existing image is kept as it was
begin unwritable_mask_keeps_image
printf old >"$out/img.png"
run 1 "$THESIS" --width 64 --height 48 -o "$out/img.png" --mask "$out/none/m.png"
one_error_line
says "m.png"
[ "$(cat "$out/img.png")" = old ] || bad "the existing image was changed"
left=$(ls -A "$out")
[ "$left" = img.png ] || bad "output folder holds: $(echo $left)"
end

begin image_and_mask_same_file
run 1 "$THESIS" --width 64 --height 48 -o "$out/img.png" --mask "$out/img.png"
one_error_line
says "named for two outputs"
nothing_written
end

begin scene_is_a_fifo
mkfifo "$TMP/scenes/fifo.json"
run 1 "$TMP/scenes/fifo.json" --width 64 --height 48 -o "$out/img.png"
one_error_line
says "not a regular file"
nothing_written
end

begin unwritable_root_output
run 1 "$THESIS" --width 64 --height 48 -o /nonexistent-dir/x.png
one_error_line
says "/nonexistent-dir/x.png"
[ ! -e /nonexistent-dir ] || bad "/nonexistent-dir exists"
end

# ---- good runs ------------------------------------------------------------

# ok_render NAME ARGS...: exit 0, a PNG, nothing else, the summary line.
ok_render() {
	begin "$1"
	shift
	run 0 "$@" --width 64 --height 48 -o "$out/img.png"
	is_png "$out/img.png"
	left=$(ls -A "$out")
	[ "$left" = img.png ] || bad "output folder holds: $(echo $left)"
	tail -n 1 "$stdout" | grep -q '64x48, [0-9][0-9]* rays' ||
		bad "no summary line '64x48, N rays' on stdout"
	[ ! -s "$stderr" ] || bad "stderr is not empty"
	end
}

ok_render camera_plain "$THESIS" --camera plain
ok_render camera_pinhole "$THESIS" --camera pinhole --fov 45
ok_render camera_fisheye180 "$THESIS" --camera fisheye180
ok_render camera_fisheye360 "$THESIS" --camera fisheye360
ok_render built_in_scene --depth 2 --position 0,6,14 --look-at 0,0,0
ok_render view_direction --camera plain --real-width 14 --position -3,6,14 --direction 0,-0.4,-1
ok_render mesh_scene "$DATA/mesh_ok.json"

# zero-area and repeated triangles are dropped at load, and counted
begin degenerate_triangles_counted
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 2 3\nf 2 3 1\nf 1 3 2\n' >"$TMP/scenes/degenerate.obj"
f=$(scene degenerate.json <<'EOF'
{"objects": [{"type": "mesh", "file": "degenerate.obj"}]}
EOF
)
run 0 "$f" --width 16 --height 12 -o "$out/img.png"
grep -q "^dropped 3 mesh triangles no ray can see (1 of zero area, 2 repeated)$" "$stdout" ||
	bad "no count of the dropped triangles: $(cat "$stdout")"
end
ok_render example_meshes "$ROOT/scenes/meshes.json"

# assimp is opened by the first mesh import (src/load/assimp_api.h), not
# linked: neither the program nor the library needs it to start, and a
# scene of spheres renders with assimp absent
begin assimp_not_linked
for f in "$BIN" "${SEWERRT_BUILD:-$(dirname "$BIN")}/libsewerrt.so"; do
	needed=$(readelf -d "$f" 2>&1) || bad "readelf -d $f: $needed"
	case $needed in *"[libcjson.so"*) ;; *) bad "readelf -d $f lists no libcjson: $needed" ;; esac
	case $needed in *libassimp*|*libstdc++*) bad "$f needs at start: $(echo "$needed" | grep -E 'assimp|stdc')" ;; esac
done
mkdir "$TMP/no-assimp"
printf 'not a library\n' >"$TMP/no-assimp/libassimp.so.5"
LD_LIBRARY_PATH=$TMP/no-assimp "$BIN" --width 32 --height 24 -o "$out/img.png" >"$stdout" 2>"$stderr" ||
	bad "the built-in scene failed with a broken libassimp.so.5 on the path: $(cat "$stderr")"
is_png "$out/img.png"
end

# assimp_refused NAME DIR TEXT...: the mesh scene with DIR first on the
# loader's path (a libassimp.so.5 there that does not load, or lacks a
# function): one error naming the scene's mesh and each TEXT, nothing written
assimp_refused() {
	begin "$1"
	saved_path=${LD_LIBRARY_PATH-}
	export LD_LIBRARY_PATH="$2"
	run 1 "$DATA/mesh_ok.json" --width 32 --height 24 -o "$out/img.png"
	LD_LIBRARY_PATH=$saved_path
	shift 2
	one_error_line
	says "mesh_ok.json:"
	for text in "$@"; do
		says "$text"
	done
	nothing_written
	end
}

assimp_refused assimp_unloadable "$TMP/no-assimp" \
	"cannot load assimp (libassimp.so.5): " "$TMP/no-assimp/libassimp.so.5"

mkdir "$TMP/part-assimp"
printf 'const char *aiGetErrorString(void) { return "stand-in"; }\n' >"$TMP/part-assimp/a.c"
if ${CC:-cc} -shared -fPIC -Wl,-soname,libassimp.so.5 -o "$TMP/part-assimp/libassimp.so.5" \
	"$TMP/part-assimp/a.c" >"$TMP/part-assimp/cc.log" 2>&1; then
	assimp_refused assimp_function_missing "$TMP/part-assimp" \
		"cannot load assimp: libassimp.so.5 has no aiImportFileExWithProperties"
else
	begin assimp_function_missing
	bad "cc could not build the stand-in libassimp.so.5: $(head -n 3 "$TMP/part-assimp/cc.log")"
	end
fi

# scenes/thesis.json is the built-in scene: the same image, byte for byte
begin thesis_file_renders_like_built_in
run 0 --width 64 --height 48 -o "$out/built-in.png"
"$BIN" "$THESIS" --width 64 --height 48 -o "$out/file.png" >/dev/null 2>&1 ||
	bad "rendering $THESIS failed"
cmp -s "$out/built-in.png" "$out/file.png" || bad "the two images differ"
end

# every model renders the comparison scene from the command line
ok_render model_fisheye_equidistant_220 --camera fisheye --law equidistant --fov 220 --position 0,1.5,2 --look-at 0,1,-3
ok_render model_fisheye_equisolid_diag --camera fisheye --law equisolid --circle diagonal
ok_render model_fisheye_stereographic --camera fisheye --law stereographic --fov 200 --circle fill_width
ok_render model_pinhole_distorted --camera pinhole --fov 70 --distortion -0.2,0.05,0.001,-0.001,0.01
ok_render model_pinhole_intrinsics --camera pinhole --intrinsics 50,50,32,24
ok_render model_thin_lens --camera pinhole --aperture 0.3 --focus-distance 12 --samples 4
ok_render model_kannala_brandt --camera kannala-brandt --fov 200 --distortion 0.02,-0.01,0.001,0
ok_render model_double_sphere --camera double_sphere --xi -0.2 --alpha 0.6 --fov 195
ok_render model_ucm --camera ucm --alpha 0.6 --fov 190
ok_render model_eucm --camera eucm --alpha 0.6 --beta 1.1 --fov 190
ok_render model_equirectangular --camera equirectangular --position 0,2,6
ok_render model_cylindrical --camera cylindrical --fov 270 --position 0,2,6
ok_render model_ucm_default --camera ucm
ok_render model_double_sphere_default --camera double-sphere
ok_render model_fisheye_from_pinhole_scene "$THESIS" --camera fisheye180

# the FOV model of Devernay and Faugeras from a scene file: w in the
# distortion group, the camera file in Kalibr's and basalt's terms, a bad w
# refused with its path
f=$(scene pinhole_fov.json <<'EOF'
{"camera": {"type": "pinhole-fov", "position": [1.5, 2.5, 1.5], "look_at": [-1.5, 1, -1.5],
            "fov": 200, "distortion": {"w": 1.2}},
 "objects": [{"type": "board", "width": 12, "depth": 12},
             {"type": "sphere", "center": [0, 1, 0], "radius": 1}]}
EOF
)
ok_render model_pinhole_fov "$f"
begin pinhole_fov_camera_file
run 0 "$f" --width 64 --height 48 -o "$out/img.png" --camera-file "$out/cam.json"
grep -q '"model":[[:space:]]*"pinhole_fov"' "$out/cam.json" || bad "cam.json names no pinhole_fov model"
grep -q '"distortion_model":[[:space:]]*"fov"' "$out/cam.json" || bad "cam.json has no fov distortion"
grep -q '"w":[[:space:]]*1.2' "$out/cam.json" || bad "cam.json has no w 1.2"
end
# and from the command line: --camera by name or alias, --distortion W,
# a bad w refused naming the field
ok_render model_pinhole_fov_cli --camera pinhole_fov --distortion 1.1 --fov 200
ok_render model_pinhole_fov_alias --camera devernay-faugeras --intrinsics 20,20,32,24
begin pinhole_fov_cli_w_too_big
run 2 --width 64 --height 48 -o "$out/img.png" --camera pinhole-fov --distortion 3.5
one_error_line
says "sewerrt: --distortion: must be in (0, 3.14159265), got 3.5"
nothing_written
end
bad_usage pinhole_fov_distortion_count "--distortion" --camera pinhole_fov --distortion 0.9,0.1
f=$(scene pinhole_fov_w0.json <<'EOF'
{"camera": {"type": "pinhole_fov", "distortion": {"w": 0}}}
EOF
)
bad_input pinhole_fov_w_zero "$f" "camera.distortion.w" "must be in (0, 3.14159265), got 0"

begin camera_file_written
run 0 --width 64 --height 48 -o "$out/img.png" --camera kannala-brandt --fov 190 \
	--camera-file "$out/cam.json"
grep -q '"kannala' "$out/cam.json" || bad "cam.json names no Kannala-Brandt model"
end

# the Mei model (Kalibr omni-radtan, OpenCV omnidir) from a scene file, by
# an alias; its camera file in OpenCV's and Kalibr's terms
f=$(scene mei.json <<'EOF'
{"camera": {"type": "omnidir", "position": [0, 2.5, 7], "look_at": [0, 1, 0],
            "xi": 1.6, "fov": 200,
            "distortion": {"k1": -0.1, "k2": 0.01, "p1": 0.0005, "p2": -0.0003}},
 "objects": [{"type": "sphere", "center": [0, 1, 0], "radius": 1}]}
EOF
)
ok_render model_mei_scene "$f"
begin mei_camera_file
run 0 "$f" --width 64 --height 48 -o "$out/img.png" --camera-file "$out/cam.json"
grep -q '"model":[[:space:]]*"mei"' "$out/cam.json" || bad "cam.json names no mei model"
grep -q '"xi":[[:space:]]*1.6' "$out/cam.json" || bad "cam.json has no xi 1.6"
grep -q '"dist_coeffs":[[:space:]]*\[-0.1, 0.01, 0.0005, -0.0003\]' "$out/cam.json" ||
	bad "cam.json's dist_coeffs are not k1, k2, p1, p2"
grep -q '"camera_model":[[:space:]]*"omni"' "$out/cam.json" || bad "cam.json has no Kalibr omni entry"
end
# and from the command line: --distortion in OpenCV's order k1, k2, p1, p2
ok_render model_mei --camera mei --xi 1.6 --fov 210 --distortion -0.12,0.015,6e-4,-4e-4
ok_render model_mei_default --camera omnidir
begin mei_options_in_camera_file
run 0 --width 64 --height 48 -o "$out/img.png" --camera omni-radtan --xi 0.8 \
	--intrinsics 30,31,32,24 --distortion -0.2,0.05,0.001,-0.002 --camera-file "$out/cam.json"
grep -q '"xi":[[:space:]]*0.8' "$out/cam.json" || bad "cam.json has no xi 0.8"
grep -q '"dist_coeffs":[[:space:]]*\[-0.2, 0.05, 0.001, -0.002\]' "$out/cam.json" ||
	bad "--distortion did not land as k1, k2, p1, p2"
grep -q '"cx":[[:space:]]*31.5' "$out/cam.json" || bad "cam.json's cx is not OpenCV's 31.5"
end
begin mei_bad_xi_option
run 2 --width 64 --height 48 -o "$out/img.png" --camera mei --xi -1
one_error_line
says "sewerrt: --xi: must be >= 0, got -1"
nothing_written
end
bad_usage mei_distortion_count "--distortion: '1,2,3' is not 4 finite numbers" --camera mei --distortion 1,2,3
bad_usage mei_no_alpha "--alpha: the mei camera takes no --alpha" --camera mei --alpha 0.5
f=$(scene mei_bad_xi.json <<'EOF'
{"camera": {"type": "mei",
            "xi": -1}}
EOF
)
bad_input mei_bad_xi "$f" "mei_bad_xi.json:2:19: camera.xi: must be >= 0, got -1"
f=$(scene mei_fov.json <<'EOF'
{"camera": {"type": "mei", "xi": 0.5,
            "fov": 250}}
EOF
)
bad_input mei_fov_beyond_field "$f" "mei_fov.json:2:20: camera.fov: 250 degrees is beyond the Mei model's field"

bad_usage distortion_wrong_count "--distortion" --camera kannala-brandt --distortion 1,2,3
# an option the model does not take is refused, naming the option and the model
bad_usage law_not_for_fisheye360 "--law: the fisheye360 camera takes no --law" --camera fisheye360 --law equidistant
bad_usage xi_not_for_pinhole "--xi: the pinhole camera takes no --xi" --camera pinhole --xi 0.5
bad_usage vfov_not_for_the_scenes_pinhole "--vfov: the pinhole camera takes no --vfov" --vfov 40
bad_usage fov_and_intrinsics_for_pinhole "--intrinsics: give either fov or fx for the pinhole camera" --camera pinhole --fov 50 --intrinsics 50,50,32,24
bad_usage range_error_names_the_option "--fov: must be in [0, 360], got 400" --camera fisheye --fov 400
bad_usage range_error_in_a_group_names_the_option "--intrinsics: must be >= 0, got -1" --camera fisheye --intrinsics -1,0,0,0
ok_render aperture_zero_is_a_pinhole --camera pinhole --aperture 0
ok_render circle_width_is_fill_width --camera fisheye --circle width

# --intrinsics 0,0,CX,CY moves the principal point and keeps the scene's
# field (fov 48: pinhole distance 1/tan 24 = 2.2460...)
begin principal_point_keeps_the_scenes_fov
run 0 "$THESIS" --width 32 --height 24 --intrinsics 0,0,16,12 -o "$out/img.png" --camera-file "$out/cam.json"
grep -q '"pinhole_distance":.2\.24603677' "$out/cam.json" || bad "the scene's fov was dropped"
end

# a width and a height given together are kept both
begin real_width_and_height_both_kept
run 0 --width 32 --height 24 --camera pinhole --real-width 3 --real-height 1 -o "$out/img.png" --camera-file "$out/cam.json"
grep -q '"real_height":.1,' "$out/cam.json" || bad "--real-height was ignored"
end
bad_usage explicit_zero_focus "--focus-distance: must be > 0, got 0 (0 means the plane through look_at" --camera pinhole --focus-distance 0
begin fov_too_wide_for_law
run 2 --width 64 --height 48 -o "$out/img.png" --camera fisheye --fov 200
one_error_line
says "sewerrt: --fov: 200 degrees is beyond the orthographic fisheye's field"
nothing_written
end

ok_render samples_tent --samples 4 --filter tent --seed 3
ok_render accel_linear --accel linear
ok_render accel_linear_no_bounds --accel linear --no-bounds

# ground truth beside the image: PFM headers, PNG previews, sizes
begin ground_truth_outputs
run 0 --width 40 --height 30 -o "$out/img.pfm" --aov depth:"$out/d.pfm" \
	--aov normal:"$out/n.pfm" --aov id:"$out/id.png" --aov distance:"$out/t.pfm" \
	--aov position:"$out/p.png" --mask "$out/m.pfm"
[ "$(head -n 1 "$out/img.pfm")" = PF ] || bad "img.pfm is not a colour PFM"
[ "$(head -n 1 "$out/d.pfm")" = Pf ] || bad "d.pfm is not a grey PFM"
# header "Pf\n40 30\n-1.0\n" (14 bytes) + 40*30 floats
[ "$(wc -c <"$out/d.pfm" | tr -d ' ')" -eq $((14 + 40 * 30 * 4)) ] || bad "d.pfm size"
[ "$(wc -c <"$out/n.pfm" | tr -d ' ')" -eq $((14 + 40 * 30 * 12)) ] || bad "n.pfm size"
is_png "$out/id.png"
is_png "$out/p.png"
[ "$(ls -A "$out" | wc -l | tr -d ' ')" -eq 7 ] || bad "output folder holds: $(ls -A "$out")"
end

# OpenEXR frames (docs/exr.md): -o x.exr keeps every ground truth, and
# OpenEXR's exrheader lists each channel with its type
begin exr_frame_channels
run 0 --width 40 --height 30 -o "$out/x.exr"
if exrheader "$out/x.exr" >"$TMP/exrheader.txt" 2>&1; then
	for ch in B G N.x N.y N.z P.x P.y P.z R Z distance id mask; do
		grep -q "^    $ch, 32-bit floating-point, sampling 1 1" "$TMP/exrheader.txt" ||
			bad "exrheader lists no 32-bit channel $ch"
	done
	grep -q '^compression (type compression): zip, multi-scanline blocks' "$TMP/exrheader.txt" ||
		bad "the frame is not ZIP-compressed"
	grep -q '^worldToCamera (type m44f):' "$TMP/exrheader.txt" || bad "no worldToCamera"
	grep -q '^sewerrt/model (type string): "pinhole"' "$TMP/exrheader.txt" ||
		bad "no sewerrt/model"
else
	bad "exrheader cannot read x.exr: $(head -n 3 "$TMP/exrheader.txt")"
fi
[ "$(ls -A "$out")" = x.exr ] || bad "output folder holds: $(ls -A "$out")"
end

begin exr_half
run 0 --width 40 --height 30 -o "$out/x.exr" --half --aov depth:"$out/z.exr"
exrheader "$out/x.exr" >"$TMP/exrheader.txt" 2>&1 || bad "exrheader cannot read x.exr"
grep -q '^    R, 16-bit floating-point' "$TMP/exrheader.txt" || bad "R is not half"
grep -q '^    N.x, 16-bit floating-point' "$TMP/exrheader.txt" || bad "N.x is not half"
grep -q '^    Z, 32-bit floating-point' "$TMP/exrheader.txt" || bad "Z is not 32-bit"
grep -q '^    id, 32-bit floating-point' "$TMP/exrheader.txt" || bad "id is not 32-bit"
exrheader "$out/z.exr" >"$TMP/exrheader.txt" 2>&1 || bad "exrheader cannot read z.exr"
[ "$(grep -c 'floating-point, sampling' "$TMP/exrheader.txt")" -eq 1 ] ||
	bad "z.exr holds more than Z"
end

# OpenCV reads the frame's colour as the PFM of the same render holds it,
# bit for bit (OpenCV reads R, G, B and Y alone: not Z or the others)
begin exr_colour_read_by_opencv_as_pfm
run 0 --width 40 --height 30 -o "$out/x.exr"
run 0 --width 40 --height 30 -o "$out/x.pfm"
OPENCV_IO_ENABLE_OPENEXR=1 /usr/bin/python3 -c '
import sys, cv2, numpy as np
d = sys.argv[1]
def read(name):
    a = cv2.imread(d + "/" + name, cv2.IMREAD_UNCHANGED)
    assert a is not None and a.dtype == np.float32, name
    return a
c, cp = read("x.exr"), read("x.pfm")
assert c.shape == (30, 40, 3) and np.array_equal(c, cp), "colour differs"
assert c.max() > 0.1, "a black image"
' "$out" 2>"$TMP/cv2.err" || bad "OpenCV: $(tail -n 1 "$TMP/cv2.err")"
end

# TUM RGB-D depth: a 16-bit grey PNG of round(depth x 5000), as OpenCV
# reads it
begin depth16_png
run 0 --width 40 --height 30 -o "$out/img.png" --depth16 "$out/d.png" \
	--depth16 "$out/d1000.png" --aov depth:"$out/z.pfm"
/usr/bin/python3 -c '
import sys, cv2, numpy as np
d = sys.argv[1]
a = cv2.imread(d + "/d.png", cv2.IMREAD_UNCHANGED)
assert a is not None and a.dtype == np.uint16 and a.shape == (30, 40), "not 16-bit grey 40x30"
z = cv2.imread(d + "/z.pfm", cv2.IMREAD_UNCHANGED).astype(np.float64)
with np.errstate(invalid="ignore"):
    want = np.where(np.isfinite(z) & (z * 5000 <= 65535), np.round(z * 5000), 0)
assert np.abs(a - want).max() <= 1, "depth x 5000 differs"
assert (a > 0).any() and (a == 0).any(), "no hit or no miss"
' "$out" 2>"$TMP/cv2.err" || bad "OpenCV: $(tail -n 1 "$TMP/cv2.err")"
end

begin depth16_scale
run 0 --width 40 --height 30 -o "$out/img.png" --depth16 "$out/d.png" --depth-scale 1000 \
	--aov depth:"$out/z.pfm"
/usr/bin/python3 -c '
import sys, cv2, numpy as np
d = sys.argv[1]
a = cv2.imread(d + "/d.png", cv2.IMREAD_UNCHANGED)
z = cv2.imread(d + "/z.pfm", cv2.IMREAD_UNCHANGED).astype(np.float64)
hit = np.isfinite(z)
assert a.dtype == np.uint16 and np.abs(a[hit] - np.round(z[hit] * 1000)).max() <= 1
' "$out" 2>"$TMP/cv2.err" || bad "OpenCV: $(tail -n 1 "$TMP/cv2.err")"
end

# a write the file-size limit stops (the program ignores SIGXFSZ): one
# message naming the file, nothing left behind
begin exr_past_file_size_limit
(ulimit -f 20 && exec "$BIN" --width 40 --height 30 -o "$out/x.exr") >"$stdout" 2>"$stderr"
got=$?
[ "$got" -eq 1 ] || bad "exit status $got, wanted 1"
one_error_line
says "x.exr: write failed: File too large"
nothing_written
end

bad_usage half_without_exr "--half: no .exr output" --half
bad_usage depth_scale_without_depth16 "--depth-scale: no --depth16 output" --depth-scale 1000
bad_usage depth_scale_zero "--depth-scale: 0 must be > 0" --depth16 "$TMP/never.png" --depth-scale 0
begin depth16_not_png
run 1 "$THESIS" --width 16 --height 12 -o "$out/img.png" --depth16 "$out/d.pfm"
one_error_line
says "d.pfm: the 16-bit TUM depth image (SRT_OUTPUT_DEPTH16) is a PNG"
nothing_written
end

begin adaptive_reports_share
run 0 --width 64 --height 48 -o "$out/img.png" --adaptive=0.05
grep -q 'adaptive subsampling (threshold 0.05): [0-9.]*% of pixels traced' "$stdout" ||
	bad "no share of traced pixels on stdout"
end

begin help
run 0 --help
grep -q 'usage: sewerrt' "$stdout" || bad "--help prints no usage"
end

begin version
run 0 --version
grep -q '^sewerrt [0-9]' "$stdout" || bad "--version prints no version"
end

# ---- the Scaramuzza (OCamCalib) model, from scene files --------------------

# a published OCamCalib calibration (640 x 400) and its camera file
f=$(scene scaramuzza_published.json <<'EOF'
{
  "camera": {"type": "ocamcalib", "position": [0, 2, 6], "look_at": [0, 1, 0],
             "poly": [-189.0172, 0, 2.564080e-03, -5.912461e-06, 2.369445e-08],
             "affine": {"c": 1.000124, "d": -0.000228, "e": -0.000155},
             "intrinsics": {"cx": 320.950876, "cy": 200.272421}},
  "objects": [{"type": "sphere", "radius": 1}]
}
EOF
)
begin scaramuzza_published_camera_file
run 0 "$f" --width 640 --height 400 -o "$out/img.png" --camera-file "$out/cam.json"
is_png "$out/img.png"
grep -q '"model":[[:space:]]*"scaramuzza"' "$out/cam.json" || bad "cam.json names no scaramuzza model"
grep -q '"ocamcalib"' "$out/cam.json" || bad "cam.json has no ocamcalib block"
grep -q '"xc":[[:space:]]*199.772421' "$out/cam.json" || bad "cam.json: xc is not the row 199.772421"
grep -q 'starting from 0 (C convention)' "$out/cam.json" || bad "no calib_results.txt text"
end

# the default lens (a 180-degree fisheye on the image circle), widened
f=$(scene scaramuzza_default.json <<'EOF'
{
  "camera": {"type": "scaramuzza", "position": [0, 1.5, 2], "look_at": [0, 1, -3],
             "fov": 220, "circle": "diagonal"},
  "objects": [{"type": "sphere", "center": [0, 1, -3], "radius": 1}]
}
EOF
)
ok_render scaramuzza_default_lens "$f"

# a polynomial whose camera would look backwards: refused, naming poly
f=$(scene scaramuzza_bad_poly.json <<'EOF'
{
  "camera": {"type": "omni_poly", "poly": [120, 0, 0.002]}
}
EOF
)
bad_input scaramuzza_bad_poly "$f" "camera.poly:" "a0 must be negative"

f=$(scene scaramuzza_bad_affine.json <<'EOF'
{
  "camera": {"type": "scaramuzza", "affine": {"c": 1, "d": 2, "e": 0.5}}
}
EOF
)
bad_input scaramuzza_bad_affine "$f" "camera.affine.c:" "c - d e must be > 0"

# and from the command line
ok_render model_scaramuzza_default --camera scaramuzza --fov 200 --circle diagonal
ok_render model_scaramuzza_poly --camera ocamcalib --poly -40,0,0.02 --affine 1.01,0.001,-0.002 --intrinsics 31.5,24.25
begin scaramuzza_poly_refused
run 2 --width 64 --height 48 -o "$out/img.png" --camera scaramuzza --poly 40,0,0.02
one_error_line
says "sewerrt: --poly: a0 must be negative"
nothing_written
end
bad_usage scaramuzza_affine_count "--affine" --camera scaramuzza --affine 1,0

# ---- bounded work (docs/rendering.md, "Bounded work") ---------------------

# millis: a clock in milliseconds (GNU date).
millis() {
	echo $(($(date +%s%N) / 1000000))
}

# refused_work NAME ARGS...: the render is refused before anything is
# built, with its bound and the option that allows it, in well under a
# second (the bound is arithmetic, nothing is traced).
refused_work() {
	begin "$1"
	shift
	t0=$(millis)
	run 1 "$@" -o "$out/img.png"
	ms=$(($(millis) - t0))
	[ "$ms" -lt 1000 ] || bad "took $ms ms to refuse"
	one_error_line
	says "ray tests"
	says "--allow-long"
	nothing_written
	end
}
# reflection 1 + transparency 1 at depth 64, min_weight 0 (the reliability
# case exp-tree-depth64): 16 x (2^65 - 1) x 2 = 1.18e21
refused_work exp_tree_depth64 "$ROOT/tests/data/reliability/exp-tree-depth64/scene.json"
begin exp_tree_depth64_says_why
run 1 "$ROOT/tests/data/reliability/exp-tree-depth64/scene.json" -o "$out/img.png"
says "up to 1.18e+21 ray tests"
says "double the ray tree at each of 64 levels with min_weight 0"
end
# 16384^2 x 4096 = 1.1e12 primary rays: refused before the 3 GiB image
refused_work huge_image_samples --width 16384 --height 16384 --samples 4096
# reflection + transparency 1 keep every weight at 1 or more: no
# min_weight cuts that tree, only the depth: at depth 12, 16 x (2^13 - 1)
# x 2 = 262 112 ray tests at most, rendered
begin exp_tree_depth12_renders
run 0 "$ROOT/tests/data/reliability/exp-tree-depth64/scene.json" --depth 12 --min-weight 0.125 \
	--threads 1 -o "$out/img.png"
is_png "$out/img.png"
end
# --allow-long says the bound and goes on: a glass sphere behind the
# camera makes the bound 2^65 rays a tree, yet no ray meets it
f=$(scene glass_behind.json <<'EOF'
{"render": {"width": 2, "height": 2, "max_depth": 64, "min_weight": 0},
 "camera": {"position": [0, 0, 0], "look_at": [0, 0, -1]},
 "lights": [{"position": [0, 5, 0]}],
 "objects": [{"type": "sphere", "radius": 1, "center": [0, 0, 5],
  "material": {"reflection": 1, "transparency": 1, "ior": 1.5}}]}
EOF
)
begin allow_long_says_the_bound
run 1 "$f" -o "$out/img.png"
says "beyond the 1e+12 allowed without --allow-long"
run 0 "$f" --allow-long -o "$out/img.png"
says "may take up to 2.95e+20 ray tests"
says "going on (--allow-long)"
is_png "$out/img.png"
end
begin quiet_says_nothing
run 0 "$THESIS" --width 64 --height 48 --quiet -o "$out/img.png"
is_png "$out/img.png"
[ ! -s "$stdout" ] || bad "stdout not empty with --quiet"
[ ! -s "$stderr" ] || bad "stderr not empty with --quiet"
end

# ---- outputs as users expect (docs/rendering.md, "Output files") ----------

# only_files NAME...: the output folder holds exactly these names.
only_files() {
	want=
	[ $# -eq 0 ] || want=$(printf '%s\n' "$@" | sort | tr '\n' ' ')
	have=$(ls -A "$out" | sort | tr '\n' ' ')
	[ "$want" = "$have" ] || bad "folder holds '$have', wanted '$want'"
}

# mode FILE: its permission bits, e.g. 444.
mode() {
	stat -c %a "$1"
}

# a read-only file is kept (by its mode: root, who runs the tests, could
# write it), and named; --force replaces it, keeping its mode
begin read_only_output_refused
echo keep >"$out/ro.png"
chmod 444 "$out/ro.png"
run 1 "$THESIS" --width 8 --height 8 -o "$out/ro.png"
one_error_line
says "ro.png: the file is read-only"
says "--force"
[ "$(cat "$out/ro.png")" = keep ] || bad "ro.png was changed"
only_files ro.png
end
begin read_only_output_forced
echo keep >"$out/ro.png"
chmod 444 "$out/ro.png"
run 0 "$THESIS" --width 8 --height 8 -o "$out/ro.png" --force
is_png "$out/ro.png"
[ "$(mode "$out/ro.png")" = 444 ] || bad "mode $(mode "$out/ro.png"), wanted 444"
only_files ro.png
end
begin replaced_file_keeps_its_mode
echo old >"$out/private.png"
chmod 600 "$out/private.png"
run 0 "$THESIS" --width 8 --height 8 -o "$out/private.png"
is_png "$out/private.png"
[ "$(mode "$out/private.png")" = 600 ] || bad "mode $(mode "$out/private.png"), wanted 600"
end
# a read-only mask among the outputs: refused before the render, nothing
# written
begin read_only_mask_refused_first
echo keep >"$out/mask.png"
chmod 444 "$out/mask.png"
run 1 "$THESIS" --width 8 --height 8 -o "$out/img.png" --mask "$out/mask.png"
one_error_line
says "mask.png: the file is read-only"
only_files mask.png
end

# a symbolic link is written through to its target (as cp does), the link
# kept; relative links from the link's folder, chains, dangling links
begin symlink_written_through
mkdir "$out/real"
echo old >"$out/real/target.png"
ln -s real/target.png "$out/link.png"
run 0 "$THESIS" --width 8 --height 8 -o "$out/link.png"
[ -L "$out/link.png" ] || bad "link.png is no longer a link"
[ "$(readlink "$out/link.png")" = real/target.png ] || bad "link.png points elsewhere"
is_png "$out/real/target.png"
only_files link.png real
[ "$(ls -A "$out/real")" = target.png ] || bad "real/ holds $(ls -A "$out/real")"
end
begin symlink_chain_and_dangling
mkdir "$out/sub"
ln -s ../final.png "$out/sub/middle.png"
ln -s sub/middle.png "$out/first.png"
run 0 "$THESIS" --width 8 --height 8 -o "$out/first.png"
[ -L "$out/first.png" ] && [ -L "$out/sub/middle.png" ] || bad "a link was replaced"
is_png "$out/final.png"
end
begin symlink_loop_refused
ln -s b.png "$out/a.png"
ln -s a.png "$out/b.png"
run 1 "$THESIS" --width 8 --height 8 -o "$out/a.png"
one_error_line
says "a.png: cannot write output: Too many levels of symbolic links"
only_files a.png b.png
end
begin symlink_to_read_only_refused
echo keep >"$out/ro.png"
chmod 444 "$out/ro.png"
ln -s ro.png "$out/link.png"
run 1 "$THESIS" --width 8 --height 8 -o "$out/link.png"
says "link.png: the file is read-only"
[ "$(cat "$out/ro.png")" = keep ] || bad "ro.png was changed"
end
# a link to a device (/dev/null needs no root) and a FIFO are refused: an
# image goes to a regular file
begin device_output_refused
ln -s /dev/null "$out/null.png"
run 1 "$THESIS" --width 8 --height 8 -o "$out/null.png"
one_error_line
says "null.png: is a device"
[ -c /dev/null ] || bad "/dev/null is no longer a device"
only_files null.png
end
begin fifo_output_refused
mkfifo "$out/pipe.png"
run 1 "$THESIS" --width 8 --height 8 -o "$out/pipe.png"
one_error_line
says "pipe.png: is a FIFO"
[ -p "$out/pipe.png" ] || bad "pipe.png is no longer a FIFO"
end
# a link and its target named for two outputs are one file
begin link_and_target_are_one_output
ln -s img.png "$out/link.png"
run 1 "$THESIS" --width 8 --height 8 -o "$out/img.png" --mask "$out/link.png"
says "named for two outputs"
only_files link.png
end

# stale temporaries: a dead process's (SIGKILL mid-write) beside the
# output are removed; a live process's, and other names', are kept
begin stale_temporaries_removed
sh -c 'echo $$' >"$TMP/dead.pid"
dead=$(cat "$TMP/dead.pid")
echo partial >"$out/img.png.tmp-$dead-0"
echo partial >"$out/img.png.tmp-$dead-17"
echo live >"$out/img.png.tmp-$$-0"
echo other >"$out/other.png.tmp-$dead-0"
echo odd >"$out/img.png.tmp-$dead-0x"
run 0 "$THESIS" --width 8 --height 8 -o "$out/img.png"
is_png "$out/img.png"
only_files img.png "img.png.tmp-$$-0" "other.png.tmp-$dead-0" "img.png.tmp-$dead-0x"
end

# no temporary file survives SIGINT anywhere on the write path: at the
# probe (the reliability case sigint-probe-temp, which caught the old probe
# between its create and unlink; the probe now creates no name), at the
# creation of the temporary and at its rename (signals wait for the files
# to be written or removed)
PRELOAD=$TMP/signal_at.so
if cc -shared -fPIC -o "$PRELOAD" "$ROOT/tests/data/reliability/signal_at.c" -ldl \
	2>"$TMP/preload.err"; then
	# signal_at POINT STATUS FILE...: SIGINT at POINT, exit STATUS (130:
	# killed by SIGINT), the folder holds FILE...
	signal_at() {
		begin "sigint_at_$1"
		want=$2
		shift 2
		SIGNAL_AT=${name#sigint_at_} LD_PRELOAD=$PRELOAD \
			ASAN_OPTIONS=verify_asan_link_order=0 "$BIN" "$THESIS" --width 8 \
			--height 8 -o "$out/img.png" >"$stdout" 2>"$stderr"
		got=$?
		[ "$got" -eq "$want" ] || bad "exit status $got, wanted $want"
		only_files "$@"
		for f in "$@"; do
			is_png "$out/$f"
		done
		end
	}
	signal_at probe 130
	signal_at temp 130 img.png
	signal_at rename 130 img.png
	signal_at unlink 0 img.png
else
	begin sigint_preload_builds
	bad "cannot build the preload: $(cat "$TMP/preload.err")"
	end
fi

# ---- rigs and the centre of projection (issue 9) -----------------------------

f=$(scene rig_repeated_name.json <<'EOF'
{"rig": {"cameras": [
  {"name": "left"},
  {"name": "left", "type": "fisheye"}]}}
EOF
)
bad_input rig_repeated_name "$f" \
	'rig_repeated_name.json:3:12: rig.cameras[1].name: repeated camera name "left" (first given on line 2'
f=$(scene rig_pose_key.json <<'EOF'
{"rig": {"cameras": [
  {"name": "left", "position": [0, 0, 1]}]}}
EOF
)
bad_input rig_pose_key "$f" 'rig_pose_key.json:2:20: rig.cameras[0].position: a rig camera is placed by its "pose"'
f=$(scene rig_norm.json <<'EOF'
{"rig": {"body": {"rotation": [0, 0, 0.1, 1]},
  "cameras": [{"name": "a"}]}}
EOF
)
bad_input rig_quaternion_norm "$f" 'rig_norm.json:1:31: rig.body.rotation: the quaternion [qx, qy, qz, qw] has norm 1.00498756'
f=$(scene rig_empty.json <<'EOF'
{"rig": {"cameras": []}}
EOF
)
bad_input rig_empty "$f" 'rig_empty.json:1:21: rig.cameras: must be an array of 1 or more cameras'
f=$(scene rig_missing_file.json <<'EOF'
{"rig": "rigs/none.json"}
EOF
)
bad_input rig_missing_file "$f" "rig_missing_file.json:1:9: rig: $TMP/scenes/rigs/none.json: cannot open the rig file"
mkdir -p "$TMP/scenes/rigs"
cat >"$TMP/scenes/rigs/bad.json" <<'EOF'
{"cameras": [
  {"name": "a",
   "pose": {"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 2]]}}]}
EOF
f=$(scene rig_bad_file.json <<'EOF'
{"rig": "rigs/bad.json"}
EOF
)
bad_input rig_error_in_rig_file "$f" "rigs/bad.json:3:23: cameras[0].pose.matrix: the last row must be 0 0 0 1"
f=$(scene center_and_position.json <<'EOF'
{"camera": {"position": [0, 7, 16],
            "center": [0, 7, 16]}}
EOF
)
bad_input center_and_position "$f" "center_and_position.json:2:13: camera.center: give either position"
cat >"$TMP/scenes/rigs/stereo.json" <<'EOF'
{"cameras": [
  {"name": "left", "intrinsics": {"fx": 40}},
  {"name": "right", "intrinsics": {"fx": 40}, "pose": {"translation": [0.5, 0, 0]}}]}
EOF
f=$(scene rig_file.json <<'EOF'
{"rig": "rigs/stereo.json",
 "objects": [{"type": "sphere", "center": [0, 0, 5], "radius": 1}]}
EOF
)
ok_render rig_file_renders_camera_0 "$f"
ok_render center_option --center 0,6,13 --look-at 0,0,1
bad_usage center_with_position "give either --position or --center" --center 0,6,13 --position 0,6,13
# the thesis's pinhole placed by --center at its pinhole (1 / tan 24 degrees
# ahead of its position) is the built-in camera: the same image
begin center_at_the_thesis_pinhole_is_the_built_in_camera
run 0 --width 64 --height 48 -o "$out/built-in.png"
"$BIN" --width 64 --height 48 --center 0,6.0501836937166988,13.964679343678641 \
	-o "$out/center.png" >/dev/null 2>&1 || bad "rendering with --center failed"
cmp -s "$out/built-in.png" "$out/center.png" || bad "the two images differ"
"$BIN" --width 64 --height 48 --center 0,7,16 -o "$out/moved.png" >/dev/null 2>&1 ||
	bad "rendering with --center 0,7,16 failed"
cmp -s "$out/built-in.png" "$out/moved.png" && bad "--center 0,7,16 is --position 0,7,16"
end

# The progress line (docs/rendering.md, "Progress"). A short render says
# only its summary; --progress shows the line from the first tile: to a
# file plain lines "sewerrt:  NN% done, R rays/s, T s left", on a terminal
# (script(1) gives one) a line redrawn with \r and erased before the
# summary (on stdout); --quiet says nothing, and with --progress is refused.
begin progress_line
run 0 --width 64 --height 48 --threads 2 -o "$out/short.png"
[ -s "$stderr" ] && bad "a short render printed a progress line"
grep -q 'short.png: 64x48, ' "$stdout" || bad "no summary"
run 0 --width 320 --height 240 --threads 1 --progress -o "$out/p.png"
grep -E -q '^sewerrt: +[0-9]{1,2}% done, [0-9.e+]+ rays/s, [0-9]+ s left$' "$stderr" ||
	bad "no plain progress line"
grep -q 'p.png: 320x240, ' "$stdout" || bad "no summary"
grep -q "$(printf '\r')" "$stderr" && bad "a carriage return in a file's progress lines"
run 0 --width 320 --height 240 --threads 1 --quiet -o "$out/q.png"
[ -s "$stderr" ] || [ -s "$stdout" ] && bad "--quiet said something"
run 2 --quiet --progress -o "$out/x.png"
says "give either --quiet or --progress"
if script -qec "'$BIN' --width 320 --height 240 --threads 1 --progress -o '$out/t.png'" \
	/dev/null >"$TMP/progress.tty" 2>&1; then
	# the line was drawn, then erased, then the summary written over it
	grep -q "$(printf '\rsewerrt: ')" "$TMP/progress.tty" || bad "no redrawn line on a terminal"
	grep -q "$(printf '\r\033\[Kt.png\|\r\033\[K.*t.png: 320x240')" "$TMP/progress.tty" ||
		bad "the line is not erased before the summary"
else
	bad "script(1) could not run the program on a terminal"
fi
end

# textures, the environment, targets, area lights (tests/cli_textures.sh)
. "$ROOT/tests/cli_textures.sh"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
