# What the program's end-to-end scripts share (tests/cli_test.sh,
# tests/cli_dataset.sh, tests/cli_mpi.sh), sourced after they set BIN, TMP and the counters
# passed and failed, and while a case runs name, ok, why, stdout, stderr.

# begin NAME: a case starts: a fresh, empty output folder $out; stdout
# and stderr go beside it, so that $out holds only what the program wrote
# there. (tests/cli_dataset.sh has its own, whose folder the program makes.)
begin() {
	name=$1
	ok=1
	why=
	out=$TMP/$name
	mkdir "$out"
	stdout=$TMP/$name.stdout
	stderr=$TMP/$name.stderr
}

bad() {
	ok=0
	why="$why
    $1"
}

# run STATUS ARGS...: runs the program, expects exit status STATUS.
run() {
	want=$1
	shift
	"$BIN" "$@" >"$stdout" 2>"$stderr"
	got=$?
	[ "$got" -eq "$want" ] || bad "exit status $got, wanted $want"
}

# says TEXT: stderr contains TEXT.
says() {
	grep -F -q -e "$1" "$stderr" || bad "stderr lacks: $1"
}

# one_error_line: stderr is exactly one line "sewerrt: ...".
one_error_line() {
	lines=$(wc -l <"$stderr" | tr -d ' ')
	[ "$lines" -eq 1 ] || bad "stderr has $lines lines, wanted 1"
	head -n 1 "$stderr" | grep -q '^sewerrt: ' || bad "stderr does not start with 'sewerrt: '"
}


end() {
	if [ "$ok" -eq 1 ]; then
		echo "ok $name"
		passed=$((passed + 1))
	else
		echo "FAIL $name$why"
		sed -e 's/^/    stderr: /' "$stderr" | head -n 5
		failed=$((failed + 1))
	fi
}
