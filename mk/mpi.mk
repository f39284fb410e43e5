# sewerrt-mpi (docs/distributed.md): the program spread over an MPI job's
# ranks, built with the MPI compiler wrapper when there is one (Open MPI's
# or MPICH's mpicc; `make MPICC=...` picks another). Without MPI, nothing
# here is built and everything else works. make test runs test-mpi when
# mpicc and mpirun are there (deps/ lists libopenmpi-dev and openmpi-bin,
# so the project's set-up puts them there).
MPICC   ?= mpicc
MPIRUN  ?= mpirun
HAVE_MPI := $(shell command -v $(MPICC) >/dev/null 2>&1 && command -v $(MPIRUN) >/dev/null 2>&1 && echo 1)

MPI_CLI_OBJ := $(filter-out $(BUILD)/obj/cli/main.o,$(CLI_OBJ))

$(BUILD)/mpi/cli/mpi.o: cli/mpi.c | deps
	@mkdir -p $(dir $@)
	$(MPICC) $(CPPFLAGS) $(CFLAGS_ALL) -c $< -o $@

# the headers mpi.c includes (spread.h, options.h, ...): rebuilt when they change
-include $(BUILD)/mpi/cli/mpi.d $(BUILD)/mpich/cli/mpi.d

$(BUILD)/sewerrt-mpi: $(BUILD)/mpi/cli/mpi.o $(MPI_CLI_OBJ) $(BUILD)/libsewerrt.a
	$(MPICC) $(OPT) $^ -o $@ $(LDLIBS_ALL) $(SDL_LIBS)

.PHONY: mpi test-mpi test-mpi-san
mpi: $(BUILD)/sewerrt-mpi

ifeq ($(HAVE_MPI),1)
test-mpi: $(BUILD)/sewerrt-mpi $(BUILD)/sewerrt
	SEWERRT_BIN=$(BUILD)/sewerrt SEWERRT_MPI=$(BUILD)/sewerrt-mpi MPIRUN=$(MPIRUN) \
		SEWERRT_BUILD=$(BUILD) sh tests/cli_mpi.sh
# The same under ASan+UBSan (make test-san's build): every rank's leaks,
# less what the MPI libraries keep to exit (tests/mpi/lsan-mpi.supp); the
# killed ranks and MPICH are left to the release run.
test-mpi-san:
	$(MAKE) BUILD=$(BUILD)/san SAN=1 $(BUILD)/san/sewerrt-mpi $(BUILD)/san/sewerrt
	LSAN_OPTIONS=suppressions=$(abspath tests/mpi/lsan-mpi.supp) \
	ASAN_OPTIONS=fast_unwind_on_malloc=0 UBSAN_OPTIONS=print_stacktrace=1 \
	SEWERRT_MPI_QUICK=1 SEWERRT_BIN=$(BUILD)/san/sewerrt SEWERRT_MPI=$(BUILD)/san/sewerrt-mpi \
		MPIRUN=$(MPIRUN) SEWERRT_BUILD=$(BUILD)/san sh tests/cli_mpi.sh
else
test-mpi test-mpi-san:
	@echo "$@: no $(MPICC) and $(MPIRUN) here: the MPI driver is not built or tested"
endif

# The same driver against MPICH, when its wrapper is there: the issue asks
# that the code build against both; the test runs it too. Only cli/mpi.c
# is compiled again, the rest is MPI-free.
MPICC_MPICH  ?= mpicc.mpich
MPIRUN_MPICH ?= mpirun.mpich
HAVE_MPICH := $(shell command -v $(MPICC_MPICH) >/dev/null 2>&1 && command -v $(MPIRUN_MPICH) >/dev/null 2>&1 && echo 1)

$(BUILD)/mpich/cli/mpi.o: cli/mpi.c | deps
	@mkdir -p $(dir $@)
	$(MPICC_MPICH) $(CPPFLAGS) $(CFLAGS_ALL) -c $< -o $@

$(BUILD)/mpich/sewerrt-mpi: $(BUILD)/mpich/cli/mpi.o $(MPI_CLI_OBJ) $(BUILD)/libsewerrt.a
	$(MPICC_MPICH) $(OPT) $^ -o $@ $(LDLIBS_ALL) $(SDL_LIBS)

ifeq ($(HAVE_MPI)$(HAVE_MPICH),11)
test-mpi: $(BUILD)/mpich/sewerrt-mpi
test-mpi: export SEWERRT_MPICH := $(BUILD)/mpich/sewerrt-mpi
test-mpi: export MPIRUN_MPICH := $(MPIRUN_MPICH)
endif

# make bench's MPI rows (bench/mpi.sh): the driver and the per-message
# costs harness, when MPI is there (bench/mpi.sh says "skipped" else).
$(BUILD)/bench/mpi_costs: bench/mpi_costs.c
	@mkdir -p $(dir $@)
	$(MPICC) $(WARN) $(OPT) $< -o $@

ifeq ($(HAVE_MPI),1)
bench: $(BUILD)/sewerrt-mpi $(BUILD)/bench/mpi_costs
endif

ifeq ($(HAVE_MPI),1)
all: $(BUILD)/sewerrt-mpi
install: $(BUILD)/sewerrt-mpi
endif
