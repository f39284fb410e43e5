#!/bin/sh
# The driver of `make bench` (mk/bench.mk builds the tools first). Runs
# sewerrt and its peers in the same run on this machine, prints medians and
# ratios, and writes the table to $BUILD/bench/results.md. A peer, mesh or
# option that is missing gives a "skipped: why" row, never silence; a
# command that fails gives a "failed: why" row and exit status 1.
# docs/benchmarks.md says what each row measures.
set -u

BUILD=${BUILD:-build}
OUT=$BUILD/bench
LOGS=$OUT/logs
SRT=$BUILD/sewerrt
REPEAT=${BENCH_REPEAT:-5}
POV_REPEAT=${BENCH_POV_REPEAT:-3}
RAY_REPEAT=${BENCH_RAY_REPEAT:-5}
BUILD_REPEAT=${BENCH_BUILD_REPEAT:-3}
SIDE=${BENCH_SIDE:-1024}
MESHES=${BENCH_MESHES:-bunny dragon}
W=${BENCH_WIDTH:-1920}
H=${BENCH_HEIGHT:-1080}
DEPTH=5
NT=${BENCH_THREADS:-$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)}
HERE=$(dirname "$0")
mkdir -p "$LOGS" || exit 1
RESULTS=$OUT/results.md
ROWS=$OUT/rows.md
FLOORS=$OUT/floors.md
: >"$ROWS"
: >"$FLOORS"
failed=0

say() { printf '%s\n' "$*"; }

# row WHAT SEWERRT PEER RATIO NOTE: one line of the results table
row() {
	printf '| %s | %s | %s | %s | %s |\n' "$1" "$2" "$3" "$4" "$5" >>"$ROWS"
	printf '  %-50s %-16s %-16s %-10s %s\n' "$1" "$2" "$3" "$4" "$5"
}
skip() {
	row "$1" "skipped" "" "" "$2"
}
fail() {
	row "$1" "failed" "" "" "$2"
	failed=1
}
# floor WHAT VALUE OP LIMIT WHY-IF-MISSED: met / MISSED / skipped
floor() {
	if [ -z "$2" ]; then
		verdict="skipped"
	elif awk -v v="$2" -v l="$4" -v op="$3" \
		'BEGIN { exit !((op == ">=") ? (v + 0 >= l + 0) : (v + 0 <= l + 0)) }'; then
		verdict="met"
	else
		verdict="MISSED"
	fi
	printf '| %s | %s | %s %s | %s |\n' "$1" "${2:-–}" "$3" "$4" "$verdict" >>"$FLOORS"
	[ "$verdict" = MISSED ]
}

# profile NAME CMD...: for a missed floor, where the time goes: the top of a
# flat perf profile of one run of CMD, and how many CPUs it kept busy
# (BENCH_PROFILE=0 turns this off). Appended to the report.
PROFILES=$OUT/profiles.md
: >"$PROFILES"
profile() {
	name=$1
	shift
	[ "${BENCH_PROFILE:-1}" = 0 ] && return 0
	if ! command -v perf >/dev/null 2>&1; then
		printf '\n### %s\n\nno profile: perf is not installed (Debian package linux-perf)\n' "$name" >>"$PROFILES"
		return 0
	fi
	data=$OUT/perf.data
	if ! perf record -q -F 999 -o "$data" "$@" >"$LOGS/perf.log" 2>&1 ||
	   ! perf stat -e task-clock -o "$LOGS/perf_stat.txt" "$@" >/dev/null 2>&1; then
		printf '\n### %s\n\nno profile: perf failed: %s\n' "$name" "$(last_err "$LOGS/perf.log")" >>"$PROFILES"
		return 0
	fi
	{
		# shellcheck disable=SC2016
		printf '\n### %s\n\n`%s`: %s CPUs utilized\n\n```\n' "$name" "$*" \
			"$(sed -n 's/.*# *\([0-9.]*\) CPUs utilized.*/\1/p' "$LOGS/perf_stat.txt")"
		perf report -i "$data" --stdio --no-children --sort dso,symbol 2>/dev/null |
			grep '%' | grep -v '^#' | sed 's/[ -]*$//' | head -n 15
		printf '```\n'
	} >>"$PROFILES"
	rm -f "$data"
}

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.4f", b - a }'; }
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 }
	END { if (NR == 0) exit 1; if (NR % 2) printf "%.4f", v[(NR + 1) / 2];
	      else printf "%.4f", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b + 0 == 0) print "–"; else printf "%.3g", a / b }'; }
# key FILE NAME: the value of NAME=... in a harness's output
key() { sed -n "s/^$2=//p" "$1" | head -n 1; }
last_err() { tail -n 1 "$1" 2>/dev/null | cut -c1-160; }

