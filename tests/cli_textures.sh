# End-to-end cases of textures, the environment, calibration targets and
# area lights in scene files (docs/scene-format.md), sourced by
# tests/cli_test.sh (its BIN, TMP, ROOT, scene, bad_input, begin, run, ...).
# Each bad input: one line naming the file, the line and column and the
# field, exit 1, nothing written.

TEX=$ROOT/tests/data/textures

# tex_scene NAME TEXTURE: a scene of one sphere whose material's texture
# is TEXTURE (a JSON object), defined as "brick" in "textures".
tex_scene() {
	scene "$1" <<EOF
{
  "textures": {
    "brick": $2
  },
  "materials": {"wall": {"texture": "brick"}},
  "objects": [{"type": "sphere", "radius": 1, "material": "wall"}]
}
EOF
}

f=$(tex_scene tex_missing.json "{\"image\": \"$TEX/no_such.png\"}")
bad_input texture_missing_image "$f" "tex_missing.json:3:14: textures.brick: " "no_such.png"

for kind in truncated random huge; do
	f=$(tex_scene "tex_$kind.json" "{\"image\": \"$TEX/$kind.png\"}")
	bad_input "texture_${kind}_png" "$f" "tex_$kind.json:3:14: textures.brick: " "$kind.png"
done

f=$(scene tex_unknown_name.json <<'EOF'
{
  "textures": {"brick": {"pattern": "checker"}},
  "materials": {"wall": {"texture": "brik"}},
  "objects": [{"type": "sphere", "radius": 1, "material": "wall"}]
}
EOF
)
bad_input texture_unknown_name "$f" \
	'tex_unknown_name.json:3:37: materials.wall.texture: unknown texture "brik" (did you mean "brick"?)'

f=$(tex_scene tex_wrap.json '{"pattern": "checker", "wrap": "tile"}')
bad_input texture_wrong_wrap "$f" \
	'tex_wrap.json:3:45: textures.brick.wrap: unknown wrap mode "tile" (expected one of: repeat, clamp, mirror)'

f=$(tex_scene tex_both.json "{\"image\": \"$TEX/small.png\", \"pattern\": \"grid\"}")
bad_input texture_image_and_pattern "$f" 'textures.brick.pattern: give either "image"'

f=$(tex_scene tex_uv.json '{"pattern": "checker", "uv": {"scale": [2, 0]}}')
bad_input texture_singular_uv "$f" 'tex_uv.json:3:53: textures.brick.uv.scale: '

# a mesh without texture coordinates: its own textured material, and one
# the scene gives it
f=$(scene mesh_no_uv.json <<EOF
{"objects": [{"type": "mesh", "file": "$TEX/quad_no_uv.obj"}]}
EOF
)
bad_input texture_mesh_without_uv "$f" "mesh_no_uv.json:1:39: objects[0].file: " \
	"quad_no_uv.obj: mesh 0" 'material "painted" has a texture, but the mesh has no texture coordinates'

f=$(scene mesh_no_uv_given.json <<EOF
{"textures": {"t": {"pattern": "checker"}},
 "objects": [{"type": "mesh", "file": "$ROOT/tests/data/json/tri.obj", "material": {"texture": "t"}}]}
EOF
)
bad_input texture_given_to_mesh_without_uv "$f" "mesh_no_uv_given.json:2:" \
	"objects[0].material: " "tri.obj: the mesh has no texture coordinates"

# an OBJ whose MTL's map_Kd is missing: the file and the material named
f=$(scene mesh_missing_map.json <<EOF
{"objects": [{"type": "mesh", "file": "$TEX/quad_missing.obj"}]}
EOF
)
bad_input texture_mtl_map_missing "$f" "mesh_missing_map.json:1:39: objects[0].file: " \
	'quad_missing.obj: material "rusty": texture "no_such_texture.png": ' "no_such_texture.png"

# the fallback, asked for: the stand-in and one warning, the image written
f=$(scene mesh_fallback.json <<EOF
{"objects": [{"type": "mesh", "file": "$TEX/quad_missing.obj", "texture_fallback": true}]}
EOF
)
begin texture_fallback_warns
run 0 "$f" --width 32 --height 24 -o "$out/img.png"
lines=$(grep -c '^sewerrt: warning: .*quad_missing.obj: material "rusty": texture "no_such_texture.png"' "$stderr")
[ "$lines" -eq 1 ] || bad "$lines warnings naming the mesh, material and texture, wanted 1"
is_png "$out/img.png"
end

