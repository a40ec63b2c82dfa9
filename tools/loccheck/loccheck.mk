# tools/loccheck/loccheck.mk - localisation against the simulator's ground truth (issue 8). The
# program links the simulator (build/host/libsim.a), so it gets its own rules instead of the
# generic tools/<name>/main.c one.
#
#   make loc-check   build/check/loc.md

LOCCHECK_BIN := $(BUILD)/host/bin/loccheck

$(BUILD)/host/obj/tools/loccheck/main.o: tools/loccheck/main.c | $(GEN_HDR)
	@mkdir -p $(@D)
	$(HOST_CC) $(SIM_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(LOCCHECK_BIN): $(BUILD)/host/obj/tools/loccheck/main.o $(SIM_LIB) $(HOST_FW_LIB) $(HOST_HAL_LIB)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_CFLAGS) $< $(SIM_LINK) -o $@

.PHONY: loc-check
loc-check: $(LOCCHECK_BIN)
	@mkdir -p $(BUILD)/check
	$(LOCCHECK_BIN) --table data/tables/default.cmvt --out $(BUILD)/check
