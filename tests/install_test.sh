#!/bin/sh
# make install and make uninstall, checked with the tools that read what
# they install (mk/install.mk; make test-install runs this):
#  - into a temporary DESTDIR with PREFIX=/usr/local: exactly the files
#    expected, with their modes and links, none naming the DESTDIR; the
#    soname and the exported symbols (readelf, nm); pkg-config reads
#    sewerrt.pc (PKG_CONFIG_SYSROOT_DIR, pkg-config's own way to a staged
#    tree) and its flags build tests/install/hello.c against the installed
#    header and shared library, then the static one; ldd resolves
#    libsewerrt.so.0 into the DESTDIR; the installed program needs no
#    libsewerrt.so and no rpath, and renders every installed example
#    scene from where it is installed as the source tree's copy renders;
#    groff reads both man pages with every warning on and none given;
#    every option of sewerrt --help is in sewerrt(1) and every option
#    there is the program's; the scene page's example renders; Debian's
#    Python looks where the Python package goes (its modules, when
#    python/sewerrt/ holds them, are in the file list, and their byte
#    code goes with them on uninstall); make uninstall leaves only a file
#    someone else put there;
#  - into a temporary PREFIX with LIBDIR=PREFIX/lib64 and no DESTDIR:
#    sewerrt.pc as written, read by pkg-config with no help, builds and
#    runs hello; uninstall leaves no file.
# Environment: MAKE, BUILD, SAN (passed to make install), CC and
# HELLO_CFLAGS (how hello is built: this build's flags, so under SAN=1
# hello runs under the sanitizers too), PY_PRELOAD (the ASan runtime
# Python must load before a sanitizer build's library).
set -u
MAKE=${MAKE:-make}
BUILD=${BUILD:-build}
SAN=${SAN:-}
CC=${CC:-cc}
HELLO_CFLAGS=${HELLO_CFLAGS:--std=c11 -Wall -Wextra -Wpedantic -Werror}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT" || exit 1
T=$(mktemp -d "${TMPDIR:-/tmp}/sewerrt-install.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT INT TERM
passed=0 failed=0

# Debian's Python's folder under /usr/local/lib (python3.11 on Debian 12)
PYDIR=$(/usr/bin/python3 -c 'import sys; print("python%d.%d" % sys.version_info[:2])')
VERSION=$(sed -n 's/^#define SRT_VERSION_STRING "\(.*\)"/\1/p' include/sewerrt/sewerrt.h)
SOMAJOR=${VERSION%%.*}

# check NAME: ends a check; $why holds what failed ("" for none)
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

# installs NAME VAR=VALUE...: make install (or uninstall, as NAME) with
# these variables
installs() {
	what=$1
	shift
	$MAKE -s --no-print-directory "$what" BUILD="$BUILD" SAN="$SAN" "$@" \
		>"$T/$what.log" 2>&1 || bad "make $what $*: $(tail -n 5 "$T/$what.log")"
}

# listing DIR: every file and link under DIR, with its mode and target
listing() {
	(cd "$1" && { find . -type f -printf '%m %P\n'; find . -type l -printf 'link %P -> %l\n'; } |
		LC_ALL=C sort)
}

# ---- into a DESTDIR, PREFIX=/usr/local -------------------------------------
D=$T/stage
P=/usr/local
L=$D$P/lib
installs install DESTDIR="$D" PREFIX=$P
check "make install DESTDIR=... PREFIX=/usr/local succeeds"

# the files, as docs and mk/install.mk promise them ('link NAME' for a link)
{
	echo "755 usr/local/bin/sewerrt"
	# the MPI driver, where the build made it (mk/mpi.mk)
	[ -x "$BUILD/sewerrt-mpi" ] && echo "755 usr/local/bin/sewerrt-mpi"
	echo "644 usr/local/include/sewerrt/sewerrt.h"
	echo "644 usr/local/lib/libsewerrt.a"
	echo "link usr/local/lib/libsewerrt.so -> libsewerrt.so.$VERSION"
	echo "link usr/local/lib/libsewerrt.so.$SOMAJOR -> libsewerrt.so.$VERSION"
	echo "644 usr/local/lib/libsewerrt.so.$VERSION"
	echo "644 usr/local/lib/pkgconfig/sewerrt.pc"
	echo "644 usr/local/share/man/man1/sewerrt.1"
	echo "644 usr/local/share/man/man5/sewerrt-scene.5"
	for f in adaptive-artefacts.json meshes.json orbit.tum rig.json textured.json thesis.json \
		 meshes/icosahedron.obj meshes/icosphere.obj meshes/octahedron.ply \
		 meshes/textured_cube.mtl meshes/textured_cube.obj textures/grid.png textures/sky.hdr; do
		echo "644 usr/local/share/sewerrt/scenes/$f"
	done
	# the Python package's modules, where the source tree has them
	for f in python/sewerrt/*.py; do
		[ -f "$f" ] && echo "644 usr/local/lib/$PYDIR/dist-packages/sewerrt/${f##*/}"
	done
} | LC_ALL=C sort >"$T/expected.txt"
listing "$D" >"$T/got.txt"
diff "$T/expected.txt" "$T/got.txt" >"$T/list.diff" ||
	bad "the installed files differ from those expected (- expected, + installed):
