# make install / make uninstall, as a C library installs (the GNU Coding
# Standards' "Variables for Installation Directories" and DESTDIR):
#   $(BINDIR)/sewerrt                        the program
#   $(BINDIR)/sewerrt-mpi                    the MPI driver, where mpicc is there
#   $(LIBDIR)/libsewerrt.so.$(VERSION)       the shared library, soname
#            libsewerrt.so.$(SOMAJOR)        libsewerrt.so.$(SOMAJOR), with
#            libsewerrt.so                   the links the loader and -l find
#   $(LIBDIR)/libsewerrt.a                   the static library
#   $(INCLUDEDIR)/sewerrt/sewerrt.h          the public header
#   $(PKGCONFIGDIR)/sewerrt.pc               for pkg-config (mk/sewerrt.pc.in)
#   $(MANDIR)/man1/sewerrt.1, man5/sewerrt-scene.5   (docs/man/)
#   $(DATADIR)/scenes/...                    the example scenes, their meshes
#                                            and textures
#                                            and trajectory
#   $(PYTHON_SITE)/sewerrt/*.py              the Python package, when
#                                            python/sewerrt/ is there
# PREFIX defaults to /usr/local; DESTDIR stages the whole tree under
# another root (packaging, tests) and is written into no file. make
# uninstall, with the same variables, removes exactly these files, and the
# folders of sewerrt's own it leaves empty (include/sewerrt, share/sewerrt,
# the Python package's). make test-install (part of test-fast) checks it
# all: tests/install_test.sh.
#
# The installed program links libsewerrt.a, as build/sewerrt does: it
# needs no libsewerrt.so at run time, so it runs from any PREFIX (one the
# loader does not search, such as $HOME/.local, too) with no rpath and
# nothing of the build tree.

PREFIX       ?= /usr/local
BINDIR       ?= $(PREFIX)/bin
LIBDIR       ?= $(PREFIX)/lib
INCLUDEDIR   ?= $(PREFIX)/include
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
MANDIR       ?= $(PREFIX)/share/man
DATADIR      ?= $(PREFIX)/share/sewerrt
INSTALL      ?= install
# The loader's cache is refreshed after a real install as root (not under
# DESTDIR), so that programs find libsewerrt.so.0 in LIBDIR at once.
LDCONFIG     ?= ldconfig

# The Python package (python/sewerrt/, pure Python over cffi): Debian's
# Python looks in /usr/lib/python3/dist-packages for PREFIX=/usr and in
# $(PREFIX)/lib/python3.X/dist-packages otherwise (/usr/local/lib/python3.11
# on Debian 12; /usr/local/lib/python3/dist-packages is not on its path).
PYTHON         ?= /usr/bin/python3
PYTHON_VERSION  = $(shell $(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])')
PYTHON_SITE    ?= $(if $(filter /usr,$(PREFIX)),/usr/lib/python3/dist-packages,$(PREFIX)/lib/python$(PYTHON_VERSION)/dist-packages)
PYTHON_FILES   := $(sort $(wildcard python/sewerrt/*.py))

INSTALL_SCENES := $(sort $(wildcard scenes/*.json scenes/*.tum))
INSTALL_MESHES := $(sort $(wildcard scenes/meshes/*))
INSTALL_TEXTURES := $(sort $(wildcard scenes/textures/*))
INSTALL_MAN1   := docs/man/sewerrt.1
INSTALL_MAN5   := docs/man/sewerrt-scene.5

# The .pc file says where it is all installed, so it is written for the
# PREFIX and LIBDIR of each make install; libdir and includedir in terms
# of ${prefix} where they lie under it, as pkg-config's users expect.
# Requires.private and Libs.private are what libsewerrt.a needs: the
# libraries of the Makefile's LDLIBS_ALL (OpenEXR's C core alone, by its
# suffixed name), so that pkg-config --static --libs links the archive.
PC_DIR = $(patsubst $(PREFIX)/%,$${prefix}/%,$(1))

.PHONY: install install-python uninstall uninstall-python test-install FORCE
FORCE:

$(BUILD)/sewerrt.pc: mk/sewerrt.pc.in FORCE
	@mkdir -p $(BUILD)
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(call PC_DIR,$(LIBDIR))|' \
	    -e 's|@INCLUDEDIR@|$(call PC_DIR,$(INCLUDEDIR))|' -e 's|@VERSION@|$(VERSION)|' \
	    -e 's|@LIBS_PRIVATE@|$(EXR_LIBS) -ldl -lpthread -lm|' $< >$@.tmp
	mv $@.tmp $@

# sewerrt-mpi too where MPI is there (mk/mpi.mk, read after this file:
# hence the deferred = and the prerequisite added there).
INSTALL_MPI = $(filter 1,$(HAVE_MPI))

install: $(BUILD)/sewerrt $(BUILD)/libsewerrt.so $(BUILD)/libsewerrt.a $(BUILD)/sewerrt.pc \
		install-python
	$(INSTALL) -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(PKGCONFIGDIR) \
		$(DESTDIR)$(INCLUDEDIR)/sewerrt $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5 \
		$(DESTDIR)$(DATADIR)/scenes/meshes $(DESTDIR)$(DATADIR)/scenes/textures
	$(INSTALL) -m 755 $(BUILD)/sewerrt $(DESTDIR)$(BINDIR)/sewerrt
	$(if $(INSTALL_MPI),$(INSTALL) -m 755 $(BUILD)/sewerrt-mpi $(DESTDIR)$(BINDIR)/sewerrt-mpi)
	$(INSTALL) -m 644 $(BUILD)/libsewerrt.so.$(VERSION) $(BUILD)/libsewerrt.a $(DESTDIR)$(LIBDIR)
	ln -sf libsewerrt.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libsewerrt.so.$(SOMAJOR)
	ln -sf libsewerrt.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libsewerrt.so
	$(INSTALL) -m 644 include/sewerrt/sewerrt.h $(DESTDIR)$(INCLUDEDIR)/sewerrt
	$(INSTALL) -m 644 $(BUILD)/sewerrt.pc $(DESTDIR)$(PKGCONFIGDIR)
	$(INSTALL) -m 644 $(INSTALL_MAN1) $(DESTDIR)$(MANDIR)/man1
	$(INSTALL) -m 644 $(INSTALL_MAN5) $(DESTDIR)$(MANDIR)/man5
	$(INSTALL) -m 644 $(INSTALL_SCENES) $(DESTDIR)$(DATADIR)/scenes
	$(INSTALL) -m 644 $(INSTALL_MESHES) $(DESTDIR)$(DATADIR)/scenes/meshes
	$(INSTALL) -m 644 $(INSTALL_TEXTURES) $(DESTDIR)$(DATADIR)/scenes/textures
	@if [ -z "$(DESTDIR)" ] && [ "$$(id -u)" = 0 ]; then $(LDCONFIG); fi

# ---- the Python package (python/sewerrt/, when it is there) ----
install-python:
ifneq ($(PYTHON_FILES),)
	@case '$(PYTHON_SITE)' in */python/dist-packages) \
		echo "install: no $(PYTHON) to name Python's folder: give PYTHON_SITE" >&2; exit 1;; esac
	$(INSTALL) -d $(DESTDIR)$(PYTHON_SITE)/sewerrt
	$(INSTALL) -m 644 $(PYTHON_FILES) $(DESTDIR)$(PYTHON_SITE)/sewerrt
endif

# The byte code Python writes beside the modules when it imports them
# (__pycache__/NAME.cpython-XY.pyc) goes with them.
uninstall-python:
ifneq ($(PYTHON_FILES),)
	@case '$(PYTHON_SITE)' in */python/dist-packages) \
		echo "install: no $(PYTHON) to name Python's folder: give PYTHON_SITE" >&2; exit 1;; esac
	rm -f $(addprefix $(DESTDIR)$(PYTHON_SITE)/sewerrt/,$(notdir $(PYTHON_FILES))) \
		$(foreach f,$(notdir $(PYTHON_FILES:.py=)),$(DESTDIR)$(PYTHON_SITE)/sewerrt/__pycache__/$(f).*.pyc)
	@for d in $(DESTDIR)$(PYTHON_SITE)/sewerrt/__pycache__ $(DESTDIR)$(PYTHON_SITE)/sewerrt; do \
		if [ -d "$$d" ] && [ -z "$$(ls -A "$$d")" ]; then rmdir "$$d"; fi; \
	done
