# make stress: the stress runs of docs/testing.md ("Stress"), not in make
# test. Generates (never commits) a scene of 10^6 spheres and one of 10^7
# triangles into $(BUILD)/stress, loads, commits and renders each at
# 640 x 480 under /usr/bin/time -v (wall time, peak resident memory), then
# renders the thesis scene at STRESS_SIDE with STRESS_SAMPLES samples
# under --threads 1, 2 and 64 and compares the linear PFMs byte for byte.
# Knobs: STRESS_SPHERES (10^6), STRESS_TRIANGLES (10^7), STRESS_SIDE
# (1280x960), STRESS_SAMPLES (16).

STRESS_OUT       := $(BUILD)/stress
STRESS_SPHERES   ?= 1000000
STRESS_TRIANGLES ?= 10000000
STRESS_SIDE      ?= 1280x960
STRESS_SAMPLES   ?= 16

# /usr/bin/time and NumPy, installed for make stress (deps/stress.txt)
ifneq ($(filter stress,$(MAKECMDGOALS)),)
DEPS_LISTS += deps/stress.txt
endif

.PHONY: stress

stress: all
	@mkdir -p $(STRESS_OUT)
	/usr/bin/python3 tools/stress_scenes.py $(STRESS_OUT) $(STRESS_SPHERES) $(STRESS_TRIANGLES)
	@for s in spheres triangles; do \
		echo "== $$s"; \
		/usr/bin/time -v $(BUILD)/sewerrt $(STRESS_OUT)/$$s.json \
			-o $(STRESS_OUT)/$$s.png 2>$(STRESS_OUT)/$$s.time || \
			{ cat $(STRESS_OUT)/$$s.time; exit 1; }; \
		grep -E 'Elapsed|Maximum resident' $(STRESS_OUT)/$$s.time; \
	done
	@side=$(STRESS_SIDE); w=$${side%x*}; h=$${side#*x}; \
	for t in 1 2 64; do \
		$(BUILD)/sewerrt scenes/thesis.json --width $$w --height $$h \
			--samples $(STRESS_SAMPLES) --filter tent --threads $$t \
			-o $(STRESS_OUT)/threads-$$t.pfm || exit 1; \
	done; \
	cmp $(STRESS_OUT)/threads-1.pfm $(STRESS_OUT)/threads-2.pfm && \
	cmp $(STRESS_OUT)/threads-1.pfm $(STRESS_OUT)/threads-64.pfm && \
	echo "threads 1, 2, 64: identical bytes ($$(wc -c <$(STRESS_OUT)/threads-1.pfm) bytes of PFM)"
