# tools/tournament/tournament.mk - team play measured in the simulator (issue 20): tournaments
# of full games as parallel jobs, then tables and pictures (tools/tournament/tournament.py).
#
#   make tournament   build/tournament/tournament.md, heatmap.png, sheet.png; one CSV per game
#                     under build/tournament/<comparison>/
#
# Comparisons (X against Y), each seed played twice with the colours swapped (X red, then X
# blue), so the side, the kick-off and the colour of the shirts cancel within a pair:
#   roles_vs_chase           roles (constraint positioning) against today's all-chase team
#   constraint_vs_potential  both with roles: constraint-based against potential-field positioning
#   radio_lost               roles against all-chase with every radio packet lost (each robot
#                            decides from its own belief): how often two attack at once
#
#   TOURNAMENT_PAIRS        seeds per comparison (default 20: 40 games)
#   TOURNAMENT_RADIO_PAIRS  seeds of the radio-lost run (default 5: 10 games)
#   TOURNAMENT_SCENARIO     the games' scenario (default host_sim/scenarios/tournament.yaml: a
#                           match with the referee, two halves; default.yaml: no referee)
#   TOURNAMENT_S            seconds of play a game (default 300; with the referee two halves of
#                           150 s, the walks to kick-off and half time on top)
#   TOURNAMENT_ONLY         the comparisons to play (default all three)
#   TOURNAMENT_PARALLEL     extra GNU parallel options, e.g. more machines (README, Team play):
#                           TOURNAMENT_PARALLEL='--sshlogin 2/:,8/me@box --workdir $(CURDIR)'
# Each game is one deterministic job (its seed and configuration fix its CSV byte for byte), so
# neither the job count nor the machine changes a result.

TOURNAMENT_BIN := $(BUILD)/host/bin/tournament
TOURNAMENT_DIR := $(BUILD)/tournament
TOURNAMENT_PAIRS ?= 20
TOURNAMENT_RADIO_PAIRS ?= 5
TOURNAMENT_S ?= 300
TOURNAMENT_SCENARIO ?= host_sim/scenarios/tournament.yaml
TOURNAMENT_ONLY ?= roles_vs_chase constraint_vs_potential radio_lost
TOURNAMENT_PARALLEL ?=
# With other machines, each job's three files come back (parallel warns about --return locally).
TOURNAMENT_RETURN = --return $(TOURNAMENT_DIR)/{1}/game_{2}_{8}.csv --return $(TOURNAMENT_DIR)/{1}/pos_{2}_{8}.csv \
                    --return $(TOURNAMENT_DIR)/{1}/sheet_{2}_{8}.csv --return $(TOURNAMENT_DIR)/{1}/kicks_{2}_{8}.csv
$(eval $(call sim_tool,tournament))

.PHONY: tournament
tournament: $(TOURNAMENT_BIN)
	@$(BOOTSTRAP) host sim analysis
	@rm -rf $(addprefix $(TOURNAMENT_DIR)/,$(TOURNAMENT_ONLY))
	@mkdir -p $(addprefix $(TOURNAMENT_DIR)/,$(TOURNAMENT_ONLY))
	tools/tournament/jobs.sh $(TOURNAMENT_PAIRS) $(TOURNAMENT_RADIO_PAIRS) $(TOURNAMENT_ONLY) | \
		parallel --colsep ' ' --halt now,fail=1 -j $(JOBS) $(TOURNAMENT_PARALLEL) \
		$(if $(TOURNAMENT_PARALLEL),$(TOURNAMENT_RETURN)) \
		'mkdir -p $(TOURNAMENT_DIR)/{1} && $(TOURNAMENT_BIN) --scenario $(TOURNAMENT_SCENARIO) --seed {2} --duration $(TOURNAMENT_S) \
		--red {3} --red-pos {4} --blue {5} --blue-pos {6} --radio-loss {7} \
		--csv $(TOURNAMENT_DIR)/{1}/game_{2}_{8}.csv --positions $(TOURNAMENT_DIR)/{1}/pos_{2}_{8}.csv \
		--snapshot $(TOURNAMENT_DIR)/{1}/sheet_{2}_{8}.csv --kicks $(TOURNAMENT_DIR)/{1}/kicks_{2}_{8}.csv'
	/usr/bin/python3 tools/tournament/tournament.py --out $(TOURNAMENT_DIR) \
		$(addprefix $(TOURNAMENT_DIR)/,$(TOURNAMENT_ONLY))