f=$(tex_scene tex_fallback.json "{\"image\": \"$TEX/random.png\", \"fallback\": true}")
begin texture_image_fallback_warns
run 0 "$f" --width 32 --height 24 -o "$out/img.png"
lines=$(grep -c '^sewerrt: warning: .*random.png' "$stderr")
[ "$lines" -eq 1 ] || bad "$lines warnings naming random.png, wanted 1"
is_png "$out/img.png"
end

# ---- the other keys --------------------------------------------------------

f=$(scene light_radius_on_point.json <<'EOF'
{"lights": [{"position": [0, 5, 0], "radius": 1}]}
EOF
)
bad_input light_radius_on_point_light "$f" \
	'light_radius_on_point.json:1:37: lights[0].radius: is for a "sphere" light, not a "point" one'

f=$(scene rect_needs_edges.json <<'EOF'
{"lights": [{"position": [0, 5, 0], "shape": "rect", "edge_u": [1, 0, 0]}]}
EOF
)
bad_input rect_light_needs_edge_v "$f" \
	'rect_needs_edges.json:1:13: lights[0]: missing "edge_v", which a rect light needs'

f=$(scene env_unknown.json <<'EOF'
{"environment": {"texture": "sky", "intensity": 2}}
EOF
)
bad_input environment_unknown_texture "$f" \
	'env_unknown.json:1:29: environment.texture: unknown texture "sky" ("textures" defines none)'

f=$(scene target_rows.json <<'EOF'
{"objects": [{"type": "target", "rows": 1, "cols": 5, "square": 0.1}]}
EOF
)
bad_input target_one_row "$f" \
	'target_rows.json:1:41: objects[0].rows: must be an integer from 2 to 1000, got 1'

# ---- the corners of a calibration target -----------------------------------

f=$(scene target.json <<'EOF'
{
  "render": {"width": 160, "height": 120},
  "camera": {"type": "pinhole", "center": [0, 2, 0], "look_at": [0, 0, 0],
             "up": [0, 0, -1], "fov": 60},
  "objects": [{"type": "target", "rows": 4, "cols": 6, "square": 0.25, "margin": 0.1}]
}
EOF
)
# seen from straight above, -z up the image: the corners' world and pixel
# positions by hand (a pinhole of 60 degrees across 160 pixels has
# f = 80 / tan(30 deg) = 138.564 pixels, 69.282 a unit on the board 2 away)
begin target_corners_and_yaml
run 0 "$f" -o "$out/img.png" --corners "$out/corners.json" --target-yaml "$out/target.yaml"
is_png "$out/img.png"
/usr/bin/python3 - "$out/corners.json" "$out/target.yaml" <<'EOF' >>"$stderr" 2>&1 ||
import json, sys
c = json.load(open(sys.argv[1]))
t = c["targets"][0]
assert (t["inner_rows"], t["inner_cols"], len(t["corners"])) == (3, 5, 15), t
assert abs(t["square"] - 0.25) < 1e-12
k = 80 / 0.57735026918962576 / 2
for p in t["corners"]:
    x, y, z = p["world"]
    assert abs(x - (-0.5 + 0.25 * p["col"])) < 1e-12 and abs(y) < 1e-12, p
    assert abs(z - (-0.25 + 0.25 * p["row"])) < 1e-12, p
    u, v = p["pixel"]
    assert p["visible"] and abs(u - (80 + k * x)) < 1e-6 and abs(v - (60 + k * z)) < 1e-6, p
y = open(sys.argv[2]).read()
for line in ("target_type: 'checkerboard'", "targetCols: 5", "targetRows: 3"):
    assert line + "\n" in y, (line, y)
assert "rowSpacingMeters: 0.25" in y and "colSpacingMeters: 0.25" in y, y
# read as Kalibr reads its target file: PyYAML
import yaml
k = yaml.safe_load(y)
assert k == {"target_type": "checkerboard", "targetCols": 5, "targetRows": 3,
             "rowSpacingMeters": 0.25, "colSpacingMeters": 0.25}, k
EOF
	bad "the corners are not where they should be"
left=$(ls -A "$out" | tr '\n' ' ')
[ "$left" = "corners.json img.png target.yaml " ] || bad "the folder holds $left"
end

