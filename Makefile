# sewerrt: `make run` renders the default scene to build/default.png,
# `make test` builds and runs the whole test suite (also under ASan+UBSan,
# and the threaded suites under TSan).
# make install puts the program, the library, its header, sewerrt.pc, the
# man pages and the example scenes under PREFIX (mk/install.mk).
# The Debian packages a target needs (deps/*.txt) are installed when
# missing, or named in the one apt-get line that would (tools/install-deps.sh).

BUILD   ?= build
SAN     ?=
CC      ?= cc
LD      ?= ld
OBJCOPY ?= objcopy
PKGS    := libcjson libpng zlib assimp stb

WARN    := -std=c11 -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes
OPT     := -O2 -g
ifeq ($(SAN),1)
OPT     := -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
endif
ifeq ($(SAN),thread)
OPT     := -O1 -g -fsanitize=thread
endif
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS))
PKG_LIBS   = $(shell pkg-config --libs $(filter-out assimp,$(PKGS)))
# assimp is opened at run time by the first mesh import
# (src/load/assimp_api.h), never linked: it and the C++ libraries it needs
# were a quarter of the program's start-up. Its headers give the types;
# the soname comes from the libassimp.so they belong to.
ASSIMP_SONAME = $(shell objdump -p $(shell pkg-config --variable=libdir assimp)/libassimp.so \
		  2>/dev/null | sed -n 's/^ *SONAME *//p')
# OpenEXR through its C API alone (src/image/exr_writer.c): the core
# library needs only zlib and libc, while `pkg-config --libs OpenEXR` adds
# the C++ libraries (OpenEXR, OpenEXRUtil, Iex, IlmThread, Imath) that
# sewerrt never calls. Its .pc file names the header folder and the
# version suffix of the library's name (-3_1), so both come from it.
EXR_CFLAGS = -I$(shell pkg-config --variable=OpenEXR_includedir OpenEXR)
EXR_LIBS   = -lOpenEXRCore$(shell pkg-config --variable=libsuffix OpenEXR)
# The preview window (cli/preview.c) is the program's alone: SDL2's
# header is compiled into its units, and the library is opened at run time
# when a window is asked for (cli/sdl_api.h), never linked: it and the 50
# libraries it needs were most of the program's start-up.
SDL_CFLAGS = $(shell pkg-config --cflags sdl2)
SDL_LIBS   = -ldl
CPPFLAGS   = -Iinclude -Isrc -D_POSIX_C_SOURCE=200809L $(PKG_CFLAGS) $(EXR_CFLAGS)
# sqrt and the other math functions need not set errno: nothing reads it
# after them, and with it GCC guards every sqrt with a test and a call to
# libm for a negative argument. The results are the same bits (IEEE
# square root either way); the default scene's render runs 1.7 % fewer
# instructions (docs/benchmarks.md).
FP_FLAGS   = -fno-math-errno
CFLAGS_ALL = $(WARN) $(OPT) $(FP_FLAGS) -fvisibility=hidden -MMD -MP $(CFLAGS)
LDLIBS_ALL = $(PKG_LIBS) $(EXR_LIBS) -ldl -lpthread -lm $(LDLIBS)

# The version, written once in the public header; the shared library's
# soname carries its major number (libsewerrt.so.0).
VERSION  := $(shell sed -n 's/^\#define SRT_VERSION_STRING "\(.*\)"/\1/p' include/sewerrt/sewerrt.h)
SOMAJOR  := $(firstword $(subst ., ,$(VERSION)))

