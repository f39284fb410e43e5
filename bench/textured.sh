# make bench's textured scene and area lights (sourced by bench/run.sh,
# whose helpers and variables it uses): bench/textured.json against its
# POV-Ray twin bench/textured.pov (the test grid image on the board, a
# rectangular area light of 4 x 4 samples, a point light), the images
# compared before the times are; then what the area light's samples cost,
# at 1, 4, 16 and 64 samples (the rest of the scene unchanged).

TW=${BENCH_TEXTURED_WIDTH:-$W}
TH=${BENCH_TEXTURED_HEIGHT:-$H}
TEX_ARGS="$HERE/textured.json --width $TW --height $TH"
# shellcheck disable=SC2086
tex1=$(timed "$REPEAT" "$LOGS/tex1.log" "$SRT" $TEX_ARGS --threads 1 -o "$OUT/tex.png") || {
	fail "textured scene, sewerrt, 1 thread" "$(last_err "$LOGS/tex1.log")"; tex1=""; }
# shellcheck disable=SC2086
texn=$(timed "$REPEAT" "$LOGS/texn.log" "$SRT" $TEX_ARGS --threads "$NT" -o "$OUT/tex_n.png") || {
	fail "textured scene, sewerrt, $NT threads" "$(last_err "$LOGS/texn.log")"; texn=""; }
if [ -n "$POV" ]; then
	# +L: the image_map's path is relative to bench/
	set -- +W"$TW" +H"$TH" -A -D +FN File_Gamma=sRGB +L"$HERE" "$HERE/textured.pov"
	tpov1=$(timed "$POV_REPEAT" "$LOGS/tpov1.log" "$POV" "$@" +WT1 +O"$OUT/tex_pov.png") || {
		fail "textured scene, POV-Ray, 1 thread" "$(grep -i error "$LOGS/tpov1.log" | head -n 1)"; tpov1=""; }
	tpovn=$(timed "$POV_REPEAT" "$LOGS/tpovn.log" "$POV" "$@" +WT"$NT" +O"$OUT/tex_pov_n.png") || {
		fail "textured scene, POV-Ray, $NT threads" "$(grep -i error "$LOGS/tpovn.log" | head -n 1)"; tpovn=""; }
	[ -n "$tpov1" ] && [ -n "$tex1" ] &&
		versus_pov "textured scene" "$OUT/tex.png" "$OUT/tex_pov.png" "$OUT/diff_tex_pov.png"
	[ -n "$tex1" ] && [ -n "$tpov1" ] &&
		row "textured scene ${TW}x$TH, 1 thread (s)" "$tex1" "$tpov1" "$(ratio "$tpov1" "$tex1")x" \
			"image_map + 4x4 area_light; whole process, median; ratio = POV / sewerrt"
	[ -n "$texn" ] && [ -n "$tpovn" ] &&
		row "textured scene ${TW}x$TH, $NT threads (s)" "$texn" "$tpovn" "$(ratio "$tpovn" "$texn")x" "whole process, median"
else
	[ -n "$tex1" ] && row "textured scene ${TW}x$TH, 1 thread (s)" "$tex1" "" "" "whole process, median (no POV-Ray)"
fi

# The area light's cost: the scene with its rectangle at n samples, on all
# threads, against the same scene with the rectangle as one point light.
# The copies live in $OUT: the image's path becomes absolute.
ROOT=$(cd "$HERE/.." && pwd)
variant() { sed "s|\"\\.\\./scenes/|\"$ROOT/scenes/|" "$HERE/textured.json" | sed "$1" >"$2"; }
variant 's/"shape": "rect", //; s/, "edge_u": \[[^]]*\]//; s/"edge_v": \[[^]]*\], "samples": 16,//' "$OUT/textured_point.json"
# shellcheck disable=SC2086
tpt=$(timed "$REPEAT" "$LOGS/tex_point.log" "$SRT" "$OUT/textured_point.json" --width "$TW" --height "$TH" \
	--threads "$NT" -o "$OUT/tex_point.png") || {
	fail "textured scene, the area light as a point" "$(last_err "$LOGS/tex_point.log")"; tpt=""; }
for n in 1 4 16 64; do
	variant "s/\"samples\": 16/\"samples\": $n/" "$OUT/textured_$n.json"
	if t=$(timed "$REPEAT" "$LOGS/tex_s$n.log" "$SRT" "$OUT/textured_$n.json" --width "$TW" --height "$TH" \
		--threads "$NT" -o "$OUT/tex_s$n.png"); then
		row "area light, $n samples, $NT threads (s)" "$t" "${tpt:-}" "$(ratio "$t" "${tpt:-0}")x" \
			"peer column: the light as one point light; ratio = area / point"
	else
		fail "area light, $n samples" "$(last_err "$LOGS/tex_s$n.log")"
	fi
done