# timed N LOG CMD...: runs CMD N times, prints the median wall time of the
# whole process; returns 1 (and leaves the output in LOG) when a run fails.
timed() {
	n=$1 log=$2
	shift 2
	times=""
	k=0
	while [ "$k" -lt "$n" ]; do
		t0=$(now)
		"$@" >"$log" 2>&1 || return 1
		t1=$(now)
		times="$times $(elapsed "$t0" "$t1")"
		k=$((k + 1))
	done
	# shellcheck disable=SC2086
	median $times
}

# round VAR LOG WHAT CMD...: one timed run of CMD (timed), its time
# appended to the list in $VAR; when it fails, a "failed: WHAT" row (POV-Ray's
# error line, or the log's last) and status 1.
round() {
	var=$1 rlog=$2 what=$3
	shift 3
	if rt=$(timed 1 "$rlog" "$@"); then
		eval "$var=\"\$$var $rt\""
		return 0
	fi
	why=$(grep -i error "$rlog" | head -n 1)
	fail "$what" "${why:-$(last_err "$rlog")}"
	return 1
}

# render_time N LOG CMD...: runs the sewerrt command N times, prints the
# median of the render time it reports (its summary line ends "..., T s"):
# the renderer's own time, without start-up, scene set-up and the PNG.
render_time() {
	n=$1 log=$2
	shift 2
	times=""
	k=0
	while [ "$k" -lt "$n" ]; do
		"$@" >"$log" 2>&1 || return 1
		t=$(sed -n 's/.*rays (.*), \([0-9.][0-9.]*\) s$/\1/p' "$log" | tail -n 1)
		[ -n "$t" ] || return 1
		times="$times $t"
		k=$((k + 1))
	done
	# shellcheck disable=SC2086
	median $times
}

# versus_pov WHAT OURS POV DIFF: compares two images (bench/imgcmp) and
# prints their row, "images agree" or "IMAGES DISAGREE" (below 30 dB or
# 98 % of pixels within 8 levels: the times then compare different
# pictures); sets psnr. A failed comparison is a "failed" row.
versus_pov() {
	psnr=""
	if cmp=$("$OUT/imgcmp" "$2" "$3" "$4" 2>&1); then
		psnr=$(printf '%s' "$cmp" | sed -n 's/.*psnr=\([^ ]*\).*/\1/p')
		within=$(printf '%s' "$cmp" | sed -n 's/.*within8=\([^ ]*\).*/\1/p')
		agree="images agree"
		awk -v p="$psnr" -v w="$within" 'BEGIN { exit !(p >= 30 && w >= 0.98) }' ||
			agree="IMAGES DISAGREE: the times compare different pictures"
		row "$1: sewerrt vs POV-Ray image" "PSNR $psnr dB" "" "" \
			"$agree; $within of pixels within 8 levels; diff: $4"
	else
		fail "$1: image comparison" "$cmp"
	fi
}

# part NAME: are NAME's rows (textured, growth, dataset, mpi) to be run?
# BENCH_SKIP lists those not to, and each gives a skipped row saying so.
part() {
	case " ${BENCH_SKIP:-} " in
	*" $1 "*)
		skip "$1 rows" "BENCH_SKIP=\"$BENCH_SKIP\""
		return 1 ;;
	esac
	return 0
}

# supports OPTION...: does this sewerrt build take these options?
supports() {
	"$SRT" "$@" --width 16 --height 16 --threads 1 -o "$OUT/probe.png" >"$LOGS/probe.log" 2>&1
}

say "sewerrt benchmark, $(date -u '+%Y-%m-%d %H:%M UTC')"
cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -n 1)
say "machine: ${cpu:-unknown CPU}, $NT threads used, $(nproc 2>/dev/null) online; load average at start: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)"
load0=$(cut -d' ' -f1 /proc/loadavg 2>/dev/null || echo 0)
busy=""
awk -v l="$load0" -v n="$(nproc 2>/dev/null || echo 1)" 'BEGIN { exit !(l > 0.5 * n) }' &&
	busy="WARNING: the machine was busy (load average $load0 at the start on $(nproc) CPUs): other work shares the cores and the timings are noisy."
[ -n "$busy" ] && say "$busy"
say "repeats: sewerrt $REPEAT, POV-Ray $POV_REPEAT, rays $RAY_REPEAT, builds $BUILD_REPEAT; primary rays ${SIDE}x$SIDE"
say ""
printf '  %-50s %-16s %-16s %-10s %s\n' "what" "sewerrt" "peer" "ratio" "note"

if [ ! -x "$SRT" ]; then
	fail "sewerrt" "$SRT is not built (run make)"
	exit 1
fi

# ---- the default scene against POV-Ray ----------------------------------

ACCEL=""
if supports --accel bvh; then
	ACCEL="--accel bvh"
fi
SCENE_ARGS="--width $W --height $H --depth $DEPTH $ACCEL"

