# make bench's cost-growth rows (sourced by bench/run.sh, whose helpers and
# variables it uses): how the render time grows with the number of objects
# and of lights, so that a user sees the BVH at work. Time a ray should grow
# like log n, not n.
#
# - spheres: n = 10, 1 000, 100 000 spheres on a jittered grid filling a
#   10-unit cube in front of the camera (radius 0.35 of a cell), one point
#   light, diffuse only, depth 1; against POV-Ray's trace time on the same
#   spheres (bench/growth.sh writes both scenes), the images compared.
# - triangles: a bumpy height field of 2 k^2 triangles, k = 22, 224, 707
#   (968, 100 352 and 999 698 triangles), as an ASCII PLY read through
#   assimp; sewerrt alone.
# - lights: the 1 000 spheres under 1, 4, 16 and 64 point lights of the
#   same total intensity on a ring above the camera.
# The times are the renders' own (the program's summary line; POV-Ray's
# "Trace Time"): parsing a 100 000-object scene is not what this measures.

GW=${BENCH_GROWTH_WIDTH:-640}
GH=${BENCH_GROWTH_HEIGHT:-360}
G_SPHERES=${BENCH_GROWTH_SPHERES:-10 1000 100000}
G_FIELDS=${BENCH_GROWTH_FIELDS:-22 224 707}
G_LIGHTS=${BENCH_GROWTH_LIGHTS:-1 4 16 64}
GROW=$OUT/growth
mkdir -p "$GROW"

# spheres N NLIGHTS BASE: writes BASE.json (sewerrt) and BASE.pov (POV-Ray,
# z negated as in bench/thesis.pov) with the same N spheres and NLIGHTS
# lights; the positions come from one LCG, so both files agree exactly.
spheres() {
	awk -v n="$1" -v nl="$2" -v json="$3.json" -v pov="$3.pov" 'BEGIN {
		k = 1; while (k * k * k < n) k++
		cell = 10 / k; r = 0.35 * cell; seed = 12345
		fd = 0.001; total = 900
		printf "{\"render\": {\"max_depth\": 1, \"background\": [0.1, 0.1, 0.15], \"ambient\": [1, 1, 1]},\n" >json
		printf " \"camera\": {\"type\": \"pinhole\", \"position\": [0, 0, 25], \"look_at\": [0, 0, 0], \"real_width\": 2, \"fov\": 48},\n" >json
		printf " \"materials\": {\"m\": {\"color\": [0.8, 0.7, 0.6], \"ambient\": 0.1, \"diffuse\": 0.9, \"specular\": 0}},\n" >json
		printf " \"lights\": [\n" >json
		printf "#version 3.7;\nglobal_settings { assumed_gamma 1.0 ambient_light rgb <1, 1, 1> max_trace_level 2 }\n" >pov
		printf "background { rgb <0.1, 0.1, 0.15> }\n" >pov
		printf "camera { perspective location <0, 0, %.17g> up y right x * image_width / image_height angle 48 look_at <0, 0, 0> }\n", \
			-(25 - 1 / (sin(24 * 3.14159265358979 / 180) / cos(24 * 3.14159265358979 / 180))) >pov
		for (l = 0; l < nl; l++) {
			a = 2 * 3.14159265358979 * l / nl
			x = 12 * cos(a); y = 15; z = 20 + 12 * sin(a)
			printf "  {\"position\": [%.17g, %.17g, %.17g], \"intensity\": %.17g, \"falloff\": \"inverse_square\"}%s\n", \
				x, y, z, total / nl, l + 1 < nl ? "," : "" >json
			printf "light_source { <%.17g, %.17g, %.17g> rgb %.17g fade_distance %g fade_power 2 }\n", \
				x, y, -z, total / nl / (2 * fd * fd), fd >pov
		}
		printf " ],\n \"objects\": [\n" >json
		printf "#declare T = texture { pigment { rgb <0.8, 0.7, 0.6> } finish { ambient 0.1 diffuse 0.9 } }\n" >pov
		printf "union {\n" >pov
		for (i = 0; i < n; i++) {
			c[0] = i % k; c[1] = int(i / k) % k; c[2] = int(i / (k * k))
			for (d = 0; d < 3; d++) {
				seed = (seed * 1103515245 + 12345) % 2147483648
				p[d] = -5 + cell * (c[d] + 0.5 + 0.3 * (seed / 2147483648 - 0.5))
			}
			printf "  {\"type\": \"sphere\", \"center\": [%.17g, %.17g, %.17g], \"radius\": %.17g, \"material\": \"m\"}%s\n", \
				p[0], p[1], p[2], r, i + 1 < n ? "," : "" >json
			printf "  sphere { <%.17g, %.17g, %.17g>, %.17g }\n", p[0], p[1], -p[2], r >pov
		}
		printf " ]}\n" >json
		printf "  texture { T }\n}\n" >pov
	}'
}

