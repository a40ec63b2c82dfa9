# comm.mk - the team message: C generated from team_msg.lcm by lcm-gen at build time, and the
# fuzz target `make fuzz-comm`.
#
# Why a filter (lcm_fw.sed) between lcm-gen and the compiler: lcm-gen's C output
#   - includes <lcm/lcm_coretypes.h>, which pulls in <stdio.h>/<stdlib.h>, float/double
#     helpers and malloc (string and variable-array decoders, lcm_malloc); unused static
#     inlines are not emitted, but the header is an OS header in a freestanding image;
#   - defines <type>_copy (malloc) and <type>_destroy (free), which leave malloc/free undefined
#     in libfirmware.a (the no-libc link check fails on the library even if --gc-sections
#     would drop them from the image);
#   - caches the fingerprint in two file-level statics (mutable state).
# So the generated code includes comm/comm_lcm_core.h instead (our integer-only, big-endian
# LCM primitives, written from the LCM type specification), and the filter drops _copy,
# _destroy and the cache. Encode, decode, encoded_size and the fingerprint stay as generated.
COMM_LCM := firmware/comm/team_msg.lcm
COMM_GEN_DIR := $(BUILD)/gen/comm
COMM_GEN_C := $(COMM_GEN_DIR)/cmpack_team_msg.c
COMM_GEN_H := $(COMM_GEN_DIR)/cmpack_team_msg.h

$(COMM_GEN_C) $(COMM_GEN_H) &: $(COMM_LCM) firmware/comm/lcm_fw.sed
	@rm -rf $(COMM_GEN_DIR)/raw
	@mkdir -p $(COMM_GEN_DIR)/raw
	lcm-gen -c --c-no-pubsub --c-cpath $(COMM_GEN_DIR)/raw --c-hpath $(COMM_GEN_DIR)/raw $(COMM_LCM)
	sed -f firmware/comm/lcm_fw.sed $(COMM_GEN_DIR)/raw/cmpack_team_msg.c > $(COMM_GEN_C).tmp
	sed -f firmware/comm/lcm_fw.sed $(COMM_GEN_DIR)/raw/cmpack_team_msg.h > $(COMM_GEN_H).tmp
	@! grep -n 'malloc\|free(\|float\|double\|lcm_coretypes' $(COMM_GEN_C).tmp $(COMM_GEN_H).tmp
	mv $(COMM_GEN_C).tmp $(COMM_GEN_C)
	mv $(COMM_GEN_H).tmp $(COMM_GEN_H)

FW_GEN_SRC += $(COMM_GEN_C)
GEN_HDR += $(COMM_GEN_H)

# ---- fuzz target: libFuzzer (clang) over the decoder and the world-model merge.
#   make fuzz-comm                 FUZZ_TIME seconds (default 600) from the kept corpus
# New inputs go to build/fuzz/corpus-comm; the kept corpus tests/fuzz/corpus/comm/ stays small
# (refresh it with: make fuzz-comm-merge).
FUZZ_TIME ?= 600
FUZZ_COMM := $(BUILD)/fuzz/fuzz_comm
FUZZ_COMM_SRC := tests/fuzz/fuzz_comm.c $(sort $(wildcard firmware/comm/*.c firmware/world/*.c firmware/fix/*.c)) $(COMM_GEN_C)
FUZZ_CFLAGS := $(CSTD) $(WARN) -O1 -g $(INC) -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all

.PHONY: fuzz-comm fuzz-comm-merge
$(FUZZ_COMM): $(FUZZ_COMM_SRC) $(wildcard firmware/comm/*.h firmware/world/*.h firmware/fix/*.h) $(COMM_GEN_H)
	@$(BOOTSTRAP) fuzz
	@mkdir -p $(@D)
	clang $(FUZZ_CFLAGS) $(FUZZ_COMM_SRC) -o $@

fuzz-comm: $(FUZZ_COMM)
	@$(BOOTSTRAP) fuzz
	@mkdir -p $(BUILD)/fuzz/corpus-comm
	$(FUZZ_COMM) -max_total_time=$(FUZZ_TIME) -print_final_stats=1 $(BUILD)/fuzz/corpus-comm tests/fuzz/corpus/comm

fuzz-comm-merge: $(FUZZ_COMM)
	$(FUZZ_COMM) -merge=1 tests/fuzz/corpus/comm $(BUILD)/fuzz/corpus-comm