# The CPUs are not always equally fast (on this shared VM one has been a
# third slower than the other, and their speeds drift within minutes): the
# 1-thread runs of sewerrt and POV-Ray are both pinned to one CPU
# (BENCH_PIN_CPU, by default the last), so that neither draws the slower
# core by chance. The scaling rows below measure the CPUs themselves.
PIN="" PIN_CPU=${BENCH_PIN_CPU:-$((NT - 1))}
if [ "$NT" -ge 2 ] && command -v taskset >/dev/null 2>&1 &&
	taskset -c "$PIN_CPU" true 2>/dev/null; then
	PIN="taskset -c $PIN_CPU"
	say "1-thread runs of sewerrt and POV-Ray pinned to CPU $PIN_CPU ($PIN)"
fi
# shellcheck disable=SC2086
ours1=$(timed "$REPEAT" "$LOGS/ours1.log" $PIN "$SRT" $SCENE_ARGS --threads 1 -o "$OUT/ours.png") || {
	fail "default scene, sewerrt, 1 thread" "$(last_err "$LOGS/ours1.log")"; ours1=""; }
# shellcheck disable=SC2086
oursn=$(timed "$REPEAT" "$LOGS/oursn.log" "$SRT" $SCENE_ARGS --threads "$NT" -o "$OUT/ours_n.png") || {
	fail "default scene, sewerrt, $NT threads" "$(last_err "$LOGS/oursn.log")"; oursn=""; }

POV=$(command -v povray 2>/dev/null || true)
if [ -z "$POV" ]; then
	sh tools/install-deps.sh --for "make bench" deps/bench.txt >"$LOGS/install.log" 2>&1 || true
	POV=$(command -v povray 2>/dev/null || true)
fi
pov1="" povn="" psnr="" default_psnr="" ours1_pair="" oursn_pair=""
if [ -z "$POV" ]; then
	skip "default scene vs POV-Ray" "povray is not installed (Debian package povray; $(last_err "$LOGS/install.log"))"
else
	povver=$("$POV" --version 2>&1 | sed -n 's/^\(POV-Ray [0-9][0-9.]*[0-9]\).*/\1/p' | head -n 1)
	# -D: no display; -A: no anti-aliasing; +WT: work threads (3.7)
	set -- +W"$W" +H"$H" -A -D +FN File_Gamma=sRGB "$HERE/thesis.pov"
	# POV_REPEAT interleaved rounds, each sewerrt then POV-Ray on 1 thread
	# and on all, so that the machine's drift (its speed moves by a quarter
	# within the hour) falls on both alike; the ratios are of these rounds'
	# medians (sewerrt's own rows above are BENCH_REPEAT runs in a row).
	o1="" p1="" on="" pn="" k=0 pair_ok=1
	while [ "$pair_ok" = 1 ] && [ "$k" -lt "$POV_REPEAT" ] && [ -n "$ours1" ] && [ -n "$oursn" ]; do
		# shellcheck disable=SC2086
		round o1 "$LOGS/ours1_pair.log" "default scene, sewerrt, 1 thread" \
			$PIN "$SRT" $SCENE_ARGS --threads 1 -o "$OUT/ours.png" &&
			round p1 "$LOGS/pov1.log" "default scene, POV-Ray, 1 thread" \
				$PIN "$POV" "$@" +WT1 +O"$OUT/pov.png" &&
			round on "$LOGS/oursn_pair.log" "default scene, sewerrt, $NT threads" \
				"$SRT" $SCENE_ARGS --threads "$NT" -o "$OUT/ours_n.png" &&
			round pn "$LOGS/povn.log" "default scene, POV-Ray, $NT threads" \
				"$POV" "$@" +WT"$NT" +O"$OUT/pov_n.png" ||
			pair_ok=0
		k=$((k + 1))
	done
	ours1_pair="" oursn_pair=""
	if [ "$pair_ok" = 1 ] && [ -n "$p1" ]; then
		# shellcheck disable=SC2086
		pov1=$(median $p1) povn=$(median $pn) ours1_pair=$(median $o1) oursn_pair=$(median $on)
	fi
	if [ -n "$pov1" ] && [ -n "$ours1" ]; then
		versus_pov "default scene" "$OUT/ours.png" "$OUT/pov.png" "$OUT/diff_pov.png"
		default_psnr=$psnr
	fi
	[ -n "$ours1_pair" ] && [ -n "$pov1" ] &&
		row "default scene ${W}x$H depth $DEPTH, 1 thread (s)" "$ours1_pair" "$pov1" "$(ratio "$pov1" "$ours1_pair")x" "$povver, whole process, medians of $POV_REPEAT interleaved rounds; ratio = POV / sewerrt${PIN:+; both $PIN}"
	[ -n "$oursn_pair" ] && [ -n "$povn" ] &&
		row "default scene ${W}x$H depth $DEPTH, $NT threads (s)" "$oursn_pair" "$povn" "$(ratio "$povn" "$oursn_pair")x" "whole process, medians of the same rounds"
