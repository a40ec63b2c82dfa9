# tools/cmpack-replay/replay.mk - build/host/bin/cmpack-replay: the field sheets and the video of
# a game from its LCM log alone (host_sim.mk's sim_tool gives it its build rules).
$(eval $(call sim_tool,cmpack-replay))
all: $(BUILD)/host/bin/cmpack-replay
test-sim: $(BUILD)/host/bin/cmpack-replay

# make match: a full match (two halves, host_sim/scenarios/match.yaml: the referee on) between
# two teams both running the firmware, on one thread (the speed is per core), with the progress
# line; the summary (score, goal times, penalties, per-robot statistics) on stdout and in
# build/match/summary.txt, the LCM log build/match/match.lcmlog, the camera sheets of the
# scenario's cadence, then from the log alone the field sheets (one a minute) and the video
# build/match/match.mp4 (cmpack-replay). MATCH_ARGS adds cmpack-sim options (e.g. --seed 2).
MATCH_ARGS ?=
.PHONY: match
match:
	@$(BOOTSTRAP) host sim video
	@$(MAKE) --no-print-directory $(SIM_BIN) $(BUILD)/host/bin/cmpack-replay
	@rm -rf $(BUILD)/match
	@mkdir -p $(BUILD)/match
	$(SIM_BIN) --scenario host_sim/scenarios/match.yaml --threads 1 --out $(BUILD)/match \
	    --log $(BUILD)/match/match.lcmlog $(MATCH_ARGS)
	$(BUILD)/host/bin/cmpack-replay $(BUILD)/match/match.lcmlog --out $(BUILD)/match \
	    --video $(BUILD)/match/match.mp4 --sheet-every 60
