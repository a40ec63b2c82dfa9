# tools/kicklab/kicklab.mk - the kick lab (issue 18; report sections 6.1, 6.2, Fig. 4): the
# robot learns its kick library in the simulator.
#
#   make kick-lab   every trial of the scenario (KICKLAB_SCENARIO, default kicklab.yaml: 40 per
#                   kick and procedure) as an independent GNU parallel job (its own seed: the
#                   same rows for any JOBS), then build/kicks/: trials.csv, kicks.txt (the
#                   learned library), fig4a.png, fig4b.md (learned vs the report vs the
#                   simulator's hidden truth, discarded trials per kick)
#   make kick-lab-check  the same for kicklab.yaml and kicklab_alt.yaml (another hidden truth)
#                   into build/kicks/ and build/kicks-alt/; fails unless every kick's learned
#                   mean is within 3 deg and 10 % of its truth (kicklab.py --check)
#   KICKLAB_PARALLEL  extra GNU parallel options (more machines, as make tournament)

KICKLAB_BIN := $(BUILD)/host/bin/kicklab
KICKLAB_SCENARIO ?= host_sim/scenarios/kicklab.yaml
KICKLAB_OUT ?= $(BUILD)/kicks
KICKLAB_PARALLEL ?=
$(eval $(call sim_tool,kicklab))
all: $(KICKLAB_BIN)

.PHONY: kick-lab kick-lab-run kick-lab-check
kick-lab: $(KICKLAB_BIN)
	@$(BOOTSTRAP) host sim analysis
	@$(MAKE) --no-print-directory kick-lab-run KICKLAB_SCENARIO=$(KICKLAB_SCENARIO) KICKLAB_OUT=$(KICKLAB_OUT)
	/usr/bin/python3 tools/kicklab/kicklab.py --dir $(KICKLAB_OUT)

# One row per trial into rows/, then the merge (sorted, so the job count changes nothing).
kick-lab-run: $(KICKLAB_BIN)
	@rm -rf $(KICKLAB_OUT)/rows
	@mkdir -p $(KICKLAB_OUT)/rows
	$(KICKLAB_BIN) jobs --scenario $(KICKLAB_SCENARIO) | \
		parallel --colsep ' ' --halt now,fail=1 -j $(JOBS) $(KICKLAB_PARALLEL) \
		'$(KICKLAB_BIN) trial --scenario $(KICKLAB_SCENARIO) --kick {1} --proc {2} --trial {3} \
		> $(KICKLAB_OUT)/rows/{1}_{2}_{3}.csv'
	$(KICKLAB_BIN) merge --lib $(KICKLAB_OUT)/kicks.txt --csv $(KICKLAB_OUT)/trials.csv $(KICKLAB_OUT)/rows/*.csv
	$(KICKLAB_BIN) truth --scenario $(KICKLAB_SCENARIO) > $(KICKLAB_OUT)/truth.csv

kick-lab-check: $(KICKLAB_BIN)
	@$(BOOTSTRAP) host sim analysis
	@$(MAKE) --no-print-directory kick-lab-run KICKLAB_SCENARIO=host_sim/scenarios/kicklab.yaml KICKLAB_OUT=$(BUILD)/kicks
	@$(MAKE) --no-print-directory kick-lab-run KICKLAB_SCENARIO=host_sim/scenarios/kicklab_alt.yaml KICKLAB_OUT=$(BUILD)/kicks-alt
	/usr/bin/python3 tools/kicklab/kicklab.py --dir $(BUILD)/kicks --check
	/usr/bin/python3 tools/kicklab/kicklab.py --dir $(BUILD)/kicks-alt --check