fi
[ -z "$POV" ] && [ -n "$ours1" ] && row "default scene ${W}x$H depth $DEPTH, 1 thread (s)" "$ours1" "" "" "whole process, median"
# Issue 11's floors: 8 times POV-Ray's whole process on one thread and on
# all, with the pictures agreeing to 50 dB.
floor "default scene: sewerrt vs POV-Ray image, PSNR (dB)" "$default_psnr" ">=" 50
# shellcheck disable=SC2086
floor "default scene: POV-Ray / sewerrt, 1 thread" \
	"$([ -n "$pov1" ] && [ -n "$ours1_pair" ] && ratio "$pov1" "$ours1_pair")" ">=" 8 &&
	profile "default scene, 1 thread" "$SRT" $SCENE_ARGS --threads 1 -o "$OUT/profile.png"
# shellcheck disable=SC2086
profiled_n=0
floor "default scene: POV-Ray / sewerrt, $NT threads" \
	"$([ -n "$povn" ] && [ -n "$oursn_pair" ] && ratio "$povn" "$oursn_pair")" ">=" 8 &&
	profile "default scene, $NT threads" "$SRT" $SCENE_ARGS --threads "$NT" -o "$OUT/profile.png" &&
	profiled_n=1

# ---- the whole process, phase by phase ----------------------------------------

# What the user waits for beyond the render: the process's start-up (an
# empty run, `sewerrt --version`), then bench/breakdown's phases of the
# default scene through the library as the program calls it, one thread.
if [ -x "$OUT/breakdown" ]; then
	startup=$(timed "$REPEAT" "$LOGS/startup.log" "$SRT" --version) || startup=""
	k=0
	: >"$LOGS/breakdown.log"
	while [ "$k" -lt "$REPEAT" ] &&
		"$OUT/breakdown" "$W" "$H" "$DEPTH" 1 "$OUT" >"$LOGS/breakdown_$k.log" 2>&1; do
		cat "$LOGS/breakdown_$k.log" >>"$LOGS/breakdown.log"
		k=$((k + 1))
	done
	if [ "$k" -eq "$REPEAT" ]; then
		# b PHASE: the median of the runs' values
		b() {
			# shellcheck disable=SC2046
			median $(sed -n "s/^$1=//p" "$LOGS/breakdown.log")
		}
		total=$(awk -v a="${startup:-0}" -v s="$(b scene)" -v c="$(b camera)" -v r="$(b render)" \
			-v g="$(b png)" 'BEGIN { printf "%.4f", a + s + c + r + g }')
		share() { awk -v x="$1" -v t="$total" 'BEGIN { if (t > 0) printf "%.1f%%", 100 * x / t }'; }
		for ph in scene render_tiles render_rest srgb png; do
			case $ph in
			scene) what="scene set-up (default scene, commit)" ;;
			render_tiles) what="render: the tiles" ;;
			render_rest) what="render: image allocation, first touch, threads ($(b faults | cut -d. -f1) minor faults)" ;;
			srgb) what="sRGB encoding of the colour alone" ;;
			png) what="PNG: its sRGB, the encoder, the file" ;;
			esac
			row "breakdown ${W}x$H, 1 thread: $what (s)" "$(b "$ph")" "" "$(share "$(b "$ph")")" \
				"share of the sum $total s; bench/breakdown, median of $REPEAT processes"
		done
		row "breakdown ${W}x$H: process start-up, \`sewerrt --version\` (s)" "${startup:-?}" "" \
			"$(share "${startup:-0}")" "whole process, median"
	else
		fail "breakdown" "$(last_err "$LOGS/breakdown_$k.log")"
	fi
else
	skip "breakdown" "$OUT/breakdown is not built (make bench builds it)"
fi

# The PNG encoder's settings on the frame just rendered (bench/png_choice.c):
# libpng's fast writer (sewerrt's before), libpng's defaults, and filters
# and zlib settings around sewerrt's, as its table lists and names them;
# each encoding is decoded and checked.
if [ -x "$OUT/png_choice" ] && [ -f "$OUT/ours.png" ]; then
	if "$OUT/png_choice" "$OUT/ours.png" "$REPEAT" >"$LOGS/png_choice.log" 2>&1; then
		for set in $(sed -n 's/_what=.*//p' "$LOGS/png_choice.log"); do
			what=$(key "$LOGS/png_choice.log" "${set}_what")
			row "PNG of the ${W}x$H frame: $what (s)" "$(key "$LOGS/png_choice.log" "${set}_s")" "" "" \
				"$(key "$LOGS/png_choice.log" "${set}_bytes") bytes; encoder alone, to memory, median of $REPEAT; decoded back and compared"
		done
	else
		fail "PNG settings" "$(last_err "$LOGS/png_choice.log")"
	fi
else
	skip "PNG settings" "$OUT/png_choice is not built, or no frame was rendered"
fi

# ---- scaling ---------------------------------------------------------------

scale=""
if [ "$NT" -lt 2 ]; then
	skip "scaling, 1 to all threads" "one thread on this machine"