$(sed -n 's/^\([<>]\)/    \1/p' "$T/list.diff" | sed 's/^    </    -/; s/^    >/    +/')"
check "the installed files are exactly those expected, with their modes and links"

grep -r -l -a -F "$D" "$D" >"$T/named.txt" && bad "files naming the DESTDIR: $(cat "$T/named.txt")"
grep -q "^prefix=$P\$" "$L/pkgconfig/sewerrt.pc" || bad "sewerrt.pc: no prefix=$P"
check "no installed file names the DESTDIR; sewerrt.pc says prefix=/usr/local"

readelf -d "$L/libsewerrt.so.$VERSION" >"$T/so.txt" 2>&1 || bad "readelf: $(cat "$T/so.txt")"
grep -q "(SONAME).*\[libsewerrt.so.$SOMAJOR\]" "$T/so.txt" ||
	bad "no soname libsewerrt.so.$SOMAJOR: $(grep SONAME "$T/so.txt")"
grep -E -q '\((RPATH|RUNPATH)\)' "$T/so.txt" && bad "the library has an rpath"
# only the srt_ API is exported (defined dynamic symbols that are functions
# or data)
nm -D --defined-only "$L/libsewerrt.so.$VERSION" | awk '$2 ~ /^[TDBR]$/ { print $3 }' \
	>"$T/syms.txt"
[ -s "$T/syms.txt" ] || bad "nm finds no exported symbol"
grep -v '^srt_' "$T/syms.txt" >"$T/foreign.txt" &&
	bad "exported beside the srt_ API: $(head -n 5 "$T/foreign.txt" | tr '\n' ' ')"
check "readelf: soname libsewerrt.so.$SOMAJOR, no rpath; nm: only srt_ symbols exported"

# pkg-config reads the staged tree through its sysroot, as the .pc would
# be read at /usr/local once installed there
export PKG_CONFIG_PATH="$L/pkgconfig" PKG_CONFIG_SYSROOT_DIR="$D"
[ "$(pkg-config --modversion sewerrt 2>&1)" = "$VERSION" ] ||
	bad "pkg-config --modversion: $(pkg-config --modversion sewerrt 2>&1), not $VERSION"
cflags=$(pkg-config --cflags sewerrt 2>&1) || bad "pkg-config --cflags: $cflags"
libs=$(pkg-config --libs sewerrt 2>&1 | sed 's/ *$//') || bad "pkg-config --libs: $libs"
slibs=$(pkg-config --static --libs sewerrt 2>&1) || bad "pkg-config --static --libs: $slibs"
case " $cflags " in *" -I$D$P/include "*) ;; *) bad "--cflags lacks -I$D$P/include: $cflags" ;; esac
[ "$libs" = "-L$L -lsewerrt" ] || bad "--libs: '$libs', not '-L$L -lsewerrt'"
for l in -lsewerrt -lcjson -lpng16 -lz -lOpenEXRCore -ldl -lpthread -lm; do
	case " $slibs " in *" $l"[-\ ]*) ;; *) bad "--static --libs lacks $l: $slibs" ;; esac
