# tools/cycles/cycles.mk - cycle counter and benchmarks, included by the top-level Makefile.
#
#   make cycles        build the plugin and every tests/bench/bench_<name>.c, run them, print the
#                      table, write $(BUILD)/cycles/cycles.json and cycles.csv
#   make test-cycles   the counter's self-test (hand-counted MIPS assembly), part of `make test`
#   make cycles-budget make cycles, then every figure against the budget table
#                      (tests/bench/budget.tsv; tools/cycles/budget.py), part of `make test`
#   make test-cycles-budget  the budget check's self-test (planted over-budget figures)
#   make cycles-build  build only (plugin + bench programs)
#
# Uses from the including Makefile: BUILD, ERS7_CC, ERS7_CFLAGS and the rule for
# $(BUILD)/ers7/libfirmware.a, and GEN_HDR (generated headers, order-only) if any.
# The ?= defaults only apply when the includer has not set them.
# Knobs: CYCLES_ARGS (e.g. CYCLES_ARGS='--cases seg --iters 20'), CYCLES_QEMU, CYCLES_HOSTCC.
# All names defined here start with CYCLES_ so they cannot clash with the includer's.

BUILD         ?= build
ERS7_CC       ?= mipsel-linux-gnu-gcc
ERS7_CFLAGS   ?= -std=c11 -O2 -march=mips4 -mtune=r7000 -mabi=32 -G0 -fno-pic -mno-abicalls \
                 -ffreestanding -Ifirmware -Ihal/include -Itests -Wall -Wextra -Wpedantic -Wshadow \
                 -Wconversion -Werror
CYCLES_HOSTCC ?= gcc
CYCLES_QEMU   ?= qemu-mipsel
CYCLES_PYTHON ?= python3
CYCLES_ARGS   ?=

CYCLES_DIR    := $(BUILD)/cycles
CYCLES_PLUGIN := $(CYCLES_DIR)/cycle_plugin.so
CYCLES_BDIR   := $(BUILD)/bench

# Bench programs: every tests/bench/bench_<name>.c except the driver and the shared helpers
# (CYCLES_BENCH_HELPERS: linked into benches through BENCH_EXTRA_SRC_<name>, below).
CYCLES_BENCH_HELPERS := tests/bench/bench_main.c tests/bench/bench_scene.c
CYCLES_BENCH_SRCS  := $(filter-out $(CYCLES_BENCH_HELPERS),$(wildcard tests/bench/bench_*.c))
CYCLES_BENCH_NAMES := $(patsubst tests/bench/bench_%.c,%,$(CYCLES_BENCH_SRCS))
CYCLES_BENCH_BINS  := $(CYCLES_BENCH_NAMES:%=$(CYCLES_BDIR)/bench_%)
CYCLES_BENCH_OBJS  := $(CYCLES_BENCH_NAMES:%=$(CYCLES_BDIR)/bench_%.o)

# Extra sources per bench: BENCH_EXTRA_SRC_<name> lists hosted setup code linked into
# bench_<name> (compiled with the ERS7 flags minus -ffreestanding, plus -I. and libm: doubles are
# allowed there, it must never run inside a measured loop). BENCH_EXTRA_DEP_<name>: files the
# extra objects read at build time. Define them here (the rules are made at this point).
BENCH_EXTRA_SRC_vision := tests/bench/bench_scene.c host_sim/render.c host_sim/camchain.c
BENCH_EXTRA_SRC_radial := $(BENCH_EXTRA_SRC_vision)
BENCH_EXTRA_DEP_radial := data/tables/default.cmvt
BENCH_EXTRA_DEP_vision := data/tables/default.cmvt
BENCH_EXTRA_SRC_robot  := $(BENCH_EXTRA_SRC_vision)
BENCH_EXTRA_DEP_robot  := data/tables/default.cmvt
CYCLES_EXTRA_SRCS  := $(sort $(foreach n,$(CYCLES_BENCH_NAMES),$(BENCH_EXTRA_SRC_$(n))))
CYCLES_EXTRA_OBJ    = $(patsubst %.c,$(CYCLES_BDIR)/extra/%.o,$(1))
CYCLES_EXTRA_OBJS  := $(call CYCLES_EXTRA_OBJ,$(CYCLES_EXTRA_SRCS))
CYCLES_EXTRA_CFLAGS = $(filter-out -ffreestanding,$(ERS7_CFLAGS)) -I. -MMD -MP

# Bench cases: exactly the firmware's flags. The driver (printf, strcmp) is hosted.
CYCLES_BENCH_CFLAGS = $(ERS7_CFLAGS) -MMD -MP
CYCLES_MAIN_CFLAGS  = $(filter-out -ffreestanding,$(ERS7_CFLAGS)) -MMD -MP
CYCLES_LDFLAGS      = $(filter -march=% -mtune=% -mabi=% -G%,$(ERS7_CFLAGS)) \
                      -static -no-pie -Wl,--no-warn-mismatch

