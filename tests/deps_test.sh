#!/bin/sh
# tools/install-deps.sh as a user without root meets it (make test-install
# runs this): run as nobody (setpriv, util-linux, when the tests run as
# root; as the user running them otherwise), with lists of packages that
# are surely not installed and with the real build list:
#  - missing packages: status 1, one sentence naming the target, and
#    exactly one line "sudo apt-get install -y PKG..." naming exactly the
#    missing ones (by each kind of check: dpkg, pc:, cmd:, file:), each once;
#  - deps/build.txt, where the libraries are: status 0 and silent, also
#    with no dpkg-query on PATH (libraries found by pkg-config alone);
#  - no pkg-config on PATH: a sentence saying so, and pkg-config in the
#    apt-get line;
#  - as root: apt-get (a stand-in on PATH that records its arguments) is
#    asked for the missing packages, and a package still missing after it
#    is reported.
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT" || exit 1
T=$(mktemp -d "${TMPDIR:-/tmp}/sewerrt-deps.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT INT TERM
chmod 755 "$T"
passed=0 failed=0
why=""
check() {
	if [ -z "$why" ]; then
		echo "ok $1"
		passed=$((passed + 1))
	else
		printf 'FAIL %s%s\n' "$1" "$why"
		failed=$((failed + 1))
	fi
	why=""
}
bad() {
	why="$why
    $1"
}

if [ "$(id -u)" -eq 0 ]; then
	SETPRIV=$(command -v setpriv) || { echo "FAIL no setpriv (util-linux)"; exit 1; }
	as_user() { "$SETPRIV" --reuid=nobody --regid=nogroup --clear-groups "$@"; }
	[ "$(as_user id -u)" != 0 ] || { echo "FAIL setpriv did not drop root"; exit 1; }
else
	as_user() { "$@"; }
fi
# The user runs a copy of the script and the lists in $T: the clone may
# sit in a folder only its owner can read (mktemp -d makes them 0700).
mkdir -p "$T/tree/tools" && cp tools/install-deps.sh "$T/tree/tools/" && cp -r deps "$T/tree/" &&
	chmod -R a+rX "$T/tree" || { echo "FAIL cannot copy the script into $T"; exit 1; }
# deps LIST... : runs the script as the user, its output in $T/out, status in rc
deps() {
	(cd "$T/tree" && as_user /bin/sh tools/install-deps.sh "$@") >"$T/out" 2>&1
	rc=$?
}
# apt_lines: the apt-get lines of the output
apt_lines() { grep -c '^sudo apt-get install' "$T/out"; }

# one package surely not installed, by dpkg
echo 'sewerrt-no-such-package' >"$T/one.txt"
deps --for 'make test' "$T/one.txt"
[ "$rc" -eq 1 ] || bad "status $rc, not 1"
[ "$(apt_lines)" -eq 1 ] || bad "$(apt_lines) apt-get lines"
grep -x -q 'sudo apt-get install -y sewerrt-no-such-package' "$T/out" ||
	bad "no line 'sudo apt-get install -y sewerrt-no-such-package'"
grep -q '^install-deps: make test needs these Debian packages, which are not installed, and only root can install them:$' "$T/out" ||
	bad "no sentence naming make test"
[ "$(wc -l <"$T/out")" -eq 2 ] || bad "$(wc -l <"$T/out") lines, not 2"
[ "$why" ] && bad "output: $(cat "$T/out")"
check "not root, one package missing: the sentence naming the target and its one apt-get line, status 1"

# each kind of check, packages present and missing, one repeated in a
# second list: the line names the missing ones, in order, once each
cat >"$T/kinds.txt" <<'EOF'
# comments and blank lines are skipped

libc6                                     # present by dpkg
missing-by-dpkg-sewerrt
present-by-cmd    cmd:sh                  # sh is on PATH
missing-by-cmd    cmd:sewerrt-no-such-command
missing-by-pc     pc:sewerrt-no-such-module
missing-by-file   file:/sewerrt-no-such-file
present-by-file   file:/
missing-by-one    cmd:sh cmd:sewerrt-no-such-command
EOF
printf 'missing-by-cmd cmd:sewerrt-no-such-command\nmissing-last-sewerrt\n' >"$T/more.txt"
deps --for 'make bench' "$T/kinds.txt" "$T/more.txt"
[ "$rc" -eq 1 ] || bad "status $rc, not 1"
[ "$(apt_lines)" -eq 1 ] || bad "$(apt_lines) apt-get lines"
want='sudo apt-get install -y missing-by-dpkg-sewerrt missing-by-cmd missing-by-pc missing-by-file missing-by-one missing-last-sewerrt'
grep -x -q -e "$want" "$T/out" || bad "wanted: $want"
grep -q 'make bench needs' "$T/out" || bad "no sentence naming make bench"
[ "$why" ] && bad "output: $(cat "$T/out")"
check "each kind of check (dpkg, cmd:, pc:, file:, two at once) judges presence; each missing package named once"

# the real build list: the libraries are here, so make needs no root
deps deps/build.txt
[ "$rc" -eq 0 ] || bad "status $rc: $(cat "$T/out")"
[ -s "$T/out" ] && bad "output: $(cat "$T/out")"
check "not root, deps/build.txt present: silent, status 0"

# PATH DIR CMD...: a folder of links to these commands alone, for a PATH
# without some of them
path_of() {
	dir=$1
	shift
	mkdir -p "$dir"
	for c in "$@"; do
		p=$(command -v "$c") && ln -sf "$p" "$dir/$c"
	done
}
TOOLS="sed dirname id cat cc make ld objcopy ar"
path_of "$T/no-dpkg" $TOOLS pkg-config
PATH="$T/no-dpkg" deps deps/build.txt
[ "$rc" -eq 0 ] || bad "status $rc: $(cat "$T/out")"
[ -s "$T/out" ] && bad "output: $(cat "$T/out")"
check "with no dpkg-query on PATH, deps/build.txt is found by pkg-config and PATH alone: silent, status 0"

path_of "$T/no-pkg-config" $TOOLS dpkg-query
PATH="$T/no-pkg-config" deps deps/build.txt
[ "$rc" -eq 1 ] || bad "status $rc, not 1"
grep -q '^install-deps: pkg-config is not installed, and make finds the libraries through it' "$T/out" ||
	bad "no sentence saying pkg-config is missing"
grep -x -q 'sudo apt-get install -y pkg-config' "$T/out" || bad "no line 'sudo apt-get install -y pkg-config'"
[ "$why" ] && bad "output: $(cat "$T/out")"
check "with no pkg-config on PATH: a sentence saying so and its apt-get line, status 1"

# as root: apt-get is asked, and what it did not install is reported
if [ "$(id -u)" -eq 0 ]; then
	mkdir -p "$T/fake-apt"
	cat >"$T/fake-apt/apt-get" <<EOF
#!/bin/sh
echo "\$*" >>"$T/apt-get.log"
EOF
	chmod 755 "$T/fake-apt/apt-get"
	PATH="$T/fake-apt:$PATH" sh tools/install-deps.sh --for 'make test' "$T/one.txt" >"$T/out" 2>&1
	rc=$?
	[ "$rc" -eq 1 ] || bad "status $rc, not 1"
	printf 'update -qq\ninstall -y -qq --no-install-recommends sewerrt-no-such-package\n' >"$T/apt-want.log"
	cmp -s "$T/apt-get.log" "$T/apt-want.log" || bad "apt-get was run as: $(cat "$T/apt-get.log" 2>&1)"
	grep -q 'install-deps: make test needs: sewerrt-no-such-package; installing them' "$T/out" ||
		bad "no line saying what is installed"
	grep -q 'still missing after apt-get: sewerrt-no-such-package' "$T/out" ||
		bad "no line saying the package is still missing"
	[ "$why" ] && bad "output: $(cat "$T/out")"
	check "as root: apt-get update and install of the missing package, then 'still missing' for what it did not install"
else
	echo "(not root: the apt-get branch of install-deps.sh is not exercised)"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
