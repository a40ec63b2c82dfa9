# tools/camcalib/camcalib.mk - the camera calibration tool (issue 28): calibration frames of a
# robot in the simulator (tools/camcalib/main.c), the least-squares fit of its mounting and head
# joint offsets (tools/camcalib/camcalib.py, scipy), one calibration file per robot.
#
#   make camcalib   build/camcalib/robot_{0..7}.txt (CAMCALIB_SCENARIO's robots, its seed) and
#                   build/camcalib/camcalib.md (hidden against estimated, residuals)
#   CAMCALIB_SCENARIO  the scenario whose hidden camera errors are calibrated (default
#                   host_sim/scenarios/realcam.yaml); CAMCALIB_SEED its seed (default: its own)

CAMCALIB_BIN := $(BUILD)/host/bin/camcalib
CAMCALIB_SCENARIO ?= host_sim/scenarios/realcam.yaml
CAMCALIB_SEED ?=
CAMCALIB_ROBOTS ?= 0 1 2 3 4 5 6 7
$(eval $(call sim_tool,camcalib))

.PHONY: camcalib
camcalib: $(CAMCALIB_BIN)
	@$(BOOTSTRAP) host sim analysis
	@mkdir -p $(BUILD)/camcalib
	@printf '%s\n' $(CAMCALIB_ROBOTS) | parallel --halt now,fail=1 -j $(JOBS) \
		'$(CAMCALIB_BIN) frames --scenario $(CAMCALIB_SCENARIO) $(if $(CAMCALIB_SEED),--seed $(CAMCALIB_SEED)) --robot {} --out $(BUILD)/camcalib/frames_{}.txt && \
		 $(CAMCALIB_BIN) truth --scenario $(CAMCALIB_SCENARIO) $(if $(CAMCALIB_SEED),--seed $(CAMCALIB_SEED)) --robot {} > $(BUILD)/camcalib/truth_{}.txt && \
		 /usr/bin/python3 tools/camcalib/camcalib.py fit --features $(BUILD)/camcalib/frames_{}.txt --out $(BUILD)/camcalib/robot_{}.txt > $(BUILD)/camcalib/fit_{}.txt'
	/usr/bin/python3 tools/camcalib/camcalib.py table --dir $(BUILD)/camcalib --robots $(CAMCALIB_ROBOTS) > $(BUILD)/camcalib/camcalib.md
	@cat $(BUILD)/camcalib/camcalib.md
