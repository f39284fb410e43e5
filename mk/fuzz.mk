# Fuzzing (docs/testing.md, "Fuzzing"): libFuzzer harnesses in tests/fuzz/,
# built with clang under ASan+UBSan against the library's own objects.
#   make fuzz          runs each harness for FUZZ_SECONDS (default 600),
#                      new inputs in $(FUZZ_OUT)/corpus/NAME, findings in
#                      $(FUZZ_OUT)/findings/NAME (crash-*, leak-*, timeout-*)
#   make fuzz-replay   runs every seed once through its harnesses, no
#                      fuzzing (part of make test; seconds)
#   make fuzz-replay-mesh-crashes  the inputs that crash libassimp
#                      (tests/fuzz/mesh-crashes/), through the mesh harness
#                      and so the importer's isolation; part of fuzz-replay
#                      (FUZZ_MESH_CRASHES=0 leaves them out).
# Knobs: FUZZ_SECONDS, FUZZ_CC (clang), FUZZ_ARGS (extra libFuzzer flags),
# FUZZ_HARNESSES (which of scene render mesh trajectory to run).

FUZZ_OUT       ?= $(BUILD)/fuzz
FUZZ_CC        ?= clang
FUZZ_SECONDS   ?= 600
FUZZ_ARGS      ?=
FUZZ_HARNESSES ?= scene render mesh trajectory
FUZZ_MESH_CRASHES ?= 1
FUZZ_SAN  := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_OPT  := -O1 -g $(FUZZ_SAN)
FUZZ_DIR  := tests/fuzz

# clang, its fuzzer runtime and gdb, installed for make fuzz (deps/fuzz.txt)
ifneq ($(filter fuzz fuzz-build,$(MAKECMDGOALS)),)
DEPS_LISTS += deps/fuzz.txt
endif

# The library compiled for the fuzzer: coverage instrumentation
# (fuzzer-no-link) plus the sanitizers, in its own tree.
FUZZ_LIB_OBJ := $(LIB_SRC:%.c=$(FUZZ_OUT)/obj/%.o)
FUZZ_COMMON  := $(FUZZ_OUT)/obj/$(FUZZ_DIR)/fuzz_common.o
FUZZ_STAND_IN := $(FUZZ_OUT)/obj/$(FUZZ_DIR)/fuzz_stand_in.o

$(FUZZ_OUT)/obj/%.o: %.c | deps
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(CPPFLAGS) $(WARN) $(FUZZ_OPT) -fsanitize=fuzzer-no-link \
		-DFUZZ_MESH_DIR='"$(abspath $(FUZZ_DIR)/meshes)"' -MMD -MP -c $< -o $@

# assimp's soname, as for the library's own objects (the Makefile)
$(FUZZ_OUT)/obj/src/load/assimp_api.o: CPPFLAGS += $(if $(ASSIMP_SONAME),-DASSIMP_SONAME='"$(ASSIMP_SONAME)"')

# The scene harnesses' mesh objects and image textures go through the
# stand-ins of fuzz_stand_in.c (fuzz_common.h says why); the mesh harness
# imports for real.
FUZZ_WRAP := -Wl,--wrap=srt_scene_add_mesh_file,--wrap=srt_scene_add_texture

$(FUZZ_OUT)/fuzz_scene: $(FUZZ_OUT)/obj/$(FUZZ_DIR)/fuzz_scene.o $(FUZZ_COMMON) $(FUZZ_STAND_IN) \
		$(FUZZ_LIB_OBJ)
	$(FUZZ_CC) $(FUZZ_OPT) -fsanitize=fuzzer $(FUZZ_WRAP) $^ -o $@ $(LDLIBS_ALL)

$(FUZZ_OUT)/fuzz_render: $(FUZZ_OUT)/obj/$(FUZZ_DIR)/fuzz_render.o $(FUZZ_COMMON) $(FUZZ_STAND_IN) \
		$(FUZZ_LIB_OBJ)
	$(FUZZ_CC) $(FUZZ_OPT) -fsanitize=fuzzer $(FUZZ_WRAP) $^ -o $@ $(LDLIBS_ALL)

$(FUZZ_OUT)/fuzz_mesh: $(FUZZ_OUT)/obj/$(FUZZ_DIR)/fuzz_mesh.o $(FUZZ_COMMON) $(FUZZ_LIB_OBJ)
	$(FUZZ_CC) $(FUZZ_OPT) -fsanitize=fuzzer $^ -o $@ $(LDLIBS_ALL)

$(FUZZ_OUT)/fuzz_trajectory: $(FUZZ_OUT)/obj/$(FUZZ_DIR)/fuzz_trajectory.o $(FUZZ_COMMON) \
		$(FUZZ_LIB_OBJ)
	$(FUZZ_CC) $(FUZZ_OPT) -fsanitize=fuzzer $^ -o $@ $(LDLIBS_ALL)

