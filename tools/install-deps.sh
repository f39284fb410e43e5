#!/bin/sh
# Checks that the Debian packages of the lists given are there, and
# installs those that are missing when it can:
#   sh tools/install-deps.sh [--for WHAT] [LIST...]
# LIST defaults to deps/build.txt; WHAT names the make target in the
# messages (default "make"). deps/build.txt describes the lists: each
# package is judged by what it provides (a library's .pc file through
# pkg-config, a program on PATH, a file), so that make builds without
# root, and without dpkg, wherever the libraries are.
# Nothing missing: silent, status 0. Missing, as root: apt-get installs
# them. Missing, not root: one sentence and the one line that would
# install them (sudo apt-get install -y PKG...), status 1.
set -eu
here=$(dirname "$0")
what="make"
if [ "${1:-}" = --for ]; then
	what=$2
	shift 2
fi
[ $# -gt 0 ] || set -- "$here/../deps/build.txt"

have_pkg_config=1
command -v pkg-config >/dev/null 2>&1 || have_pkg_config=0
pc_said=0

dpkg_installed() {
	command -v dpkg-query >/dev/null 2>&1 || return 1
	case $(dpkg-query -W -f='${Status}' "$1" 2>/dev/null || true) in
	*"install ok installed"*) return 0 ;;
	esac
	return 1
}

# present PKG CHECK...: whether PKG is there, by each of its checks
present() {
	pkg=$1
	shift
	[ $# -gt 0 ] || { dpkg_installed "$pkg"; return; }
	for check in "$@"; do
		case $check in
		pc:*)
			if [ $have_pkg_config = 0 ]; then
				# no pkg-config to ask: the package database may know
				if [ $pc_said = 0 ]; then
					echo "install-deps: pkg-config is not installed, and make finds" \
					     "the libraries through it (${check#pc:} and the others)" >&2
					pc_said=1
				fi
				dpkg_installed "$pkg" || return 1
			else
				pkg-config --exists "${check#pc:}" || return 1
			fi
			;;
		cmd:*) command -v "${check#cmd:}" >/dev/null 2>&1 || return 1 ;;
		file:*) [ -e "${check#file:}" ] || return 1 ;;
		*)
			echo "install-deps: $pkg: unknown check '$check'" >&2
			exit 2
			;;
		esac
	done
}

# check_all LIST...: sets missing to every package of the lists that is
# not there, each once, in the lists' order
check_all() {
	missing=""
	seen=" "
	for list in "$@"; do
		[ -r "$list" ] || { echo "install-deps: cannot read $list" >&2; exit 2; }
		while read -r pkg checks; do
			[ -n "$pkg" ] || continue
			case $seen in *" $pkg "*) continue ;; esac
			seen="$seen$pkg "
			# shellcheck disable=SC2086
			present "$pkg" $checks || missing="$missing $pkg"
		done <<EOF
$(sed -e 's/#.*//' "$list")
EOF
	done
}
check_all "$@"
[ -z "$missing" ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
	echo "install-deps: $what needs these Debian packages, which are not installed," \
	     "and only root can install them:" >&2
	echo "sudo apt-get install -y$missing" >&2
	exit 1
fi
if ! command -v apt-get >/dev/null 2>&1; then
	echo "install-deps: $what needs these packages, and there is no apt-get here" \
	     "to install them:$missing" >&2
	exit 1
fi
echo "install-deps: $what needs:$missing; installing them" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >&2
# shellcheck disable=SC2086
apt-get install -y -qq --no-install-recommends $missing >&2
# a package that installed but whose check still fails: the list is wrong
command -v pkg-config >/dev/null 2>&1 && have_pkg_config=1
check_all "$@"
if [ -n "$missing" ]; then
	echo "install-deps: still missing after apt-get:$missing (the checks in $* are wrong)" >&2
	exit 1
fi
