# tools/visioncheck/visioncheck.mk - the vision check against the simulator's ground truth
# (issues 3 and 5). The program drives the simulator: host_sim.mk's sim_tool builds it.
#
#   make vision-check   build/check/vision.md (tables) and build/check/radial_fig1.png (Fig. 1)

VISIONCHECK_BIN := $(BUILD)/host/bin/visioncheck
$(eval $(call sim_tool,visioncheck))

.PHONY: vision-check
vision-check: $(VISIONCHECK_BIN)
	@mkdir -p $(BUILD)/check
	$(VISIONCHECK_BIN) --table data/tables/default.cmvt --out $(BUILD)/check
