# cmpack04 - one source tree, two builds (see README.md and ../shared/DESIGN.md).
#
#   make            host build: firmware as a static library, host HAL, reference models, tools
#   make test       everything a change must pass (installs missing Debian packages first)
#   make sim        the default 4-against-4 game, headless, results under build/sim/
#   make cross      the ERS-7 image build/ers7/cmpack04.elf with its link-time checks
#   make cycles     MIPS instruction counts and cache misses of tests/bench/ under qemu
#
# Files are discovered, not listed: a new firmware module is a new folder under firmware/, a new
# unit test is tests/unit/test_<name>.c, a new benchmark is tests/bench/bench_<name>.c.

.DEFAULT_GOAL := all
SHELL := /bin/bash
BUILD := build
JOBS ?= 2

BOOTSTRAP := tools/bootstrap/bootstrap.sh

# ---------------------------------------------------------------------------------------------
# Flags. -Wconversion stays on everywhere: fixed-point code lives and dies by its conversions.
CSTD := -std=c11
WARN := -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wstrict-prototypes -Wmissing-prototypes \
        -Wdouble-promotion -Wundef -Werror
# Include paths. The firmware sees itself, its generated code and hal/include/, which holds
# hal.h alone: no tests/, no hal/host/, no common/, so hal.h is all it knows of a platform
# (tests/check/boundaries.sh proves it for every variant). Everything else (the HAL bindings,
# host_sim, tools, tests) also sees hal/ ("host/hal_host.h"), common/ and tests/.
FW_INC := -Ifirmware -Ihal/include -I$(BUILD)/gen
INC := $(FW_INC) -Ihal -Icommon -Itests
# A variant's flags for firmware objects: the same, with the firmware's include path.
fw_flags = $(filter-out $(INC),$(1)) $(FW_INC)
DEPFLAGS = -MMD -MP

# Host. The firmware is also compiled with -mgeneral-regs-only, so any float that slips into
# firmware/ is a compile error on the host too, not only in the MIPS disassembly check. It is
# built at -O3 on the host: it is integer code, so the results are the same as at -O2, and the
# simulator runs eight robots' firmware (issue 26: 4 % fewer instructions in the game).
HOST_CC := gcc
HOST_CXX := g++
HOST_CFLAGS := $(CSTD) $(WARN) -O2 -g -D_DEFAULT_SOURCE $(INC)
HOST_FW_CFLAGS := $(call fw_flags,$(HOST_CFLAGS)) -O3 -mgeneral-regs-only
# make coverage builds the host variant in its own folder with COVERAGE=1: every host object
# and program with gcc --coverage, the firmware at -O0 so that lines and branches are the
# source's (tools/check/coverage.sh). The counters are updated atomically: the simulator runs
# the robots' firmware calls on its pool's threads (--threads), and plain counter updates from
# two threads lose counts and leave negative ones, which gcov then prints and gcovr refuses.
ifeq ($(COVERAGE),1)
HOST_CFLAGS += --coverage -fprofile-update=atomic
HOST_FW_CFLAGS += --coverage -fprofile-update=atomic -O0
endif
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
SAN_CFLAGS := $(CSTD) $(WARN) -O1 -g -D_DEFAULT_SOURCE $(INC) $(SAN_FLAGS)
SAN_FW_CFLAGS := $(call fw_flags,$(SAN_CFLAGS))

# ERS-7: 64-bit MIPS R7000, run with the o32 ABI. The robot image is freestanding, non-PIC.
ERS7_CC := mipsel-linux-gnu-gcc
ERS7_ARCH := -march=mips4 -mtune=r7000 -mabi=32
ERS7_CFLAGS := $(CSTD) $(WARN) -O2 $(ERS7_ARCH) -G0 -fno-pic -mno-abicalls -ffreestanding \
               -fno-builtin-printf $(INC)
ERS7_FW_CFLAGS := $(call fw_flags,$(ERS7_CFLAGS))
ERS7_LDFLAGS := -nostdlib -static -no-pie -Wl,--gc-sections -Wl,-e,_start

