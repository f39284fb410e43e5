# The dataset row of make bench, sourced by bench/run.sh (its helpers and
# variables: SRT, POV, OUT, LOGS, NT, row, fail, skip, floor, timed, ratio).
# 100 frames of the default scene at 640 x 480 along an orbit: one
# `sewerrt dataset` process against the sum of its frames' render times
# (what one process saves: start-up, scene load and commit, threads), 100
# separate sewerrt processes, and POV-Ray's animation loop (+KFI/+KFF) over
# the same poses. BENCH_DATASET_FRAMES sets the count.

DS_N=${BENCH_DATASET_FRAMES:-100}
DS_W=640
DS_H=480
DS_OUT=$OUT/dataset
rm -rf "$DS_OUT"
mkdir -p "$DS_OUT"

# The orbit as a TUM trajectory: centre (15 sin a, 7, 1 + 15 cos a), looking
# at (0, 0, 1), camera frame x right, y down, z forward; the quaternion of
# the rotation whose columns are those axes (Shepperd's method).
awk -v n="$DS_N" 'BEGIN {
	pi = 3.14159265358979323846
	print "# timestamp tx ty tz qx qy qz qw: world_from_camera, an orbit for make bench"
	for (i = 0; i < n; i++) {
		a = 2 * pi * i / n
		px = 15 * sin(a); py = 7; pz = 1 + 15 * cos(a)
		fx = -px; fy = -py; fz = 1 - pz
		l = sqrt(fx * fx + fy * fy + fz * fz); fx /= l; fy /= l; fz /= l
		# right = forward x up(0, 1, 0), up = right x forward, down = -up
		rx = -fz; ry = 0; rz = fx
		l = sqrt(rx * rx + rz * rz); rx /= l; rz /= l
		ux = ry * fz - rz * fy; uy = rz * fx - rx * fz; uz = rx * fy - ry * fx
		m00 = rx; m01 = -ux; m02 = fx
		m10 = ry; m11 = -uy; m12 = fy
		m20 = rz; m21 = -uz; m22 = fz
		t = m00 + m11 + m22
		if (t > 0) {
			s = 2 * sqrt(1 + t); w = s / 4
			x = (m21 - m12) / s; y = (m02 - m20) / s; z = (m10 - m01) / s
		} else if (m00 > m11 && m00 > m22) {
			s = 2 * sqrt(1 + m00 - m11 - m22); x = s / 4
			w = (m21 - m12) / s; y = (m01 + m10) / s; z = (m02 + m20) / s
		} else if (m11 > m22) {
			s = 2 * sqrt(1 + m11 - m00 - m22); y = s / 4
			w = (m02 - m20) / s; x = (m01 + m10) / s; z = (m12 + m21) / s
		} else {
			s = 2 * sqrt(1 + m22 - m00 - m11); z = s / 4
			w = (m10 - m01) / s; x = (m02 + m20) / s; y = (m12 + m21) / s
		}
		l = sqrt(x * x + y * y + z * z + w * w)
		printf "%.6f %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", i / 30, px, py, pz, x / l, y / l, z / l, w / l
	}
}' >"$DS_OUT/orbit.tum"

DS_ARGS="--trajectory $DS_OUT/orbit.tum --width $DS_W --height $DS_H --depth $DEPTH --files png --export none --threads $NT"
# shellcheck disable=SC2086
ds_wall=$(timed "$REPEAT" "$LOGS/dataset.log" "$SRT" dataset -o "$DS_OUT/set" $DS_ARGS --overwrite) || {
	fail "dataset, one process" "$(last_err "$LOGS/dataset.log")"; ds_wall=""; }
ds_render=$(sed -n 's/.*(render \([0-9.]*\) s, writing \([0-9.]*\) s).*/\1/p' "$LOGS/dataset.log" | tail -n 1)
ds_write=$(sed -n 's/.*(render \([0-9.]*\) s, writing \([0-9.]*\) s).*/\2/p' "$LOGS/dataset.log" | tail -n 1)
ds_ratio=""
if [ -n "$ds_wall" ] && [ -n "$ds_render" ]; then
	row "dataset: $DS_N frames ${DS_W}x$DS_H, one process (s)" "$ds_wall" "" "" \
		"$(ratio "$DS_N" "$ds_wall") frames/s; whole process, median of $REPEAT"
	row "dataset: inside the process" "render $ds_render s" "" "" \
		"the last run: render $ds_render s, writing the PNGs $ds_write s (on its own thread, beside the next render), of $(tail -n 1 "$LOGS/dataset.log" | sed -n 's/.*, \([0-9.]*\) s (render.*/\1/p') s"
