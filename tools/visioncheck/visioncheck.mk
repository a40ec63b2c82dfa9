# tools/visioncheck/visioncheck.mk - the vision check against the simulator's ground truth
# (issues 3 and 5). The program links the simulator (render, camchain: build/host/libsim.a) and
# cairo, so it gets its own rules instead of the generic tools/<name>/main.c one.
#
#   make vision-check   build/check/vision.md (tables) and build/check/radial_fig1.png (Fig. 1)

VISIONCHECK_BIN := $(BUILD)/host/bin/visioncheck

$(BUILD)/host/obj/tools/visioncheck/main.o: tools/visioncheck/main.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(HOST_CC) $(SIM_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(VISIONCHECK_BIN): $(BUILD)/host/obj/tools/visioncheck/main.o $(SIM_LIB) $(HOST_FW_LIB) $(HOST_HAL_LIB)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_CFLAGS) $< $(SIM_LINK) -o $@

.PHONY: vision-check
vision-check: $(VISIONCHECK_BIN)
	@mkdir -p $(BUILD)/check
	$(VISIONCHECK_BIN) --table data/tables/default.cmvt --out $(BUILD)/check