elif [ -n "$ours1" ] && [ -n "$oursn" ]; then
	row "scaling, whole process, 1 -> $NT threads" "$(ratio "$ours1" "$oursn")x" "" "" \
		"whole-process time 1 thread / $NT threads (start-up, set-up and the PNG stay serial)"
	# Interleaved, so that the machine's drift falls on every
	# configuration alike: each round renders 1 thread pinned to each CPU
	# in turn (with taskset), then all threads; medians of REPEAT rounds of
	# the render times the program reports. The floor's ratio is the
	# fastest CPU's 1-thread time over all threads' (the hardest reading:
	# which CPU is the faster changes within minutes here). The CPUs' capacity
	# together, 1 / (1/t_0 + 1/t_1 + ...), is what an ideal split of the
	# render over them would take: all threads' time against it is how well
	# the render divides, whatever the CPUs' speeds.
	# Each round also renders 1 thread on every CPU at once, as separate
	# processes, each pinned to its CPU: they share nothing in software
	# (no memory, lock or cache line of the program's), so their times
	# against the same CPU's alone are what the machine itself takes
	# away when every CPU works (shared caches, memory, the host's
	# scheduling of its virtual CPUs), and the ceiling they give is the
	# most any threading could reach here.
	k=0 rn_all="" ok=1
	c=0
	while [ "$c" -lt "$NT" ]; do eval "pin_all_$c='' tog_all_$c=''"; c=$((c + 1)); done
	while [ "$ok" = 1 ] && [ "$k" -lt "$REPEAT" ]; do
		c=0
		while [ "$ok" = 1 ] && [ "$c" -lt "$NT" ]; do
			pre=""
			[ -n "$PIN" ] && pre="taskset -c $c"
			# shellcheck disable=SC2086
			if t=$(render_time 1 "$LOGS/render1_$c.log" $pre "$SRT" $SCENE_ARGS --threads 1 \
				-o "$OUT/ours.png"); then
				eval "pin_all_$c=\"\$pin_all_$c $t\""
			else
				ok=0
			fi
			[ -n "$PIN" ] || break # unpinned: one 1-thread run a round
			c=$((c + 1))
		done
		# shellcheck disable=SC2086
		if [ "$ok" = 1 ] && t=$(render_time 1 "$LOGS/rendern.log" "$SRT" $SCENE_ARGS --threads "$NT" \
			-o "$OUT/ours_n.png"); then
			rn_all="$rn_all $t"
		else
			ok=0
		fi
		c=0
		while [ "$ok" = 1 ] && [ -n "$PIN" ] && [ "$c" -lt "$NT" ]; do
			# shellcheck disable=SC2086
			(render_time 1 "$LOGS/together_$c.log" taskset -c "$c" "$SRT" $SCENE_ARGS \
				--threads 1 -o "$OUT/together_$c.png" >"$LOGS/together_$c.t") &
			c=$((c + 1))
		done
		wait
		c=0
		while [ "$ok" = 1 ] && [ -n "$PIN" ] && [ "$c" -lt "$NT" ]; do
			t=$(cat "$LOGS/together_$c.t" 2>/dev/null)
			[ -n "$t" ] || ok=0
			eval "tog_all_$c=\"\$tog_all_$c $t\""
			c=$((c + 1))
		done
		k=$((k + 1))
	done
	if [ "$ok" = 1 ]; then
		# shellcheck disable=SC2086
		rn=$(median $rn_all)
		r1="" fast="" cpu_times=""
		c=0
		while [ "$c" -lt "$NT" ]; do
			eval "ts=\$pin_all_$c"
			if [ -n "$ts" ]; then
				# shellcheck disable=SC2086
				tc=$(median $ts)
				cpu_times="$cpu_times $tc"
				[ -n "$PIN" ] && row "scaling: 1 thread on CPU $c, render (s)" "$tc" "" "" \
					"taskset -c $c; median of $REPEAT, interleaved with the others"
				if [ -z "$r1" ] || awk -v a="$tc" -v b="$r1" 'BEGIN { exit !(a < b) }'; then
					r1=$tc fast=$c
				fi
			fi
			c=$((c + 1))
		done
		scale=$(ratio "$r1" "$rn")
		row "scaling, render, 1 -> $NT threads" "${scale}x" "" "" \
			"render time (as the program reports it) $r1 s${PIN:+ (the fastest CPU, $fast)} / $rn s, medians of $REPEAT interleaved rounds"
		if [ -n "$PIN" ]; then
			# shellcheck disable=SC2086
			capacity=$(echo $cpu_times | awk '{ for (i = 1; i <= NF; i++) s += 1 / $i; printf "%.4f", 1 / s }')
			row "scaling, render: $NT threads against the CPUs' capacity" \
				"$(awk -v c="$capacity" -v r="$rn" 'BEGIN { printf "%.1f%%", 100 * c / r }')" "" "" \
				"an ideal split over the pinned times ($cpu_times s) takes $capacity s; $NT threads took $rn s; the most these CPUs allow against the fastest: $(ratio "$r1" "$capacity")x"
			tog_times="" c=0
			while [ "$c" -lt "$NT" ]; do
				eval "ts=\$tog_all_$c"
				# shellcheck disable=SC2086
				tc=$(median $ts)
				tog_times="$tog_times $tc"
				row "scaling: 1 thread on CPU $c while every CPU renders (s)" "$tc" "" "" \
					"$NT separate 1-thread processes at once, each pinned; median of $REPEAT"
				c=$((c + 1))
			done
			# shellcheck disable=SC2086
			ceiling=$(echo $tog_times | awk -v f="$r1" '{ for (i = 1; i <= NF; i++) s += f / $i; printf "%.2f", s }')
			row "scaling: the machine's ceiling, every CPU rendering at once" "${ceiling}x" "" "" \
				"the fastest CPU alone ($r1 s) against the $NT processes' together ($tog_times s): what $NT threads could reach at most, as nothing of the program is shared between them"
		fi
	else
		fail "scaling, render" "no render time in $(last_err "$LOGS/rendern.log")"
	fi
	if cmp=$("$OUT/imgcmp" "$OUT/ours.png" "$OUT/ours_n.png" 2>&1); then
		case $cmp in
		psnr=inf*) ;;
		*) fail "scaling: the image depends on the thread count" "$cmp" ;;
		esac
	fi