fi

# The same frames as separate processes, one frame each (the way without
# `sewerrt dataset`): once, as it is $DS_N processes.
if "$SRT" --help 2>/dev/null | grep -q -- '--center'; then
	t0=$(now)
	sep_ok=1
	sum=0
	while read -r stamp px py pz qx qy qz qw; do
		case $stamp in '#'*) continue ;; esac
		"$SRT" --center "$px,$py,$pz" --look-at 0,0,1 --up 0,1,0 --width $DS_W --height $DS_H \
			--depth $DEPTH --threads "$NT" -o "$DS_OUT/sep.png" >"$LOGS/sep.log" 2>&1 ||
			{ sep_ok=0; break; }
		# the frame's render time, as the program reports it ("..., T s")
		t=$(sed -n 's/.*rays (.*), \([0-9.][0-9.]*\) s$/\1/p' "$LOGS/sep.log" | tail -n 1)
		sum=$(awk -v a="$sum" -v b="${t:-0}" 'BEGIN { printf "%.4f", a + b }')
	done <"$DS_OUT/orbit.tum"
	t1=$(now)
	if [ $sep_ok = 1 ]; then
		sep=$(elapsed "$t0" "$t1")
		row "dataset: $DS_N separate sewerrt processes (s)" "$sep" "" "$(ratio "$sep" "$ds_wall")x" \
			"one run; ratio = separate / one dataset process; their render times sum to $sum s"
		[ -n "$ds_wall" ] && ds_ratio=$(ratio "$ds_wall" "$sum") &&
			row "dataset: one process / its frames' render times" "${ds_ratio}x" "" "" \
				"one dataset process (median) over the sum of the same frames' render times in separate runs"
	else
		fail "dataset: separate processes" "$(last_err "$LOGS/sep.log")"
	fi
else
	skip "dataset: separate processes" "this sewerrt has no --center"
fi

floor "dataset: one process / the sum of its frames' render times" "$ds_ratio" "<=" 1.1

if [ -n "$POV" ]; then
	mkdir -p "$DS_OUT/pov"
	last=$((DS_N - 1))
	set -- +W"$DS_W" +H"$DS_H" -A -D +FN File_Gamma=sRGB +KFI0 +KFF"$last" +KI0 +KF"$last" \
		Declare=Orbit_frames="$DS_N" +WT"$NT" "$HERE/thesis.pov" +O"$DS_OUT/pov/frame.png"
	pov_ds=$(timed "$POV_REPEAT" "$LOGS/pov_dataset.log" "$POV" "$@") || {
		fail "dataset: POV-Ray animation" "$(grep -i error "$LOGS/pov_dataset.log" | head -n 1)"; pov_ds=""; }
	if [ -n "$pov_ds" ] && [ -n "$ds_wall" ]; then
		row "dataset: POV-Ray +KFI0 +KFF$last, $NT threads (s)" "$ds_wall" "$pov_ds" \
			"$(ratio "$pov_ds" "$ds_wall")x" \
			"sewerrt $(ratio "$DS_N" "$ds_wall") frames/s, POV-Ray $(ratio "$DS_N" "$pov_ds") frames/s; median of $POV_REPEAT; ratio = POV / sewerrt"
		first_pov=$(ls "$DS_OUT/pov" | head -n 1)
		first_ours=$(ls "$DS_OUT/set/cam0/color" | head -n 1)
		if cmp=$("$OUT/imgcmp" "$DS_OUT/set/cam0/color/$first_ours" "$DS_OUT/pov/$first_pov" 2>&1); then
			row "dataset: frame 0, sewerrt vs POV-Ray image" \
				"PSNR $(printf '%s' "$cmp" | sed -n 's/.*psnr=\([^ ]*\).*/\1/p') dB" "" "" \
				"the same pose in both: the orbit agrees"
		else
			fail "dataset: frame 0 image comparison" "$cmp"
		fi
	fi
else
	skip "dataset: POV-Ray animation" "povray is not installed"
fi
