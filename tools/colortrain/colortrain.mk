# colortrain.mk - `make color-table`: render labelled training pairs in the simulator
# (host_sim/scenarios/train.yaml: 40 s of play, one pair per robot per second) and train
# data/tables/default.cmvt from them with tools/colortrain and data/colors.txt.
.PHONY: color-table
color-table: $(BUILD)/host/bin/cmpack-sim $(BUILD)/host/bin/colortrain
	rm -rf $(BUILD)/train
	$(BUILD)/host/bin/cmpack-sim --scenario host_sim/scenarios/train.yaml --color-table none \
	    --out $(BUILD)/train --quiet
	$(BUILD)/host/bin/colortrain --colors data/colors.txt --out data/tables/default.cmvt \
	    $$(ls $(BUILD)/train/train/*_yuv.pgm | sed 's/_yuv\.pgm$$//')