# two targets, the second behind the camera: its corners are not seen;
# one YAML for each, numbered in object order; the first of 2 columns,
# whose single line of corners is told apart from a row
f=$(scene two_targets.json <<'EOF'
{
  "render": {"width": 64, "height": 48},
  "camera": {"type": "pinhole", "center": [0, 2, 0], "look_at": [0, 0, 0], "up": [0, 0, -1]},
  "objects": [{"type": "target", "rows": 3, "cols": 2, "square": 0.2},
              {"type": "sphere", "radius": 0.1, "pivot": {"translate": [5, 0, 0]}},
              {"type": "target", "rows": 5, "cols": 4, "square": 0.1, "pivot": {"translate": [0, 4, 0]}}]
}
EOF
)
begin target_corners_unseen_and_numbered
run 0 "$f" -o "$out/img.png" --corners "$out/c.json" --target-yaml "$out/t.yaml"
/usr/bin/python3 - "$out" <<'EOF' >>"$stderr" 2>&1 || bad "the corner files are wrong"
import json, sys
d = sys.argv[1]
c = json.load(open(d + "/c.json"))
a, b = c["targets"]
assert (a["object"], a["inner_rows"], a["inner_cols"], a["visible"]) == (0, 2, 1, 2), a
assert [(p["row"], p["col"]) for p in a["corners"]] == [(0, 0), (1, 0)], a
assert (b["object"], b["inner_rows"], b["inner_cols"], b["visible"]) == (2, 4, 3, 0), b
assert all(p["pixel"] is None and p["visible"] is False for p in b["corners"]), b
assert "targetCols: 1\ntargetRows: 2\n" in open(d + "/t-0.yaml").read()
y = open(d + "/t-1.yaml").read()
assert "targetCols: 3\ntargetRows: 4\n" in y and "rowSpacingMeters: 0.1" in y, y
EOF
left=$(ls -A "$out" | tr '\n' ' ')
[ "$left" = "c.json img.png t-0.yaml t-1.yaml " ] || bad "the folder holds $left"
end

# a corner file that cannot be written is refused before the render
begin corners_unwritable
mkdir "$out/folder"
run 1 "$f" -o "$out/img.png" --corners "$out/folder"
one_error_line
says "folder: cannot write: it is a folder"
[ "$(ls -A "$out")" = folder ] || bad "left behind: $(ls -A "$out" | tr '\n' ' ')"
run 1 "$f" -o "$out/img.png" --target-yaml "$out/no/t.yaml"
one_error_line
says "t-0.yaml: cannot write in "
[ "$(ls -A "$out")" = folder ] || bad "left behind: $(ls -A "$out" | tr '\n' ' ')"
end

# --corners and a one-target --target-yaml naming one file: refused before
# the render (it was found after it, as the second temporary's "File exists")
f1=$(scene one_target.json <<'EOF'
{"render": {"width": 32, "height": 24},
 "objects": [{"type": "target", "rows": 3, "cols": 3, "square": 0.2}]}
EOF
)
begin corners_and_yaml_one_file
run 1 "$f1" -o "$out/img.png" --corners "$out/c.json" --target-yaml "$out/c.json"
one_error_line
says "c.json: named for two outputs"
[ -z "$(ls -A "$out")" ] || bad "left behind: $(ls -A "$out" | tr '\n' ' ')"
end

begin corners_without_target
run 1 "$THESIS" --width 32 --height 24 -o "$out/img.png" --corners "$out/c.json"
one_error_line
says "--corners: the scene has no calibration target"
nothing_written
end

bad_usage corners_not_for_preview "not for the preview window" --preview --corners x.json

# OpenCV's chessboard detector against the pixels --corners writes, through
# a pinhole and the equidistant fisheye (tests/target_corners.py)
begin target_corners_match_opencv
mkdir "$out/work"
/usr/bin/python3 "$ROOT/tests/target_corners.py" "$BIN" "$out/work" >"$stdout" 2>"$stderr" ||
	bad "$(cat "$stdout")"
sed -e 's/^/    /' "$stdout"
end

# ---- textures that load ------------------------------------------------------

