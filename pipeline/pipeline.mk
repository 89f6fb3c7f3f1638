# Workflow targets over the stage CLIs (included by the top-level Makefile).
RUNS ?= runs
STRUCTURE := $(BIN)/structure/structure
MPIRUN_ENV := OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

.PHONY: demo bench

# Small end-to-end case: pack (LIGGGHTS), structure, thermal at five helium pressures.
demo: build
	@mkdir -p $(RUNS)/demo
	$(MPIRUN_ENV) $(PACKER) run configs/packer/small.toml --out $(RUNS)/demo/packing.h5
	$(STRUCTURE) analyse $(RUNS)/demo/packing.h5 --out $(RUNS)/demo/structure.h5
	$(THERMAL) solve $(RUNS)/demo/packing.h5 --config configs/thermal/helium_sweep.toml \
	  --out $(RUNS)/demo/thermal.h5
	$(STRUCTURE) correlate $(RUNS)/demo/structure.h5 $(RUNS)/demo/thermal.h5 --out $(RUNS)/demo/tensor.h5

bench: build
	$(BIN)/bench/thermal_bench
	$(BIN)/bench/structure/structure_bench
	$(BIN)/bench/packer/liggghts_heat_bench