LIB_SRC  := $(sort $(wildcard src/*/*.c))
# cli/mpi.c is the MPI driver's main (mk/mpi.mk), not the program's
CLI_SRC  := $(sort $(filter-out cli/mpi.c,$(wildcard cli/*.c)))
TEST_SRC := $(sort $(wildcard tests/*.c))
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/obj/%.o)
TEST_OBJ := $(TEST_SRC:%.c=$(BUILD)/obj/%.o)

.PHONY: all deps run test test-fast test-san test-tsan clean
.DEFAULT_GOAL := all

all: deps $(BUILD)/sewerrt $(BUILD)/run_tests $(BUILD)/libsewerrt.so

# The Debian packages of the goals asked for: the build's always
# (deps/build.txt), the tests' for the test goals, and those the mk/*.mk
# files add for theirs (bench, fuzz, stress).
DEPS_LISTS := deps/build.txt
ifneq ($(filter test test-fast test-san test-tsan test-install test-python test-mpi% fuzz-replay%,$(MAKECMDGOALS)),)
DEPS_LISTS += deps/test.txt
endif

deps:
	@sh tools/install-deps.sh --for 'make$(if $(MAKECMDGOALS), $(MAKECMDGOALS))' $(DEPS_LISTS)

# deps is order-only: under make -j, nothing compiles before the packages
# are there.
$(BUILD)/obj/%.o: %.c | deps
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS_ALL) $(PIC) -c $< -o $@

# The library's objects serve the shared library too, so they are
# position-independent; with hidden visibility their calls to one another
# stay direct, so this costs the renderer nothing measurable
# (docs/benchmarks.md).
$(LIB_OBJ): PIC := -fPIC
$(BUILD)/obj/src/load/assimp_api.o: CPPFLAGS += $(if $(ASSIMP_SONAME),-DASSIMP_SONAME='"$(ASSIMP_SONAME)"')

# The library is one relocatable object whose hidden symbols are made
# local, so only the srt_ API is visible to programs that link it. The
# tests link the objects themselves, to reach the internals.
$(BUILD)/sewerrt-lib.o: $(LIB_OBJ)
	$(LD) -r -o $@.tmp $^
	$(OBJCOPY) --localize-hidden $@.tmp $@
	@rm -f $@.tmp

$(BUILD)/libsewerrt.a: $(BUILD)/sewerrt-lib.o
	@rm -f $@
	ar rcs $@ $^

# The shared library, for programs and bindings (the Python package)
# that load it: libsewerrt.so.VERSION, its soname libsewerrt.so.MAJOR,
# and the libsewerrt.so link that -lsewerrt finds.
$(BUILD)/libsewerrt.so.$(VERSION): $(BUILD)/sewerrt-lib.o
	$(CC) $(OPT) -shared -Wl,-soname,libsewerrt.so.$(SOMAJOR) -Wl,-z,defs $^ -o $@ $(LDLIBS_ALL)

$(BUILD)/libsewerrt.so: $(BUILD)/libsewerrt.so.$(VERSION)
	ln -sf libsewerrt.so.$(VERSION) $(BUILD)/libsewerrt.so.$(SOMAJOR)
	ln -sf libsewerrt.so.$(VERSION) $@

$(BUILD)/obj/cli/preview.o $(BUILD)/obj/cli/sdl_api.o: CPPFLAGS += $(SDL_CFLAGS)

$(BUILD)/sewerrt: $(CLI_OBJ) $(BUILD)/libsewerrt.a
	$(CC) $(OPT) $^ -o $@ $(LDLIBS_ALL) $(SDL_LIBS)

$(BUILD)/run_tests: $(TEST_OBJ) $(LIB_OBJ)
	$(CC) $(OPT) $^ -o $@ $(LDLIBS_ALL)

run: all
	$(BUILD)/sewerrt -o $(BUILD)/default.png

# The public header alone must compile as C11.
$(BUILD)/header-check.o: include/sewerrt/sewerrt.h
	@mkdir -p $(BUILD)
	printf '#include <sewerrt/sewerrt.h>\nint main(void) { return srt_status_name(SRT_OK) == 0; }\n' | \
		$(CC) -std=c11 -Wall -Wextra -Wpedantic -Werror -Iinclude -x c -c - -o $@

test-fast: all $(BUILD)/header-check.o test-python
	SEWERRT_BIN=$(BUILD)/sewerrt SEWERRT_BUILD=$(BUILD) $(BUILD)/run_tests
	SEWERRT_BIN=$(BUILD)/sewerrt SEWERRT_BUILD=$(BUILD) sh tests/cli_test.sh
	SEWERRT_BIN=$(BUILD)/sewerrt SEWERRT_BUILD=$(BUILD) sh tests/cli_dataset.sh
	SEWERRT_BIN=$(BUILD)/sewerrt /usr/bin/python3 tests/cli_preview.py
	/usr/bin/python3 tests/layering.py $(BUILD)

# The Python package (python/sewerrt) against this build's library. A
# sanitizer build's library needs the ASan runtime loaded first; leak
# reports are off, as they would list the interpreter's own allocations
# (tests/python/test_render.py checks the package's memory instead, by
# its RSS: hence a quarantine of freed memory of 32 MB, which its warm-up
# renders fill, rather than ASan's 256 MB, whose filling looked like a
# leak or not by the tests that ran before). No bytecode or pytest cache
# is left in the source tree.
.PHONY: test-python
test-python: $(BUILD)/libsewerrt.so $(BUILD)/sewerrt
	$(if $(filter 1,$(SAN)),LD_PRELOAD=$$($(CC) -print-file-name=libasan.so) ASAN_OPTIONS=detect_leaks=0:quarantine_size_mb=32) \
	SEWERRT_LIBRARY=$(abspath $(BUILD))/libsewerrt.so.0 SEWERRT_BIN=$(BUILD)/sewerrt \
	SEWERRT_BUILD=$(BUILD) PYTHONDONTWRITEBYTECODE=1 \
		/usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python

test-san:
	$(MAKE) BUILD=$(BUILD)/san SAN=1 test-fast

# ThreadSanitizer over the suites that run the threaded renderer.
test-tsan:
	$(MAKE) BUILD=$(BUILD)/tsan SAN=thread all
	SEWERRT_BUILD=$(BUILD)/tsan $(BUILD)/tsan/run_tests render tracer scene sampling truth bvh dataset
	SEWERRT_BIN=$(BUILD)/tsan/sewerrt /usr/bin/python3 tests/cli_preview.py passes_then_keys

# fuzz-replay: every fuzz seed once through its harnesses (mk/fuzz.mk)
test: test-fast test-san test-tsan fuzz-replay test-mpi test-mpi-san

clean:
	rm -rf build

# Targets kept beside their tools: make bench (mk/bench.mk), make figures
# (mk/figures.mk), make fuzz and fuzz-replay (mk/fuzz.mk), make install,
# uninstall and test-install (mk/install.mk).
include $(wildcard mk/*.mk)

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(TEST_OBJ:.o=.d)