# heightfield K FILE: a (K + 1)^2-vertex grid over [-5, 5]^2 in x-y, bumped
# in z, as 2 K^2 triangles (ASCII PLY).
heightfield() {
	awk -v k="$1" 'BEGIN {
		printf "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n", (k + 1) * (k + 1)
		printf "element face %d\nproperty list uchar int vertex_indices\nend_header\n", 2 * k * k
		for (j = 0; j <= k; j++)
			for (i = 0; i <= k; i++) {
				x = -5 + 10 * i / k; y = -5 + 10 * j / k
				printf "%.6f %.6f %.6f\n", x, y, 0.6 * sin(1.3 * x) * cos(1.1 * y)
			}
		for (j = 0; j < k; j++)
			for (i = 0; i < k; i++) {
				a = j * (k + 1) + i; b = a + 1; c = a + k + 1; d = c + 1
				printf "3 %d %d %d\n3 %d %d %d\n", a, b, d, a, d, c
			}
	}' >"$2"
}

pov_trace_time() { sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p' "$1" | tail -n 1; }

first_ns="" first_n=""
for n in $G_SPHERES; do
	spheres "$n" 1 "$GROW/spheres_$n"
	# shellcheck disable=SC2086
	t=$(render_time "$REPEAT" "$LOGS/growth_s$n.log" "$SRT" "$GROW/spheres_$n.json" \
		--width "$GW" --height "$GH" --threads 1 -o "$GROW/spheres_$n.png") || {
		fail "growth: $n spheres" "$(last_err "$LOGS/growth_s$n.log")"; continue; }
	ns=$(awk -v t="$t" -v p="$((GW * GH))" 'BEGIN { printf "%.3g", 1e9 * t / p }')
	[ -z "$first_ns" ] && first_ns=$ns first_n=$n
	pt="" note="ns a primary ray $ns"
	if [ -n "$POV" ]; then
		ptimes=""
		k=0
		while [ "$k" -lt "$POV_REPEAT" ]; do
			"$POV" +W"$GW" +H"$GH" -A -D +FN File_Gamma=sRGB +WT1 "$GROW/spheres_$n.pov" \
				+O"$GROW/spheres_${n}_pov.png" >"$LOGS/growth_pov$n.log" 2>&1 || break
			ptimes="$ptimes $(pov_trace_time "$LOGS/growth_pov$n.log")"
			k=$((k + 1))
		done
		# shellcheck disable=SC2086
		[ "$k" -eq "$POV_REPEAT" ] && pt=$(median $ptimes)
		if [ -n "$pt" ] && cmp=$("$OUT/imgcmp" "$GROW/spheres_$n.png" "$GROW/spheres_${n}_pov.png" 2>&1); then
			note="$note; images: $(printf '%s' "$cmp" | sed -n 's/.*\(psnr=[^ ]*\).*/\1/p') dB"
		fi
	fi
	row "growth: $n spheres, 1 thread, render (s)" "$t" "${pt:-}" "$(ratio "${pt:-0}" "$t")x" \
		"$note; peer: POV-Ray's trace time; ratio = POV / sewerrt"
	last_ns=$ns last_n=$n
done
[ -n "$first_ns" ] && [ -n "${last_ns:-}" ] &&
	row "growth: time a primary ray, $first_n -> $last_n spheres" \
		"$(ratio "$last_ns" "$first_ns")x" "" "" \
		"$(awk -v a="$first_n" -v b="$last_n" 'BEGIN { printf "%gx the objects; log2 grows %.3gx", b / a, log(b) / log(a) }')"

for k in $G_FIELDS; do
	tris=$((2 * k * k))
	heightfield "$k" "$GROW/field_$k.ply"
	cat >"$GROW/field_$k.json" <<EOF
{"render": {"max_depth": 1, "background": [0.1, 0.1, 0.15], "ambient": [1, 1, 1]},
 "camera": {"type": "pinhole", "position": [0, -9, 9], "look_at": [0, 0, 0], "real_width": 2, "fov": 60},
 "materials": {"m": {"color": [0.6, 0.7, 0.5], "ambient": 0.1, "diffuse": 0.9}},
 "lights": [{"position": [5, -5, 15], "intensity": 400, "falloff": "inverse_square"}],
 "objects": [{"type": "mesh", "file": "field_$k.ply", "material": "m"}]}
EOF
	if t=$(render_time "$REPEAT" "$LOGS/growth_t$k.log" "$SRT" "$GROW/field_$k.json" \
		--width "$GW" --height "$GH" --threads 1 -o "$GROW/field_$k.png"); then
		row "growth: $tris triangles, 1 thread, render (s)" "$t" "" "" \
			"ns a primary ray $(awk -v t="$t" -v p="$((GW * GH))" 'BEGIN { printf "%.3g", 1e9 * t / p }')"
	else
		fail "growth: $tris triangles" "$(last_err "$LOGS/growth_t$k.log")"
	fi
done

for nl in $G_LIGHTS; do
	spheres 1000 "$nl" "$GROW/lights_$nl"
	if t=$(render_time "$REPEAT" "$LOGS/growth_l$nl.log" "$SRT" "$GROW/lights_$nl.json" \
		--width "$GW" --height "$GH" --threads 1 -o "$GROW/lights_$nl.png"); then
		row "growth: 1000 spheres, $nl lights, 1 thread, render (s)" "$t" "" "" \
			"$(sed -n 's/.*(\([0-9]*\) primary.* \([0-9]*\) shadow).*/\1 primary, \2 shadow rays/p' "$LOGS/growth_l$nl.log" | tail -n 1)"
	else
		fail "growth: $nl lights" "$(last_err "$LOGS/growth_l$nl.log")"
	fi
done
