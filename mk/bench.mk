# make bench: sewerrt against its peers (POV-Ray 3.7, Embree 3), on this
# machine, in one run; prints the table and writes build/bench/results.md
# (docs/benchmarks.md describes the rows). Knobs (environment or make
# variables): BENCH_REPEAT (sewerrt runs, default 5), BENCH_POV_REPEAT
# (POV-Ray runs, 3), BENCH_RAY_REPEAT (ray-throughput runs, 5),
# BENCH_BUILD_REPEAT (BVH builds, 3), BENCH_SIDE (primary rays per side,
# 1024), BENCH_MESHES (bunny dragon), BENCH_WIDTH / BENCH_HEIGHT (1920 x
# 1080), BENCH_THREADS (all cores), BENCH_RAY_BUDGET (600 s: a mesh whose
# rays would take longer is skipped, saying so), BENCH_PROFILE (1),
# BENCH_DATASET_FRAMES (the dataset row's frames, 100).

BENCH_OUT := $(BUILD)/bench

# the peers and the mesh tools, installed for make bench (deps/bench.txt)
ifneq ($(filter bench bench-tools,$(MAKECMDGOALS)),)
DEPS_LISTS += deps/bench.txt
endif

.PHONY: bench bench-tools

bench-tools: $(BENCH_OUT)/rays $(BENCH_OUT)/imgcmp $(BENCH_OUT)/breakdown $(BENCH_OUT)/png_choice

# The allocation functions are wrapped, so that the harness can count the
# heap the commit keeps (bench/alloc_count.c).
BENCH_WRAP := -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=aligned_alloc,--wrap=posix_memalign

$(BENCH_OUT)/rays: $(BUILD)/obj/bench/rays.o $(BUILD)/obj/bench/alloc_count.o $(LIB_OBJ)
	@mkdir -p $(dir $@)
	$(CC) $(OPT) $(BENCH_WRAP) $^ -o $@ $(LDLIBS_ALL)

# the phases of a whole run through the public library (bench/breakdown.c)
$(BENCH_OUT)/breakdown: $(BUILD)/obj/bench/breakdown.o $(BUILD)/libsewerrt.a
	@mkdir -p $(dir $@)
	$(CC) $(OPT) $^ -o $@ $(LDLIBS_ALL)

# libpng's settings on a rendered frame (bench/png_choice.c)
$(BENCH_OUT)/png_choice: $(BUILD)/obj/bench/png_choice.o $(LIB_OBJ)
	@mkdir -p $(dir $@)
	$(CC) $(OPT) $^ -o $@ $(LDLIBS_ALL)

$(BENCH_OUT)/imgcmp: $(BUILD)/obj/bench/imgcmp.o
	@mkdir -p $(dir $@)
	$(CC) $(OPT) $^ -o $@ $(PKG_LIBS) -lm

# Embree is a peer, not a dependency: when it cannot be built the driver
# says so ("skipped: ...") instead of the build failing.
$(BENCH_OUT)/embree_rays: bench/embree_rays.c bench/rays_common.h
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(OPT) -D_POSIX_C_SOURCE=200809L \
		bench/embree_rays.c -o $@ -lembree3 -lpthread -lm

bench: all bench-tools
	@$(MAKE) --no-print-directory $(BENCH_OUT)/embree_rays >$(BENCH_OUT)/embree_build.log 2>&1 || \
		rm -f $(BENCH_OUT)/embree_rays
	BUILD=$(BUILD) sh bench/run.sh

-include $(BUILD)/obj/bench/rays.d $(BUILD)/obj/bench/imgcmp.d $(BUILD)/obj/bench/alloc_count.d \
	$(BUILD)/obj/bench/breakdown.d $(BUILD)/obj/bench/png_choice.d