$(CYCLES_PLUGIN): tools/cycles/cycle_plugin.c tools/cycles/qemu_plugin_api.h
	@mkdir -p $(@D)
	$(CYCLES_HOSTCC) -std=gnu11 -O2 -Wall -Wextra -Werror -fPIC -shared -fvisibility=hidden \
	    -o $@ tools/cycles/cycle_plugin.c

$(CYCLES_BDIR)/bench_main.o: tests/bench/bench_main.c tests/bench/bench.h | $(GEN_HDR)
	@mkdir -p $(@D)
	$(ERS7_CC) $(CYCLES_MAIN_CFLAGS) -c -o $@ $<

$(CYCLES_BENCH_OBJS): $(CYCLES_BDIR)/bench_%.o: tests/bench/bench_%.c tests/bench/bench.h | $(GEN_HDR)
	@mkdir -p $(@D)
	$(ERS7_CC) $(CYCLES_BENCH_CFLAGS) -c -o $@ $<

$(CYCLES_EXTRA_OBJS): $(CYCLES_BDIR)/extra/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(ERS7_CC) $(CYCLES_EXTRA_CFLAGS) -c -o $@ $<

# Per bench: its extra objects (and their build-time inputs) and -lm when it has any.
define CYCLES_BENCH_RULE
$(CYCLES_BDIR)/bench_$(1): $(CYCLES_BDIR)/bench_$(1).o $(CYCLES_BDIR)/bench_main.o \
                           $(call CYCLES_EXTRA_OBJ,$(BENCH_EXTRA_SRC_$(1))) $(BUILD)/ers7/libfirmware.a
	$(ERS7_CC) $(CYCLES_LDFLAGS) -o $$@ $(CYCLES_BDIR)/bench_$(1).o $(CYCLES_BDIR)/bench_main.o \
	    $(call CYCLES_EXTRA_OBJ,$(BENCH_EXTRA_SRC_$(1))) $(BUILD)/ers7/libfirmware.a \
	    $(if $(BENCH_EXTRA_SRC_$(1)),-lm)
$(if $(BENCH_EXTRA_SRC_$(1)),$(call CYCLES_EXTRA_OBJ,$(BENCH_EXTRA_SRC_$(1))): $(BENCH_EXTRA_DEP_$(1)))
endef
$(foreach n,$(CYCLES_BENCH_NAMES),$(eval $(call CYCLES_BENCH_RULE,$(n))))

-include $(CYCLES_BENCH_OBJS:.o=.d) $(CYCLES_BDIR)/bench_main.d $(CYCLES_EXTRA_OBJS:.o=.d)

.PHONY: cycles cycles-build test-cycles
cycles-build: $(CYCLES_PLUGIN) $(CYCLES_BENCH_BINS)

cycles: cycles-build
	$(CYCLES_PYTHON) tools/cycles/cycles.py --plugin $(CYCLES_PLUGIN) --qemu $(CYCLES_QEMU) \
	    --out $(CYCLES_DIR) $(CYCLES_ARGS) $(CYCLES_BENCH_BINS)

test-cycles: $(CYCLES_PLUGIN) tests/cycles/selftest.py tests/cycles/count_loop.S \
             tests/cycles/stride.S
	$(CYCLES_PYTHON) tests/cycles/selftest.py --plugin $(CYCLES_PLUGIN) --qemu $(CYCLES_QEMU) \
	    --cc $(ERS7_CC) --work $(CYCLES_DIR)/selftest

# Per-function instruction profile of one case: make cycles-profile CASE=lm_obst_4k [BENCH=lm]
# [ANNOTATE=function] [CALLERS=function] [MISSES=1] [DIVIDES=1]. Without BENCH, the bench program that lists CASE.
.PHONY: cycles-profile
cycles-profile: cycles-build
	@test -n "$(CASE)" || { echo "usage: make cycles-profile CASE=<case> [BENCH=<bench>] [ANNOTATE=<function>]"; exit 2; }
	$(CYCLES_PYTHON) tools/cycles/profile.py --plugin $(CYCLES_PLUGIN) --qemu $(CYCLES_QEMU) \
	    $(if $(ANNOTATE),--annotate $(ANNOTATE)) $(if $(CALLERS),--callers $(CALLERS)) $(if $(MISSES),--misses) $(if $(DIVIDES),--divides) \
	    $(CASE) $(if $(BENCH),$(CYCLES_BDIR)/bench_$(BENCH),$(CYCLES_BENCH_BINS))

# The budget table: make cycles' figures held to tests/bench/budget.tsv (deterministic counts,
# so a module over its budget fails, naming the case, the figure and the budget).
CYCLES_BUDGET := tests/bench/budget.tsv
.PHONY: cycles-budget test-cycles-budget
cycles-budget: cycles
	$(CYCLES_PYTHON) tools/cycles/budget.py --table $(CYCLES_BUDGET) --json $(CYCLES_DIR)/cycles.json

test-cycles-budget: tools/cycles/budget.py tests/cycles/budget_selftest.py $(CYCLES_BUDGET)
	$(CYCLES_PYTHON) tests/cycles/budget_selftest.py --table $(CYCLES_BUDGET) --work $(CYCLES_DIR)/budget_selftest
