# fuzz_files.mk - libFuzzer over the file readers (tests/fuzz/fuzz_files.c): the colour-table
# loader, Tekkotsu TMAP and colour files, PGM examples, C4.5 CSV/ARFF.
#   make fuzz-files FUZZ_TIME=120      new inputs in build/fuzz/corpus-files
FUZZ_FILES := $(BUILD)/fuzz/fuzz_files
FUZZ_FILES_SRC := tests/fuzz/fuzz_files.c firmware/vision/seg.c tools/colortrain/ct.c \
                  tools/colortrain/pgm.c tools/c45/c45.c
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