# The dictionary: the format's keys by hand, the camera's from the registry.
$(FUZZ_OUT)/gen_dict: $(FUZZ_DIR)/gen_dict.c $(BUILD)/libsewerrt.a
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(WARN) -O1 $^ -o $@ $(LDLIBS_ALL)

$(FUZZ_OUT)/scene.dict: $(FUZZ_DIR)/scene-format.dict $(FUZZ_OUT)/gen_dict
	{ cat $(FUZZ_DIR)/scene-format.dict; $(FUZZ_OUT)/gen_dict; } >$@.tmp && mv $@.tmp $@

FUZZ_BINS := $(FUZZ_OUT)/fuzz_scene $(FUZZ_OUT)/fuzz_render $(FUZZ_OUT)/fuzz_mesh \
	     $(FUZZ_OUT)/fuzz_trajectory

.PHONY: fuzz fuzz-build fuzz-replay fuzz-replay-mesh-crashes

fuzz-build: $(FUZZ_BINS) $(FUZZ_OUT)/scene.dict

# Per harness: its seeds, dictionary and limits. -max_len: the largest
# seed scene is 5.5 KB, the mesh seeds are kept under 16 KB. -timeout: one
# input takes milliseconds (an import about 40 ms); seconds mean a hang
# (the 36-byte PLY header), and the mesh harness meets many: each costs
# the run its timeout.
FUZZ_SEEDS_scene  := $(FUZZ_DIR)/corpus/scene
FUZZ_SEEDS_render := $(FUZZ_DIR)/corpus/scene
FUZZ_SEEDS_mesh   := $(FUZZ_DIR)/corpus/mesh
FUZZ_SEEDS_trajectory := $(FUZZ_DIR)/corpus/trajectory
FUZZ_FLAGS_scene  := -max_len=8192 -timeout=10 -dict=$(FUZZ_OUT)/scene.dict
FUZZ_FLAGS_render := -max_len=8192 -timeout=10 -dict=$(FUZZ_OUT)/scene.dict
FUZZ_FLAGS_mesh   := -max_len=16384 -timeout=3 -dict=$(FUZZ_DIR)/mesh.dict
FUZZ_FLAGS_trajectory := -max_len=8192 -timeout=10 -dict=$(FUZZ_DIR)/trajectory.dict
# assimp's leaks on failed imports are not sewerrt's (lsan-assimp.supp)
FUZZ_ENV_mesh     := LSAN_OPTIONS=suppressions=$(abspath $(FUZZ_DIR)/lsan-assimp.supp) \
		     ASAN_OPTIONS=fast_unwind_on_malloc=0
# UBSan's report with its stack, so that a finding says where it is
FUZZ_UBSAN := UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# One worker, one job (the machine is shared). The scene harnesses stop at
# their first finding: that is sewerrt's code, and one report is the bug.
# The mesh harness runs with -fork=1 (still one worker) and keeps going
# past crashes, since it meets assimp's; tests/fuzz/triage.sh sorts the
# saved findings by whose code the stack ends in. (-fork costs the scene
# loader three quarters of its 20,000 runs a second: a job restarts often.)
# A timeout that strikes inside ASan's allocator deadlocks libFuzzer's
# alarm handler (it allocates), and in fork mode the parent waits on that
# job for ever: GNU timeout, which signals its whole process group, ends a
# run stuck 300 s past FUZZ_SECONDS.
FUZZ_MODE_scene  :=
FUZZ_MODE_render :=
FUZZ_MODE_mesh   := -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1
FUZZ_MODE_trajectory :=
fuzz: fuzz-build
	@for h in $(FUZZ_HARNESSES); do \
		mkdir -p $(FUZZ_OUT)/corpus/$$h $(FUZZ_OUT)/findings/$$h; \
		case $$h in \
		scene) seeds="$(FUZZ_SEEDS_scene)"; flags="$(FUZZ_FLAGS_scene) $(FUZZ_MODE_scene)"; env=;; \
		render) seeds="$(FUZZ_SEEDS_render)"; flags="$(FUZZ_FLAGS_render) $(FUZZ_MODE_render)"; env=;; \
		mesh) seeds="$(FUZZ_SEEDS_mesh)"; flags="$(FUZZ_FLAGS_mesh) $(FUZZ_MODE_mesh)"; env="$(FUZZ_ENV_mesh)";; \
		trajectory) seeds="$(FUZZ_SEEDS_trajectory)"; flags="$(FUZZ_FLAGS_trajectory) $(FUZZ_MODE_trajectory)"; env=;; \
		esac; \
		echo "fuzz: $$h for $(FUZZ_SECONDS) s, log in $(FUZZ_OUT)/$$h.log"; \
		timeout -k 30 $$(($(FUZZ_SECONDS) + 300)) \
		env $$env $(FUZZ_UBSAN) $(FUZZ_OUT)/fuzz_$$h $$flags -max_total_time=$(FUZZ_SECONDS) \
			-artifact_prefix=$(FUZZ_OUT)/findings/$$h/ $(FUZZ_ARGS) \
			$(FUZZ_OUT)/corpus/$$h $$seeds >$(FUZZ_OUT)/$$h.log 2>&1; \
		rc=$$?; tail -n 3 $(FUZZ_OUT)/$$h.log; \
		FUZZ_OUT=$(FUZZ_OUT) FUZZ_TIMEOUT=$$(echo "$$flags" | sed -n 's/.*-timeout=\([0-9]*\).*/\1/p') \
			sh $(FUZZ_DIR)/triage.sh $$h; \
		[ $$rc = 0 ] || echo "fuzz: $$h stopped on a finding (exit $$rc)"; \
	done