done
check "pkg-config reads sewerrt.pc: version $VERSION, -I and -L into the install, --static adds the archive's libraries"

# hello against the shared library
# shellcheck disable=SC2086
$CC $HELLO_CFLAGS -o "$T/hello" tests/install/hello.c $cflags $libs >"$T/cc.log" 2>&1 ||
	bad "cc hello.c \$(pkg-config --cflags --libs sewerrt): $(head -n 5 "$T/cc.log")"
check "hello.c compiles against the installed header and links the installed libsewerrt.so"

expected_hello="sewerrt $VERSION
10 objects, 4 lights
top-left 0.08 0.08 0.12"
(cd "$T" && LD_LIBRARY_PATH="$L" ./hello "$T/hello.pfm") >"$T/hello.out" 2>&1 ||
	bad "hello failed: $(head -n 5 "$T/hello.out")"
[ "$(cat "$T/hello.out")" = "$expected_hello" ] ||
	bad "hello printed:
$(cat "$T/hello.out")
    not:
$expected_hello"
readelf -d "$T/hello" | grep -q "(NEEDED).*\[libsewerrt.so.$SOMAJOR\]" ||
	bad "hello does not need libsewerrt.so.$SOMAJOR"
LD_LIBRARY_PATH="$L" ldd "$T/hello" >"$T/ldd.txt" 2>&1
grep -q "libsewerrt.so.$SOMAJOR => $L/libsewerrt.so.$SOMAJOR " "$T/ldd.txt" ||
	bad "ldd does not resolve libsewerrt.so.$SOMAJOR into the DESTDIR: $(grep sewerrt "$T/ldd.txt")"
check "hello runs on the installed libsewerrt.so.$SOMAJOR (ldd resolves it into the DESTDIR) and prints the version, the counts and the sky"

# hello against the static library: pkg-config --static gives what the
# archive needs; -l:libsewerrt.a takes the archive where -lsewerrt would
# take the shared library beside it
# shellcheck disable=SC2086,SC2046
$CC $HELLO_CFLAGS -o "$T/hello-static" tests/install/hello.c \
	$(pkg-config --static --cflags sewerrt) $(echo "$slibs" | sed 's/-lsewerrt /-l:libsewerrt.a /') \
	>"$T/cc.log" 2>&1 || bad "cc hello.c with --static: $(head -n 5 "$T/cc.log")"
readelf -d "$T/hello-static" 2>/dev/null | grep -q 'libsewerrt' && bad "hello-static needs libsewerrt.so"
(cd "$T" && ./hello-static "$T/hello-static.pfm") >"$T/hello.out" 2>&1 ||
	bad "hello-static failed: $(head -n 5 "$T/hello.out")"
[ "$(cat "$T/hello.out")" = "$expected_hello" ] || bad "hello-static printed: $(cat "$T/hello.out")"
check "hello links the installed libsewerrt.a with pkg-config --static and runs with no libsewerrt.so"
unset PKG_CONFIG_PATH PKG_CONFIG_SYSROOT_DIR

# the installed program
SRT=$D$P/bin/sewerrt
[ "$("$SRT" --version 2>&1)" = "sewerrt $VERSION" ] || bad "sewerrt --version: $("$SRT" --version 2>&1)"
readelf -d "$SRT" | grep -E -q '\((RPATH|RUNPATH)\)' && bad "the program has an rpath"
ldd "$SRT" >"$T/ldd.txt" 2>&1
grep -q sewerrt "$T/ldd.txt" && bad "the program needs a libsewerrt: $(grep sewerrt "$T/ldd.txt")"
grep -q -F "$ROOT" "$T/ldd.txt" && bad "the program loads from the source tree: $(grep -F "$ROOT" "$T/ldd.txt")"
grep -q 'not found' "$T/ldd.txt" && bad "ldd: $(grep 'not found' "$T/ldd.txt")"
check "the installed program needs no libsewerrt.so, no rpath and nothing of the build tree"