fi
# shellcheck disable=SC2086
# (one profile of the all-threads run, for whichever of its floors missed)
floor "scaling (render): $NT threads / 1 thread" "$scale" ">=" 1.9 && [ $profiled_n = 0 ] &&
	profile "default scene, $NT threads" "$SRT" $SCENE_ARGS --threads "$NT" -o "$OUT/profile.png"

# ---- BVH against the thesis's linear walk (when the build has --accel) ----

if [ -n "$ACCEL" ]; then
	# shellcheck disable=SC2086
	if lin=$(timed "$REPEAT" "$LOGS/linear.log" "$SRT" --width "$W" --height "$H" --depth $DEPTH \
		--accel linear --threads 1 -o "$OUT/ours_linear.png"); then
		row "default scene, 1 thread: --accel bvh vs linear (s)" "${ours1:-?}" "$lin" "$(ratio "$lin" "$ours1")x" "peer column: the thesis's linear walk"
	else
		fail "default scene, --accel linear" "$(last_err "$LOGS/linear.log")"
	fi
else
	skip "--accel bvh vs linear" "--accel not supported by this build ($(last_err "$LOGS/probe.log"))"
fi

# ---- adaptive subsampling ----------------------------------------------------

share="" apsnr=""
if supports --adaptive; then
	# shellcheck disable=SC2086
	if at=$(timed "$REPEAT" "$LOGS/adaptive.log" "$SRT" $SCENE_ARGS --adaptive --threads 1 -o "$OUT/ours_adaptive.png"); then
		# the share of pixels traced, as a percentage or as "N of M"
		share=$(grep -i 'traced\|adaptive' "$LOGS/adaptive.log" | grep -o '[0-9][0-9.]*%' | head -n 1 | tr -d %)
		if [ -z "$share" ]; then
			share=$(grep -i 'traced' "$LOGS/adaptive.log" |
				sed -n 's/.* \([0-9][0-9]*\) of \([0-9][0-9]*\).*/\1 \2/p' | head -n 1 |
				awk '{ if ($2 > 0) printf "%.2f", 100 * $1 / $2 }')
		fi
		apsnr=$("$OUT/imgcmp" "$OUT/ours.png" "$OUT/ours_adaptive.png" 2>&1 | sed -n 's/.*psnr=\([^ ]*\).*/\1/p')
		if [ -z "$share" ]; then
			fail "adaptive subsampling: share of pixels traced" "not found in the output: $(tail -n 1 "$LOGS/adaptive.log")"
		fi
		row "adaptive subsampling: pixels traced (%)" "${share:-?}" "" "" "default threshold; 1 thread $at s vs full $ours1 s"
		row "adaptive subsampling: PSNR vs full sampling (dB)" "${apsnr:-?}" "" "" "8-bit sRGB"
	else
		fail "adaptive subsampling" "$(last_err "$LOGS/adaptive.log")"
	fi
else
	skip "adaptive subsampling" "--adaptive not supported by this build ($(last_err "$LOGS/probe.log"))"
fi
floor "adaptive: share of pixels traced (%)" "$share" "<=" 40
floor "adaptive: PSNR vs full sampling (dB)" "$apsnr" ">=" 38

# ---- a textured scene and area lights, against POV-Ray ----------------------

part textured && . "$HERE/textured.sh"

# ---- how the cost grows with objects and lights ------------------------------

part growth && . "$HERE/growth.sh"

# ---- ray throughput and builds on meshes, against Embree -------------------

