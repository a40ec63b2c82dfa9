# tools/camcalib/camcalib.mk - the camera calibration tool (issue 28): calibration frames of a
# robot in the simulator (tools/camcalib/main.c), the least-squares fit of its mounting and head
# joint offsets (tools/camcalib/camcalib.py, scipy), one calibration file per robot.
#
#   make camcalib   build/camcalib/seed_S/robot_{0..7}.txt (CAMCALIB_SCENARIO's robots in a game
#                   of seed S: a simulated robot's errors are drawn from the seed) and
#                   build/camcalib/seed_S/camcalib.md (hidden against estimated, residuals)
#   CAMCALIB_SCENARIO  the scenario whose hidden camera errors are calibrated (default
#                   host_sim/scenarios/realcam.yaml); CAMCALIB_SEED the seed (default: the
#                   scenario's); CAMCALIB_ROBOTS (default 0-7)
# host_sim/scenarios/realcam_calib.yaml plays with these files (camera.calib_file).

CAMCALIB_BIN := $(BUILD)/host/bin/camcalib
CAMCALIB_SCENARIO ?= host_sim/scenarios/realcam.yaml
CAMCALIB_SEED ?=
CAMCALIB_ROBOTS ?= 0 1 2 3 4 5 6 7
$(eval $(call sim_tool,camcalib))

CAMCALIB_ARGS = --scenario $(CAMCALIB_SCENARIO) $(if $(CAMCALIB_SEED),--seed $(CAMCALIB_SEED))

.PHONY: camcalib
camcalib: $(CAMCALIB_BIN)
	@$(BOOTSTRAP) host sim analysis
	@seed=$$($(CAMCALIB_BIN) seed $(CAMCALIB_ARGS)) && dir=$(BUILD)/camcalib/seed_$$seed && mkdir -p $$dir && \
	printf '%s\n' $(CAMCALIB_ROBOTS) | parallel --halt now,fail=1 -j $(JOBS) \
		"$(CAMCALIB_BIN) frames $(CAMCALIB_ARGS) --robot {} --out $$dir/frames_{}.txt && \
		 $(CAMCALIB_BIN) truth $(CAMCALIB_ARGS) --robot {} > $$dir/truth_{}.txt && \
		 /usr/bin/python3 tools/camcalib/camcalib.py fit --features $$dir/frames_{}.txt --out $$dir/robot_{}.txt > $$dir/fit_{}.txt" && \
	/usr/bin/python3 tools/camcalib/camcalib.py table --dir $$dir --robots $(CAMCALIB_ROBOTS) > $$dir/camcalib.md && \
	cat $$dir/camcalib.md