# An OBJ quad whose map_Kd is small.png (8 x 8: left half red, right half
# blue, top row green), seen from above with -z up the image: uv (0, 0) at
# the image's bottom-left, so red on the left, blue on the right, green at
# the top; and a board with the same image by a path relative to the
# scene's folder, nearest texels, seen the same way.
cp "$TEX/small.png" "$TMP/scenes/small.png"
for what in mesh board; do
	if [ $what = mesh ]; then
		obj="{\"type\": \"mesh\", \"file\": \"$TEX/quad_uv.obj\"}"
	else
		obj='{"type": "board", "width": 1, "material": {"texture": {"image": "small.png", "filter": "nearest"}}}'
	fi
	f=$(scene "textured_$what.json" <<EOF
{"render": {"width": 80, "height": 80, "ambient": [1, 1, 1]},
 "camera": {"type": "pinhole", "center": [0, 2, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 30},
 "objects": [$obj]}
EOF
)
	begin "texture_on_${what}_oriented"
	run 0 "$f" -o "$out/img.png" --quiet
	/usr/bin/python3 - "$out/img.png" <<'EOF' >>"$stderr" 2>&1 || bad "the texture is not where it should be"
import sys, cv2
img = cv2.imread(sys.argv[1])  # BGR
def colour(x, y):
    b, g, r = (int(v) for v in img[y, x])
    return "red" if r > 2 * max(g, b) else "blue" if b > 2 * max(r, g) else \
        "green" if g > 2 * max(r, b) else "other (%d, %d, %d)" % (r, g, b)
# the quad spans pixels 3 to 77 (the pinhole's 30 degrees across 80 pixels
# frame 2 tan 15 deg = 0.536 units at 1 unit: 1.07 units 2 away), the green
# row the top 9 of them
for (x, y), want in (((20, 50), "red"), ((60, 50), "blue"), ((20, 7), "green"),
                     ((60, 7), "green"), ((20, 70), "red")):
    got = colour(x, y)
    assert got == want, ((x, y), got, want)
EOF
	end
done

# a .glb's embedded image (the Cesium logo: blue sky, green hills)
f=$(scene glb.json <<'EOF'
{"render": {"width": 96, "height": 96},
 "camera": {"type": "pinhole", "center": [0, 0, 2.2], "look_at": [0, 0, 0], "fov": 40},
 "lights": [{"position": [0, 0, 5]}],
 "objects": [{"type": "mesh", "file": "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"}]}
EOF
)
begin texture_embedded_in_glb
run 0 "$f" -o "$out/img.png" --quiet
[ -s "$stderr" ] && bad "a warning: $(cat "$stderr")"
/usr/bin/python3 - "$out/img.png" <<'EOF' >>"$stderr" 2>&1 || bad "no logo on the box"
import sys, cv2, numpy as np
img = cv2.imread(sys.argv[1]).astype(int)
b, g, r = img[..., 0], img[..., 1], img[..., 2]
blue = np.mean((b > r + 40) & (b > g))
green = np.mean((g > r + 20) & (g > b + 20))
assert blue > 0.05 and green > 0.05, (blue, green)
EOF
end

# assimp's own test model with textures (Debian assimp-testmodels): the
# spider's five JPEG textures (map_Kd with Windows paths, ".\SpiderTex.jpg")
# come through. The same spider with one flat material is the control: the
# textured render differs inside the object and has the textures' detail
# (mean gradient well above the flat one's, which has shading alone).
for kind in textured flat; do
	material=""
	[ "$kind" = flat ] && material=', "material": {"color": [0.5, 0.4, 0.3]}'
	scene "spider_$kind.json" <<EOF >/dev/null
{"render": {"width": 160, "height": 120, "ambient": [0.5, 0.5, 0.5], "background": [0, 0, 0]},
 "camera": {"type": "pinhole", "position": [0, 60, 160], "look_at": [0, 0, 0], "fov": 50},
 "lights": [{"position": [50, 200, 200], "intensity": 1}],
 "objects": [{"type": "mesh", "file": "/usr/share/assimp/models/OBJ/spider.obj"$material}]}
EOF
done
begin texture_assimp_spider_obj
run 0 "$TMP/scenes/spider_textured.json" -o "$out/tex.png" --quiet
[ -s "$stderr" ] && bad "a warning: $(cat "$stderr")"
run 0 "$TMP/scenes/spider_flat.json" -o "$out/flat.png" --quiet
/usr/bin/python3 - "$out/tex.png" "$out/flat.png" <<'PY' >>"$stderr" 2>&1 || bad "the spider's textures do not show"
import sys, cv2, numpy as np
tex, flat = (cv2.imread(p).astype(float) for p in sys.argv[1:3])
inside = (tex.sum(2) > 0) & (flat.sum(2) > 0)
assert inside.mean() > 0.2, inside.mean()
differ = (np.abs(tex - flat).max(2) > 24)[inside].mean()
def detail(img):
    g = cv2.cvtColor(img.astype(np.uint8), cv2.COLOR_BGR2GRAY).astype(float)
    gx, gy = np.abs(np.diff(g, axis=1))[:-1, :], np.abs(np.diff(g, axis=0))[:, :-1]
    m = inside[:-1, :-1] & inside[1:, :-1] & inside[:-1, 1:]
    return (gx + gy)[m].mean()
def spread(img):
    s = img.sum(2)[inside] + 1e-9
    return np.hypot(np.std(img[..., 2][inside] / s), np.std(img[..., 1][inside] / s))
dt, df = spread(tex), spread(flat)
assert differ > 0.5 and dt > 3 * df, (differ, dt, df)
print("differ", differ, "chromaticity spread", dt, df)
PY
end