EMBREE=$OUT/embree_rays
embree_why=""
if [ ! -x "$EMBREE" ]; then
	if [ ! -f /usr/include/embree3/rtcore.h ]; then
		embree_why="Embree 3 is not installed (Debian package libembree-dev)"
	else
		why=$(grep -i error "$OUT/embree_build.log" 2>/dev/null | head -n 1)
		embree_why="bench/embree_rays.c did not build: ${why:-not attempted (make bench builds it)}"
	fi
fi
# shellcheck disable=SC2086
sh "$HERE/fetch-meshes.sh" "$OUT" $MESHES >"$LOGS/fetch.log" 2>&1
for mesh in $MESHES; do
	ply=$OUT/$mesh.ply
	if [ ! -s "$ply" ]; then
		skip "$mesh: rays and build" "$(sed -n "s/^skipped: //p" "$LOGS/fetch.log" | grep "^$mesh" | head -n 1)"
		continue
	fi
	ours=$LOGS/rays_$mesh.txt theirs=$LOGS/embree_$mesh.txt
	# shellcheck disable=SC2046
	set -- "$ply" "$OUT/$mesh.rays" --side "$SIDE" --repeat "$RAY_REPEAT" \
		--build-repeat "$BUILD_REPEAT" --threads "$NT" $([ -n "$PIN" ] && echo --pin "$PIN_CPU")
	"$OUT/rays" "$@" >"$ours" 2>"$LOGS/rays_$mesh.err"
	rc=$?
	if [ $rc = 3 ]; then
		skip "$mesh: rays and build" "sewerrt too slow on it: $(key "$ours" too_slow)"
		continue
	elif [ $rc != 0 ]; then
		fail "$mesh: sewerrt rays" "$(last_err "$LOGS/rays_$mesh.err")"
		continue
	fi
	tris=$(key "$ours" triangles)
	have_embree=0
	if [ -n "$embree_why" ]; then
		skip "$mesh: Embree" "$embree_why"
	elif "$EMBREE" "$@" >"$theirs" 2>"$LOGS/embree_$mesh.err"; then
		have_embree=1
	else
		fail "$mesh: Embree rays" "$(last_err "$LOGS/embree_$mesh.err")"
	fi
	e() { [ $have_embree = 1 ] && key "$theirs" "$1"; }
	r() { [ $have_embree = 1 ] && ratio "$(key "$ours" "$1")" "$(key "$theirs" "$1")"; }
	rb() { [ $have_embree = 1 ] && ratio "$(key "$ours" build_s)" "$(key "$theirs" "$1")"; }
	bnote="peer: Embree medium quality, $NT build threads; ratio = sewerrt / Embree"
	no_accel=0
	if awk -v b="$(key "$ours" accel_bytes_per_tri)" 'BEGIN { exit !(b < 1) }'; then
		no_accel=1
		bnote="NO ACCELERATION STRUCTURE: the commit only copied the mesh (this build walks it linearly); $bnote"
	fi
	row "$mesh ($tris triangles): build (s)" "$(key "$ours" build_s)" "$(e build_s)" "$(rb build_s)" "$bnote"
	row "$mesh: build, Embree on 1 build thread (s)" "$(key "$ours" build_s)" "$(e build_s_1)" "$(rb build_s_1)" ""
	row "$mesh: load + build, sewerrt (s)" \
		"$(awk -v a="$(key "$ours" load_s)" -v b="$(key "$ours" build_s)" 'BEGIN { printf "%.4g", a + b }')" \
		"" "" "the PLY read through assimp ($(key "$ours" load_s) s), then srt_scene_commit"
	row "$mesh: acceleration memory (bytes/triangle)" "$(key "$ours" accel_bytes_per_tri)" "$(e accel_bytes_per_tri)" "$(r accel_bytes_per_tri)" \
		"sewerrt: heap kept by commit less the mesh copy ($(key "$ours" commit_bytes_per_tri) in all)"
	for kind in primary shadow; do
		call=rtcIntersect1
		[ $kind = shadow ] && call=rtcOccluded1
		row "$mesh: $kind rays, 1 thread (Mrays/s)" "$(key "$ours" ${kind}_mrays_1)" "$(e ${kind}_mrays_1)" "$(r ${kind}_mrays_1)" \
			"$(key "$ours" ${kind}_rays) rays; peer: $call; ratio = sewerrt / Embree"
		row "$mesh: $kind rays, $NT threads (Mrays/s)" "$(key "$ours" ${kind}_mrays_n)" "$(e ${kind}_mrays_n)" "$(r ${kind}_mrays_n)" ""
		if [ $have_embree = 1 ]; then
			agree=$(key "$theirs" ${kind}_agree_share)
			n=$(key "$theirs" ${kind}_rays) same=$(key "$theirs" ${kind}_agree)
			if awk -v a="$agree" 'BEGIN { exit !(a >= 0.9999) }'; then
				row "$mesh: $kind rays, hit/miss agreement" "$agree" "" "" "$same of $n agree (>= 0.9999 required)"
			else
				fail "$mesh: $kind rays, hit/miss agreement" "$agree: only $same of $n agree (>= 0.9999 required)"
			fi
		fi
	done
	# coherent primary rays as packets: the same rays in 4x4 pixel blocks
	mism=$(key "$ours" packet16_mismatch)$(key "$ours" packet8_mismatch)
	[ "$mism" = 00 ] || fail "$mesh: packets, answers" "packets of 16 / 8 differ from the single rays on $(key "$ours" packet16_mismatch) / $(key "$ours" packet8_mismatch) rays"
	row "$mesh: primary rays as packets of 16, 1 thread (Mrays/s)" "$(key "$ours" packet16_mrays_1)" "$(e packet16_mrays_1)" "$(r packet16_mrays_1)" \
		"4x4 pixel blocks of the 8x8 tiles, t bit for bit the single rays'; peer: rtcIntersect16, coherent context"
	row "$mesh: primary rays as packets of 16, $NT threads (Mrays/s)" "$(key "$ours" packet16_mrays_n)" "$(e packet16_mrays_n)" "$(r packet16_mrays_n)" ""
	row "$mesh: primary rays as packets of 8, 1 thread (Mrays/s)" "$(key "$ours" packet8_mrays_1)" "" "" "4x2 blocks (sewerrt alone)"
	if [ $have_embree = 1 ]; then
		agree=$(key "$theirs" packet16_agree_share)
		awk -v a="$agree" 'BEGIN { exit !(a >= 0.9999) }' ||
			fail "$mesh: rtcIntersect16 against rtcIntersect1" "$agree of the hits agree (>= 0.9999 required)"
	fi
	if [ "$mesh" = dragon ]; then
		floor "dragon: primary packets, sewerrt / rtcIntersect16 per thread" "$(r packet16_mrays_1)" ">=" 0.8
		missed=0
		floor "dragon: primary rays, sewerrt / rtcIntersect1 per thread" "$(r primary_mrays_1)" ">=" 0.9 && missed=1
		floor "dragon: shadow rays, sewerrt / rtcOccluded1 per thread" "$(r shadow_mrays_1)" ">=" 0.9 && missed=1
		# no BVH built: its build time is not a BVH build time
		floor "dragon: BVH build, sewerrt / Embree medium" "$([ $no_accel = 0 ] && rb build_s)" "<=" 1.2 && missed=1
		floor "dragon: acceleration memory (bytes/triangle)" \
			"$([ $no_accel = 0 ] && key "$ours" accel_bytes_per_tri)" "<=" 80 && missed=1
		[ $missed = 1 ] && profile "dragon: sewerrt build and rays, 1 thread" "$OUT/rays" "$ply" \
			"$OUT/profile.rays" --side "$SIDE" --repeat 1 --build-repeat 1 --threads 1
	fi