# make test: every seed once through each harness that reads it, under
# ASan+UBSan+LSan; a harness stops at the first report, failing the target.
# Files, not folders: given files, libFuzzer runs each and never fuzzes.
FUZZ_REPLAY_scene := $(wildcard $(FUZZ_DIR)/corpus/scene/*) $(wildcard $(FUZZ_DIR)/crashes-found/scene/*)
FUZZ_REPLAY_render := $(wildcard $(FUZZ_DIR)/corpus/scene/*) $(wildcard $(FUZZ_DIR)/crashes-found/render/*)
FUZZ_REPLAY_mesh := $(wildcard $(FUZZ_DIR)/corpus/mesh/*) $(wildcard $(FUZZ_DIR)/crashes-found/mesh/*)
FUZZ_REPLAY_trajectory := $(wildcard $(FUZZ_DIR)/corpus/trajectory/*) \
			  $(wildcard $(FUZZ_DIR)/crashes-found/trajectory/*)

fuzz-replay: fuzz-build $(if $(filter 1,$(FUZZ_MESH_CRASHES)),fuzz-replay-mesh-crashes)
	@echo "fuzz-replay: $(words $(FUZZ_REPLAY_scene)) scenes, $(words $(FUZZ_REPLAY_render)) renders, $(words $(FUZZ_REPLAY_mesh)) meshes, $(words $(FUZZ_REPLAY_trajectory)) trajectories"
	@$(FUZZ_UBSAN) $(FUZZ_OUT)/fuzz_scene -timeout=10 $(FUZZ_REPLAY_scene) \
		2>$(FUZZ_OUT)/replay-scene.log || { tail -n 40 $(FUZZ_OUT)/replay-scene.log; exit 1; }
	@$(FUZZ_UBSAN) $(FUZZ_OUT)/fuzz_render -timeout=20 $(FUZZ_REPLAY_render) \
		2>$(FUZZ_OUT)/replay-render.log || { tail -n 40 $(FUZZ_OUT)/replay-render.log; exit 1; }
	@$(FUZZ_ENV_mesh) $(FUZZ_UBSAN) $(FUZZ_OUT)/fuzz_mesh -timeout=20 $(FUZZ_REPLAY_mesh) \
		2>$(FUZZ_OUT)/replay-mesh.log || { tail -n 40 $(FUZZ_OUT)/replay-mesh.log; exit 1; }
	@$(FUZZ_UBSAN) $(FUZZ_OUT)/fuzz_trajectory -timeout=10 $(FUZZ_REPLAY_trajectory) \
		2>$(FUZZ_OUT)/replay-trajectory.log || { tail -n 40 $(FUZZ_OUT)/replay-trajectory.log; exit 1; }
	@echo "fuzz-replay: every input passed its harnesses under ASan+UBSan+LSan"

# Crash libassimp (SIGSEGV, SIGBUS, abort, endless loops): each must come
# back as an error naming the file, through the importer's isolation.
fuzz-replay-mesh-crashes: fuzz-build
	$(FUZZ_ENV_mesh) $(FUZZ_UBSAN) $(FUZZ_OUT)/fuzz_mesh -timeout=60 \
		$(filter-out %/README.md,$(wildcard $(FUZZ_DIR)/mesh-crashes/*)) \
		2>$(FUZZ_OUT)/replay-mesh-crashes.log || \
		{ tail -n 40 $(FUZZ_OUT)/replay-mesh-crashes.log; exit 1; }

-include $(FUZZ_LIB_OBJ:.o=.d) $(wildcard $(FUZZ_OUT)/obj/$(FUZZ_DIR)/*.d)