endif
# ---- end of the Python package ----

# rmdir removes sewerrt's own folders only when empty: a file someone
# else put there stays, with its folder.
uninstall: uninstall-python
	rm -f $(DESTDIR)$(BINDIR)/sewerrt $(DESTDIR)$(BINDIR)/sewerrt-mpi \
		$(DESTDIR)$(LIBDIR)/libsewerrt.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libsewerrt.so.$(SOMAJOR) \
		$(DESTDIR)$(LIBDIR)/libsewerrt.so $(DESTDIR)$(LIBDIR)/libsewerrt.a \
		$(DESTDIR)$(INCLUDEDIR)/sewerrt/sewerrt.h $(DESTDIR)$(PKGCONFIGDIR)/sewerrt.pc \
		$(DESTDIR)$(MANDIR)/man1/$(notdir $(INSTALL_MAN1)) \
		$(DESTDIR)$(MANDIR)/man5/$(notdir $(INSTALL_MAN5)) \
		$(addprefix $(DESTDIR)$(DATADIR)/scenes/,$(notdir $(INSTALL_SCENES))) \
		$(addprefix $(DESTDIR)$(DATADIR)/scenes/meshes/,$(notdir $(INSTALL_MESHES))) \
		$(addprefix $(DESTDIR)$(DATADIR)/scenes/textures/,$(notdir $(INSTALL_TEXTURES)))
	@for d in $(DESTDIR)$(INCLUDEDIR)/sewerrt $(DESTDIR)$(DATADIR)/scenes/meshes \
		  $(DESTDIR)$(DATADIR)/scenes/textures \
		  $(DESTDIR)$(DATADIR)/scenes $(DESTDIR)$(DATADIR); do \
		if [ -d "$$d" ] && [ -z "$$(ls -A "$$d")" ]; then rmdir "$$d"; fi; \
	done
	@if [ -z "$(DESTDIR)" ] && [ "$$(id -u)" = 0 ]; then $(LDCONFIG); fi

# Installs into a temporary DESTDIR and a temporary PREFIX, and checks
# what was installed with the tools that read it (tests/install_test.sh).
# The C program it builds against the installed library gets this
# build's flags, so under SAN=1 it runs under the sanitizers too.
test-install: $(BUILD)/sewerrt $(BUILD)/libsewerrt.so $(BUILD)/libsewerrt.a
	MAKE='$(MAKE)' BUILD='$(BUILD)' SAN='$(SAN)' CC='$(CC)' \
		HELLO_CFLAGS='$(WARN) $(OPT) -Werror' \
		PY_PRELOAD='$(if $(filter 1,$(SAN)),$(shell $(CC) -print-file-name=libasan.so))' \
		sh tests/install_test.sh
	sh tests/deps_test.sh

test-fast: test-install
