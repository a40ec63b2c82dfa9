# tools/loccheck/loccheck.mk - localisation against the simulator's ground truth (issue 8). The
# program drives the simulator: host_sim.mk's sim_tool gives it its build rules.
#
#   make loc-check   build/check/loc.md

LOCCHECK_BIN := $(BUILD)/host/bin/loccheck
$(eval $(call sim_tool,loccheck))

.PHONY: loc-check
loc-check: $(LOCCHECK_BIN)
	@mkdir -p $(BUILD)/check
	$(LOCCHECK_BIN) --table data/tables/default.cmvt --out $(BUILD)/check