# MIPS unit tests: the same sources, hosted (glibc + cmocka unpacked into a sysroot), under qemu.
MIPS_SYSROOT := $(BUILD)/sysroot-mipsel
MIPS_CFLAGS := $(CSTD) $(WARN) -O2 -g -D_DEFAULT_SOURCE $(ERS7_ARCH) $(INC) -I$(MIPS_SYSROOT)/usr/include
MIPS_FW_CFLAGS := $(call fw_flags,$(filter-out -I$(MIPS_SYSROOT)/usr/include,$(MIPS_CFLAGS)))
MIPS_LDFLAGS := -L$(MIPS_SYSROOT)/usr/lib/mipsel-linux-gnu -Wl,--no-warn-mismatch
QEMU_MIPS := qemu-mipsel -L /usr/mipsel-linux-gnu -E LD_LIBRARY_PATH=$(abspath $(MIPS_SYSROOT))/usr/lib/mipsel-linux-gnu

# ---------------------------------------------------------------------------------------------
# Sources.
FW_SRC := $(sort $(shell find firmware -name '*.c'))
HALHOST_SRC := $(sort $(wildcard hal/host/*.c))
HALTGT_SRC := $(sort $(wildcard hal/target/*.c))
HALTGT_ASM := $(sort $(wildcard hal/target/*.S))
REF_SRC := $(sort $(wildcard tests/ref/*.c))
# Portable tool code (everything in tools/<name>/ but main.c) goes into libtools, which the unit
# tests link on every platform; tools/<name>/main.c is the program. cycles/ and bootstrap/ are
# host-only machinery with their own rules.
TOOL_DIRS := $(filter-out tools/cycles tools/bootstrap tools/check, $(patsubst %/,%,$(sort $(dir $(wildcard tools/*/*.c)))))
TOOLS_LIB_SRC := $(filter-out %/main.c, $(foreach d,$(TOOL_DIRS),$(wildcard $(d)/*.c)))
TOOL_PROGS := $(foreach d,$(TOOL_DIRS),$(if $(wildcard $(d)/main.c),$(BUILD)/host/bin/$(notdir $(d))))
# Host-side code that tools/ and host_sim/ share (common/: whole-or-nothing files, the
# command-line pieces, the GA) goes into libcommon, portable like libtools and linked by the
# unit tests on every platform.
COMMON_SRC := $(sort $(wildcard common/*.c))
UNIT_SRC := $(sort $(wildcard tests/unit/test_*.c))

UNIT_NAMES := $(patsubst tests/unit/%.c,%,$(UNIT_SRC))

# Object lists per variant: $(call objs,variant,sources)
objs = $(patsubst %.c,$(BUILD)/$(1)/obj/%.o,$(2))

HOST_FW_LIB := $(BUILD)/host/libfirmware.a
HOST_HAL_LIB := $(BUILD)/host/libhal_host.a
HOST_REF_LIB := $(BUILD)/host/libref.a
HOST_TOOLS_LIB := $(BUILD)/host/libtools.a
HOST_COMMON_LIB := $(BUILD)/host/libcommon.a
SAN_FW_LIB := $(BUILD)/san/libfirmware.a
MIPS_FW_LIB := $(BUILD)/mips/libfirmware.a
ERS7_FW_LIB := $(BUILD)/ers7/libfirmware.a

HOST_UNIT := $(addprefix $(BUILD)/host/tests/,$(UNIT_NAMES))
SAN_UNIT := $(addprefix $(BUILD)/san/tests/,$(UNIT_NAMES))
MIPS_UNIT := $(addprefix $(BUILD)/mips/tests/,$(UNIT_NAMES))

# Libraries a unit test links, in order.
unit_libs = $(BUILD)/$(1)/libtools.a $(BUILD)/$(1)/libcommon.a $(BUILD)/$(1)/libref.a $(BUILD)/$(1)/libfirmware.a $(BUILD)/$(1)/libhal_host.a

# Module makefiles (the simulator, the cycle counter, generated code such as lcm-gen output).
# They may use every variable above. A fragment may append generated firmware sources to
# FW_GEN_SRC and their headers to GEN_HDR; every object waits for GEN_HDR (order-only), and
# FW_GEN_SRC joins the firmware library of every variant.
FW_GEN_SRC :=
GEN_HDR :=
-include $(sort $(wildcard firmware/*/*.mk host_sim/*.mk host_sim/*/*.mk tools/*/*.mk))
FW_SRC += $(FW_GEN_SRC)

# ---------------------------------------------------------------------------------------------
.PHONY: all host cross test sim cycles clean bootstrap-host bootstrap-cross bootstrap-sim \
        bootstrap-test unit-host unit-san unit-mips test-build help

all: | bootstrap-sim
all: host

help:
	@sed -n '3,10p' Makefile

# NAME=value of a variable, for checks that compile the way the build does
# (tests/check/boundaries.sh): make -s print-HOST_FW_CFLAGS
print-%:
	@echo '$*=$($*)'

bootstrap-host:
	@$(BOOTSTRAP) host
bootstrap-cross:
	@$(BOOTSTRAP) host cross
bootstrap-sim:
	@$(BOOTSTRAP) host sim
# make test's packages in one apt run: the builds, the simulator, and the --view window and
# lcm-spy checks (a virtual X server, Java with Debian's lcm.jar), ffmpeg for the replay's video,
# numpy and scipy for the camera calibration's check (tests/sim/camcalib.sh).
bootstrap-test:
	@$(BOOTSTRAP) host cross sim view spy video quality analysis
bootstrap-quality:
	@$(BOOTSTRAP) host sim quality

# ---- code quality: static analysis, coverage, one format (README: Code quality) ------------
.PHONY: scan-build cppcheck analyze coverage format format-check bootstrap-quality
scan-build: | bootstrap-quality
	@tools/check/scan_build.sh
cppcheck: | bootstrap-quality
	@tools/check/cppcheck.sh
analyze: scan-build cppcheck
coverage: | bootstrap-quality
	@tools/check/coverage.sh
format: | bootstrap-quality
	@tools/check/format_check.sh --fix
format-check: | bootstrap-quality
	@tools/check/format_check.sh

host: $(HOST_FW_LIB) $(HOST_HAL_LIB) $(HOST_REF_LIB) $(HOST_TOOLS_LIB) $(HOST_COMMON_LIB) $(TOOL_PROGS)

# Firmware objects (FW_SRC, generated ones too) have a static pattern rule in each variant, with
# that variant's *_FW_CFLAGS; every other object the variant's pattern rule.
# ---- host variant --------------------------------------------------------------------------
$(call objs,host,$(FW_SRC)): $(BUILD)/host/obj/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_FW_CFLAGS) $(DEPFLAGS) -c $< -o $@
$(BUILD)/host/obj/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_CFLAGS) $(DEPFLAGS) -c $< -o $@

# ---- sanitizer variant ---------------------------------------------------------------------
$(call objs,san,$(FW_SRC)): $(BUILD)/san/obj/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(HOST_CC) $(SAN_FW_CFLAGS) $(DEPFLAGS) -c $< -o $@
$(BUILD)/san/obj/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(HOST_CC) $(SAN_CFLAGS) $(DEPFLAGS) -c $< -o $@

# ---- mips (hosted, for unit tests under qemu) ------------------------------------------------
$(call objs,mips,$(FW_SRC)): $(BUILD)/mips/obj/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(ERS7_CC) $(MIPS_FW_CFLAGS) $(DEPFLAGS) -c $< -o $@
$(BUILD)/mips/obj/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(ERS7_CC) $(MIPS_CFLAGS) $(DEPFLAGS) -c $< -o $@

# ---- ERS-7 image objects: -fstack-usage and the call graph feed the stack report -----------
ERS7_OBJ_FLAGS = $(DEPFLAGS) -fstack-usage -fcallgraph-info=su -ffunction-sections -fdata-sections $(ERS7_EXTRA)
$(call objs,ers7,$(FW_SRC)): $(BUILD)/ers7/obj/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(ERS7_CC) $(ERS7_FW_CFLAGS) $(ERS7_OBJ_FLAGS) -c $< -o $@
$(BUILD)/ers7/obj/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(ERS7_CC) $(ERS7_CFLAGS) $(ERS7_OBJ_FLAGS) -c $< -o $@
$(BUILD)/ers7/obj/hal/target/hal_mem.o: ERS7_EXTRA := -fno-tree-loop-distribute-patterns -fno-strict-aliasing
$(BUILD)/ers7/obj/%.o: %.S
	@mkdir -p $(@D)
	$(ERS7_CC) $(ERS7_ARCH) -G0 -fno-pic -mno-abicalls -c $< -o $@

# ---- libraries -------------------------------------------------------------------------------
define libs_for
$(BUILD)/$(1)/libfirmware.a: $(call objs,$(1),$(FW_SRC))
$(BUILD)/$(1)/libhal_host.a: $(call objs,$(1),$(HALHOST_SRC))
$(BUILD)/$(1)/libref.a: $(call objs,$(1),$(REF_SRC))
$(BUILD)/$(1)/libtools.a: $(call objs,$(1),$(TOOLS_LIB_SRC))
$(BUILD)/$(1)/libcommon.a: $(call objs,$(1),$(COMMON_SRC))
endef
$(foreach v,host san mips ers7,$(eval $(call libs_for,$(v))))

%.a:
	@mkdir -p $(@D)
	@rm -f $@
	$(if $(filter ers7/% mips/%,$(patsubst $(BUILD)/%,%,$@)),mipsel-linux-gnu-ar,ar) rcs $@ $^

# ---- unit test programs ----------------------------------------------------------------------
$(BUILD)/host/tests/%: $(BUILD)/host/obj/tests/unit/%.o $(call unit_libs,host)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_CFLAGS) $^ -lcmocka -lm -o $@
$(BUILD)/san/tests/%: $(BUILD)/san/obj/tests/unit/%.o $(call unit_libs,san)
	@mkdir -p $(@D)
	$(HOST_CC) $(SAN_CFLAGS) $^ -lcmocka -lm -o $@
$(BUILD)/mips/tests/%: $(BUILD)/mips/obj/tests/unit/%.o $(call unit_libs,mips)
	@mkdir -p $(@D)
	$(ERS7_CC) $(MIPS_CFLAGS) $^ $(MIPS_LDFLAGS) -lcmocka -lm -o $@

# ---- tool programs ---------------------------------------------------------------------------
$(BUILD)/host/bin/%: $(BUILD)/host/obj/tools/%/main.o $(HOST_TOOLS_LIB) $(HOST_COMMON_LIB) $(HOST_FW_LIB) $(HOST_REF_LIB)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_CFLAGS) $^ -lm -o $@

# ---- the robot image ---------------------------------------------------------------------------
ERS7_ELF := $(BUILD)/ers7/cmpack04.elf
ERS7_START := $(call objs,ers7,$(HALTGT_SRC)) $(patsubst %.S,$(BUILD)/ers7/obj/%.o,$(HALTGT_ASM))

$(ERS7_ELF): $(ERS7_START) $(ERS7_FW_LIB)
	$(ERS7_CC) $(ERS7_ARCH) $(ERS7_LDFLAGS) -Wl,-Map,$(BUILD)/ers7/cmpack04.map $(ERS7_START) \
	    $(ERS7_FW_LIB) -o $@

cross: | bootstrap-cross
	@$(MAKE) --no-print-directory $(ERS7_ELF)
	@python3 tools/check/check_image.py --elf $(ERS7_ELF) --lib $(ERS7_FW_LIB) \
	    --objdir $(BUILD)/ers7/obj --report $(BUILD)/ers7/report.txt

# ---- tests -----------------------------------------------------------------------------------
unit-host: $(HOST_UNIT)
unit-san: $(SAN_UNIT)
unit-mips: $(MIPS_UNIT)

# `all` too: the hardening checks (tests/check/*.sh, step 4c) run the simulator and the tools
# before the scenario tests would build them, so they must be current, not left from an older build.
test-build: unit-host unit-san unit-mips host all

test: | bootstrap-test
	@JOBS=$(JOBS) QEMU_MIPS="$(QEMU_MIPS)" BUILD=$(BUILD) tests/run_tests.sh

clean:
	rm -rf $(BUILD)/host $(BUILD)/san $(BUILD)/mips $(BUILD)/ers7 $(BUILD)/cycles $(BUILD)/bench $(BUILD)/sim $(BUILD)/gen

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

# The cycle counter needs the cross toolchain and qemu like `make cross` does.
cycles test-cycles: | bootstrap-cross