# the default scene: the installed program's image is hello's, bit for bit
(cd "$T" && "$SRT" --quiet --width 32 --height 24 -o "$T/default.pfm") >"$T/run.log" 2>&1 ||
	bad "sewerrt -o default.pfm: $(cat "$T/run.log")"
cmp -s "$T/default.pfm" "$T/hello.pfm" || bad "hello's image (shared) is not the program's"
cmp -s "$T/default.pfm" "$T/hello-static.pfm" || bad "hello's image (static) is not the program's"
check "hello's 32x24 render, shared and static, is the installed program's byte for byte"

# each installed scene renders from where it is installed (its meshes
# found beside it), as the source tree's copy does, run from elsewhere
n=0
for scene in "$D$P/share/sewerrt/scenes/"*.json; do
	name=${scene##*/}
	n=$((n + 1))
	(cd "$T" && "$SRT" "$scene" --quiet --width 32 --height 24 -o "$T/installed.png") \
		>"$T/run.log" 2>&1 || { bad "$name: $(cat "$T/run.log")"; continue; }
	"$BUILD/sewerrt" "scenes/$name" --quiet --width 32 --height 24 -o "$T/source.png" \
		>"$T/run.log" 2>&1 || { bad "source $name: $(cat "$T/run.log")"; continue; }
	cmp -s "$T/installed.png" "$T/source.png" || bad "$name renders otherwise installed"
done
k=$(find scenes -maxdepth 1 -name '*.json' | wc -l)
[ "$n" -eq "$k" ] || bad "$n scenes installed, $k in scenes/"
check "the installed program renders each of the $n installed scenes as the source tree's"

# the man pages: groff with every warning (-ww), none given
for page in "$D$P/share/man/man1/sewerrt.1" "$D$P/share/man/man5/sewerrt-scene.5"; do
	groff -man -ww -z "$page" >"$T/groff.txt" 2>&1 || bad "groff ${page##*/}: status $?"
	[ -s "$T/groff.txt" ] && bad "groff ${page##*/}: $(head -n 5 "$T/groff.txt")"
done
check "groff -man -ww reads sewerrt.1 and sewerrt-scene.5 without a warning"

# the text people read (plain ASCII: no bold, no underline), and its options
text() { groff -man -Tascii -P-c -P-b -P-u "$1" 2>/dev/null; }
text "$D$P/share/man/man1/sewerrt.1" >"$T/man1.txt"
text "$D$P/share/man/man5/sewerrt-scene.5" >"$T/man5.txt"
for s in NAME SYNOPSIS DESCRIPTION OPTIONS "THE DATASET VERB" "EXIT STATUS" ENVIRONMENT FILES \
	 EXAMPLES "SEE ALSO"; do
	grep -q "^$s\$" "$T/man1.txt" || bad "sewerrt.1 has no section $s"
done
for s in NAME SYNOPSIS DESCRIPTION "TOP-LEVEL KEYS" RENDER CAMERA RIG MATERIALS LIGHTS \
	 OBJECTS EXAMPLE "ERROR MESSAGES" "SEE ALSO"; do
	grep -q "^$s\$" "$T/man5.txt" || bad "sewerrt-scene.5 has no section $s"
done
for page in docs/man/sewerrt.1 docs/man/sewerrt-scene.5; do
	grep -q "^\.TH .* \"sewerrt $VERSION\" " "$page" || bad "${page##*/}: .TH does not say sewerrt $VERSION"
done
check "sewerrt.1 and sewerrt-scene.5 have their sections, and the header's version"

# options FILE: the options FILE names, long ones anywhere, short ones
# where an option's line starts
options() {
	{ grep -o -E -e '^ +-[a-z][ ,]' "$1" | tr -d ' ,'
	  grep -o -E -e '(^|[^a-z0-9-])--[a-z][a-z0-9-]*' "$1" | sed 's/^[^-]*//'; } | sort -u
}
"$SRT" --help >"$T/help.txt"
options "$T/help.txt" >"$T/help-options.txt"
# the page's own: in OPTIONS and THE DATASET VERB (SEE ALSO names pkg-config's)
sed -n '/^OPTIONS$/,/^EXIT STATUS$/p' "$T/man1.txt" >"$T/man1-options.txt"
options "$T/man1-options.txt" >"$T/man-options.txt"
[ "$(wc -l <"$T/help-options.txt")" -gt 50 ] ||
	bad "only $(wc -l <"$T/help-options.txt") options read from --help"
missing=$(comm -23 "$T/help-options.txt" "$T/man-options.txt" | tr '\n' ' ')
[ -z "$missing" ] || bad "sewerrt --help lists options sewerrt.1 lacks: $missing"
# the other way: each option the page names is the program's (--help's, or
# the American spelling it takes too)
extra=$(comm -13 "$T/help-options.txt" "$T/man-options.txt" | grep -v -x -e '--normalize-quaternions' |
	tr '\n' ' ')
[ -z "$extra" ] || bad "sewerrt.1 names options --help does not: $extra"
check "every option of sewerrt --help ($(wc -l <"$T/help-options.txt")) is in sewerrt.1, and no other"

# each camera key of the registry (docs/scene-format.md's table, which the
# registry suite keeps equal to the registry) is in sewerrt-scene.5
sed -n '/<!-- registry:keys -->/,/<!-- \/registry -->/s/^| `\([a-z_]*\)`.*/\1/p' \
	docs/scene-format.md >"$T/keys.txt"
[ "$(wc -l <"$T/keys.txt")" -gt 10 ] || bad "only $(wc -l <"$T/keys.txt") keys in docs/scene-format.md"
while read -r key; do
	grep -q -w -F "$key" "$T/man5.txt" || bad "sewerrt-scene.5 lacks the camera key $key"
done <"$T/keys.txt"
check "sewerrt-scene.5 names each of the registry's $(wc -l <"$T/keys.txt") camera keys"

# the scene page's example scene, as the page prints it, renders
sed -n '/^EXAMPLE$/,/^ERROR MESSAGES$/p' "$T/man5.txt" | sed -n '/^ *{$/,/^ *}$/p' >"$T/example.json"
(cd "$T" && "$SRT" example.json --quiet --width 40 --height 30 -o example.png) >"$T/run.log" 2>&1 ||
	bad "the example of sewerrt-scene.5: $(cat "$T/run.log")"
check "the example scene of sewerrt-scene.5 renders"

# Debian's Python looks where make install puts the package
for prefix in /usr/local /usr; do
	site=$($MAKE -s --no-print-directory PREFIX=$prefix \
		--eval 'print-python-site: ; @echo $(PYTHON_SITE)' print-python-site 2>&1)
	/usr/bin/python3 -c 'import sys; sys.exit(sys.argv[1] not in sys.path)' "$site" ||
		bad "PREFIX=$prefix: PYTHON_SITE $site is not on /usr/bin/python3's sys.path"
done
check "PYTHON_SITE for PREFIX=/usr/local and /usr is on Debian's Python path"

# the installed Python package, where the source tree has one: imported
# from where it is installed (from elsewhere, SEWERRT_LIBRARY unset), it
# loads the installed library beside it and renders the sky's colour;
# the byte code the import writes goes with it on uninstall
if [ -d python/sewerrt ]; then
	(cd "$T" && env -u SEWERRT_LIBRARY -u PYTHONDONTWRITEBYTECODE PYTHONPATH="$D$P/lib/$PYDIR/dist-packages" \
		${PY_PRELOAD:+LD_PRELOAD="$PY_PRELOAD" ASAN_OPTIONS=detect_leaks=0} /usr/bin/python3 -c '
import sewerrt
print(sewerrt.library_path)
print(sewerrt.__file__)
scene = sewerrt.Scene.default()
scene.settings.update(width=32, height=24)
print("top-left %g %g %g" % tuple(scene.render().rgb[0, 0]))
') >"$T/py.out" 2>&1 || bad "python: $(tail -n 5 "$T/py.out")"
	printf '%s\n' "$L/libsewerrt.so.$SOMAJOR" "$D$P/lib/$PYDIR/dist-packages/sewerrt/__init__.py" \
		"top-left 0.08 0.08 0.12" >"$T/py.want"
	cmp -s "$T/py.out" "$T/py.want" || bad "python printed:
$(cat "$T/py.out")
    not:
$(cat "$T/py.want")"
	ls "$D$P/lib/$PYDIR/dist-packages/sewerrt/__pycache__/"*.pyc >/dev/null 2>&1 ||
		bad "the import wrote no byte code"
	check "the installed Python package loads the installed libsewerrt.so.$SOMAJOR and renders"
fi

# uninstall removes what install put there, and no file of anyone else's
echo '{}' >"$D$P/share/sewerrt/scenes/mine.json"
echo 'not ours' >"$L/libother.so"
installs uninstall DESTDIR="$D" PREFIX=$P
left=$(listing "$D" | tr '\n' ' ')
[ "$left" = "644 usr/local/lib/libother.so 644 usr/local/share/sewerrt/scenes/mine.json " ] ||
	bad "after make uninstall: $left"
[ -d "$D$P/include/sewerrt" ] && bad "include/sewerrt is left"
[ -d "$D$P/share/sewerrt/scenes/meshes" ] && bad "share/sewerrt/scenes/meshes is left"
[ -d "$D$P/share/sewerrt/scenes/textures" ] && bad "share/sewerrt/scenes/textures is left"
rm -f "$D$P/share/sewerrt/scenes/mine.json" "$L/libother.so"
installs uninstall DESTDIR="$D" PREFIX=$P
[ -d "$D$P/share/sewerrt" ] && bad "share/sewerrt is left once empty"
[ -z "$(listing "$D")" ] || bad "after a second uninstall: $(listing "$D" | tr '\n' ' ')"
check "make uninstall removes exactly what make install put there (and its empty folders)"

# ---- into a PREFIX of its own, LIBDIR=PREFIX/lib64, no DESTDIR -------------
# (LDCONFIG=true: the loader's cache of this machine is not the test's)
P2=$T/prefix
installs install PREFIX="$P2" LIBDIR="$P2/lib64" LDCONFIG=true
grep -q '^libdir=${prefix}/lib64$' "$P2/lib64/pkgconfig/sewerrt.pc" ||
	bad "sewerrt.pc: $(grep '^libdir' "$P2/lib64/pkgconfig/sewerrt.pc" 2>&1)"
libs=$(PKG_CONFIG_PATH="$P2/lib64/pkgconfig" pkg-config --cflags --libs sewerrt 2>&1)
case " $libs " in *" -I$P2/include "*" -L$P2/lib64 -lsewerrt "*) ;; *) bad "pkg-config: $libs" ;; esac
# shellcheck disable=SC2086
$CC $HELLO_CFLAGS -o "$T/hello2" tests/install/hello.c $libs >"$T/cc.log" 2>&1 ||
	bad "cc: $(head -n 5 "$T/cc.log")"
(cd "$T" && LD_LIBRARY_PATH="$P2/lib64" ./hello2 "$T/hello2.pfm") >"$T/hello.out" 2>&1
[ "$(cat "$T/hello.out")" = "$expected_hello" ] || bad "hello printed: $(cat "$T/hello.out")"
installs uninstall PREFIX="$P2" LIBDIR="$P2/lib64" LDCONFIG=true
[ -z "$(listing "$P2")" ] || bad "after make uninstall: $(listing "$P2" | tr '\n' ' ')"
check "PREFIX and LIBDIR of one's own: sewerrt.pc read as written builds hello; uninstall leaves no file"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