done
case " $MESHES " in
*" dragon "*) ;;
*)
	floor "dragon: primary rays, sewerrt / rtcIntersect1 per thread" "" ">=" 0.9
	floor "dragon: shadow rays, sewerrt / rtcOccluded1 per thread" "" ">=" 0.9
	floor "dragon: primary packets, sewerrt / rtcIntersect16 per thread" "" ">=" 0.8
	floor "dragon: BVH build, sewerrt / Embree medium" "" "<=" 1.2
	floor "dragon: acceleration memory (bytes/triangle)" "" "<=" 80 ;;
esac

# ---- a dataset: many frames in one process ----------------------------------

part dataset && . "$HERE/dataset.sh"

# ---- across processes: sewerrt-mpi ---------------------------------------------

part mpi && . "$HERE/mpi.sh"

# ---- the report ----------------------------------------------------------------

{
	say "# sewerrt benchmark results"
	say ""
	say "Run $(date -u '+%Y-%m-%d %H:%M UTC') on ${cpu:-unknown CPU} ($(nproc 2>/dev/null) online CPUs, $NT threads used); load average at the end: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)."
	[ -n "$busy" ] && say "$busy"
	say "Repeats: sewerrt $REPEAT, POV-Ray $POV_REPEAT, rays $RAY_REPEAT, builds $BUILD_REPEAT; ${SIDE}x$SIDE primary rays. Times are medians."
	say ""
	say "| what | sewerrt | peer | ratio | note |"
	say "|---|---|---|---|---|"
	cat "$ROWS"
	say ""
	say "| floor | value | required | |"
	say "|---|---|---|---|"
	cat "$FLOORS"
	if [ -s "$PROFILES" ]; then
		say ""
		say "## Profiles of the missed floors"
		cat "$PROFILES"
	fi
} >"$RESULTS"
say ""
say "floors:"
sed 's/^| \(.*\) | \(.*\) | \(.*\) | \(.*\) |$/  \1: \2 (\3): \4/' "$FLOORS"
say ""
say "written: $RESULTS"
exit $failed
