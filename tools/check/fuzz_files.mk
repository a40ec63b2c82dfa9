# fuzz_files.mk - libFuzzer over the file readers (tests/fuzz/fuzz_files.c): the colour-table
# loader, Tekkotsu TMAP and colour files, PGM examples, C4.5 CSV/ARFF.
#   make fuzz-files FUZZ_TIME=120      new inputs in build/fuzz/corpus-files
FUZZ_FILES := $(BUILD)/fuzz/fuzz_files
FUZZ_FILES_SRC := tests/fuzz/fuzz_files.c firmware/vision/seg.c tools/colortrain/ct.c \
                  tools/colortrain/pgm.c tools/c45/c45.c common/afile.c
FUZZ_FILES_CFLAGS := $(CSTD) -D_DEFAULT_SOURCE -Wall -Wextra -Werror -O1 -g $(INC) \
                     -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all

.PHONY: fuzz-files
$(FUZZ_FILES): $(FUZZ_FILES_SRC)
	@$(BOOTSTRAP) fuzz
	@mkdir -p $(@D)
	clang $(FUZZ_FILES_CFLAGS) $(FUZZ_FILES_SRC) -lm -o $@

fuzz-files: $(FUZZ_FILES)
	@mkdir -p $(BUILD)/fuzz/corpus-files
	$(FUZZ_FILES) -max_total_time=$(FUZZ_TIME) -print_final_stats=1 $(BUILD)/fuzz/corpus-files \
	    tests/fuzz/corpus/files

# fuzz_scenario (tests/fuzz/fuzz_scenario.c): the scenario reader and the first 40 ms of the
# game it describes, cameras rendering. Everything the simulator links, built with clang.
#   make fuzz-scenario FUZZ_TIME=300    new inputs in build/fuzz/corpus-scenario
FUZZ_SCEN := $(BUILD)/fuzz/fuzz_scenario
FUZZ_SCEN_C = tests/fuzz/fuzz_scenario.c $(filter-out host_sim/main.c host_sim/view.c,$(sort $(wildcard host_sim/*.c))) \
               $(sort $(wildcard host_sim/accel/*.c)) $(FW_SRC) $(HALHOST_SRC) common/afile.c $(SIM_DEFAULTS_C)
FUZZ_SCEN_FLAGS := -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -O1 -g
.PHONY: fuzz-scenario
$(FUZZ_SCEN): $(FUZZ_SCEN_C) $(SIM_CC_SRC) $(SIM_LCM_C) | $(GEN_HDR) $(SIM_LCM_H)
	@$(BOOTSTRAP) fuzz
	@mkdir -p $(@D)/scen
	clang++ -std=c++17 -O1 -g -fsanitize=address,undefined -fno-sanitize=vptr -Ihost_sim $(SIM_PKG_CFLAGS) -c $(SIM_CC_SRC) -o $(@D)/scen/phys.o
	clang $(CSTD) -D_DEFAULT_SOURCE -w $(FUZZ_SCEN_FLAGS) -I$(SIM_GEN) -c $(SIM_LCM_C)
	@mv *.o $(@D)/scen/ 2>/dev/null || true
	clang $(CSTD) -D_DEFAULT_SOURCE -Wall -Wextra -Werror $(FUZZ_SCEN_FLAGS) $(INC) -Ihost_sim \
	    -isystem $(SIM_GEN) $(SIM_PKG_CFLAGS) $(FUZZ_SCEN_C) $(@D)/scen/*.o $(SIM_PKG_LIBS) -lstdc++ -lm -o $@

fuzz-scenario: $(FUZZ_SCEN)
	@mkdir -p $(BUILD)/fuzz/corpus-scenario
	$(FUZZ_SCEN) -max_total_time=$(FUZZ_TIME) -print_final_stats=1 -max_len=4096 \
	    $(BUILD)/fuzz/corpus-scenario tests/fuzz/corpus/scenario

# fuzz_klib (tests/fuzz/fuzz_klib.c): the kick library reader and writer (motion/klib.h); the
# seed corpus tests/fuzz/corpus/klib is data/kicks/kicks.txt and a few cuts of it.
#   make fuzz-klib FUZZ_TIME=120        new inputs in build/fuzz/corpus-klib
FUZZ_KLIB := $(BUILD)/fuzz/fuzz_klib
FUZZ_KLIB_SRC := tests/fuzz/fuzz_klib.c firmware/motion/klib.c firmware/vision/seg.c firmware/fix/fix.c
FUZZ_KLIB_CFLAGS := $(CSTD) $(WARN) -O1 -g $(INC) -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
.PHONY: fuzz-klib
$(FUZZ_KLIB): $(FUZZ_KLIB_SRC)
	@$(BOOTSTRAP) fuzz
	@mkdir -p $(@D)
	clang $(FUZZ_KLIB_CFLAGS) $(FUZZ_KLIB_SRC) -o $@

fuzz-klib: $(FUZZ_KLIB)
	@mkdir -p $(BUILD)/fuzz/corpus-klib
	$(FUZZ_KLIB) -max_total_time=$(FUZZ_TIME) -print_final_stats=1 -max_len=4160 $(BUILD)/fuzz/corpus-klib \
	    tests/fuzz/corpus/klib
