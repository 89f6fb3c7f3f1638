# Workflow targets over the stage CLIs (included by the top-level Makefile). See pipeline/README.md.
#
# Every public target first runs `build`, then a recursive make over real files: each output
# depends on the configs and inputs that make it and on the *sources* of the stage that makes it
# (a stamp per stage, below), so an interrupted run resumes and an unchanged step is not redone.
# The stages write atomically (a file under its final name is complete); every HDF5 output
# carries its provenance, and every derived table/figure gets a FILE.prov (command, git revision,
# time, sha256 of the inputs).
RUNS ?= runs
STRUCTURE := $(BIN)/structure/structure
GKPIPE := $(BIN)/pipeline/gkpipe
MPIRUN_ENV := OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
PACKER_NP ?= 1
# FEM chi table (make chi; model.chi = "fem" reads it).
CHI_DIR := $(RUNS)/chi
CHI_TABLE := $(CHI_DIR)/chi_table.h5
PACK = $(MPIRUN_ENV) $(if $(filter 1,$(PACKER_NP)),,mpirun --oversubscribe -np $(PACKER_NP)) $(PACKER) run
GNUPLOT ?= gnuplot
PROV := scripts/provenance.sh
DB := configs/materials.toml configs/gases.toml
# Stage stamps: the binaries are relinked at every commit (the git revision is compiled into
# gk_io), so outputs depend on a hash of each stage's sources instead, rewritten only when it
# changes. A stamp made for the first time gets an old date, so existing outputs are adopted.
STAMPS := $(BIN)/pipeline_stamps
STAMP_SRC_packer := io geometry packer/src packer/include structure/src structure/include  # the packer links gk_structure (S6 per snapshot)
STAMP_SRC_thermal := io geometry thermal  # thermal/src, thermal/include, the FEM side thermal/fem; partitioned-bob reads the radical cells
STAMP_SRC_structure := io geometry structure/src structure/include  # the radical cells live in geometry/
STAMP_SRC_gkpipe := io pipeline/src pipeline/include
PACKER_SRC := $(STAMPS)/packer.sha
THERMAL_SRC := $(STAMPS)/thermal.sha
STRUCTURE_SRC := $(STAMPS)/structure.sha
GKPIPE_SRC := $(STAMPS)/gkpipe.sha
.PHONY: FORCE
$(STAMPS)/%.sha: FORCE
	@mkdir -p $(@D); h=$$(find $(STAMP_SRC_$*) -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) 2>/dev/null | LC_ALL=C sort | xargs cat | sha256sum | cut -c1-64); \
	if [ ! -f $@ ]; then echo "$$h" > $@ && touch -d @0 $@; \
	elif [ "$$(cat $@)" != "$$h" ]; then echo "$$h" > $@.tmp && mv $@.tmp $@; fi
# ordered_fraction of every structure summary: interior grains with S6 >= 8 (the ordering target).
ORDERED_S6 := 8
# Map fields of Figs. 6 and 8 (and the scatter of Figs. 9, 10).
MAP_FIELDS := --field S6 --field phi_V --field k_zz --field theta_z --field H_flow

.PHONY: demo bench paper paper-periodic paper-periodic-files figures report regress-update demo-files paper-files figures-files report-files chi chi-files \
  paper-outputs figures-outputs report-outputs paper-periodic-outputs paper-models paper-models-files paper-models-outputs

# ---------------------------------------------------------------------------------------------
# Rules shared by all studies.
# PACK_RULE(out.h5, config, extra packer args): DEM packing; log next to it.
define PACK_RULE
$(1): $(2) configs/materials.toml $(PACKER_SRC) | $(PACKER)
	@mkdir -p $$(@D)
	@echo "packer run $(2) $(3) -> $(1)"
	@$$(PACK) $(2) $(3) --out $(1) > $(1:.h5=.log) 2>&1 || { tail -n 20 $(1:.h5=.log); exit 1; }
endef
# SNAP_RULES(dir, packing, snapshot or empty for last, thermal config, extra thermal args,
#            map solve index): structure, thermal sweep, grain tensor, maps of one snapshot.
define SNAP_RULES
$(1)/snapshot.json: $(2) $(GKPIPE_SRC) | $(GKPIPE)
	@mkdir -p $(1)
	$(GKPIPE) snapinfo $(2) $(if $(3),--snapshot $(3)) --out $$@
$(1)/structure.json: $(2) $(STRUCTURE_SRC) | $(STRUCTURE)
	@mkdir -p $(1)
	$(STRUCTURE) analyse $(2) $(if $(3),--snapshot $(3)) --ordered-s6 $(ORDERED_S6) --out $(1)/structure.h5 --json $$@ > $(1)/structure.log
$(1)/thermal.json: $(2) $(4) $(DB) $(THERMAL_SRC) | $(THERMAL)
	@mkdir -p $(1)
	$(THERMAL) solve $(2) $(if $(3),--snapshot $(3)) --config $(4) $(5) --out $(1)/thermal.h5 --json $$@ --quiet > $(1)/thermal.log
$(1)/tensor.json: $(1)/structure.json $(1)/thermal.json $(STRUCTURE_SRC) | $(STRUCTURE)
	$(STRUCTURE) correlate $(1)/structure.h5 $(1)/thermal.h5 --out $(1)/tensor.h5 --json $$@ > $(1)/tensor.log
$(1)/map.csv: $(1)/structure.json $(1)/thermal.json $(STRUCTURE_SRC) | $(STRUCTURE)
	$(STRUCTURE) map $(1)/structure.h5 --result $(1)/thermal.h5 --solve $(6) $(MAP_FIELDS) --out $(1)/map.h5 --csv $$@ > $(1)/map.log
endef
SNAP_OUTPUTS = $(addprefix $(1)/,snapshot.json structure.json thermal.json tensor.json map.csv)
# TABLE_RULE(out.tsv, CASE=DIR rows, prerequisites)
define TABLE_RULE
$(1): $(3) $(GKPIPE_SRC) $(PROV) | $(GKPIPE)
	@mkdir -p $$(@D)
	$(GKPIPE) table $(addprefix --row ,$(2)) --out $$@
	@$(PROV) $$@ $(3)
endef

# ---------------------------------------------------------------------------------------------
# make demo: configs/packer/small.toml (3000 glass grains), structure, thermal at five helium
# pressures on glass (configs/pipeline/demo_thermal.toml: the DEM material), correlations,
# one figure and a printed table.
DEMO := $(RUNS)/demo
DEMO_THERMAL := configs/pipeline/demo_thermal.toml
$(eval $(call PACK_RULE,$(DEMO)/packing.h5,configs/packer/small.toml))
$(eval $(call SNAP_RULES,$(DEMO),$(DEMO)/packing.h5,,$(DEMO_THERMAL),,4))
$(eval $(call TABLE_RULE,$(DEMO)/table.tsv,demo=$(DEMO),$(call SNAP_OUTPUTS,$(DEMO))))
$(DEMO)/keff_pressure.png: $(DEMO)/table.tsv scripts/demo_keff.gp scripts/plot.sh
	PLOT_RUN="make demo: configs/packer/small.toml, configs/pipeline/demo_thermal.toml; git $$(git rev-parse --short HEAD 2>/dev/null)" \
	  scripts/plot.sh scripts/demo_keff.gp $@ $(DEMO)/table.tsv
demo-files: $(DEMO)/table.tsv $(DEMO)/keff_pressure.png

demo: build
	@$(MAKE) --no-print-directory demo-files
	@echo; echo "demo: $(DEMO)/packing.h5 (last snapshot), glass in helium; figure $(DEMO)/keff_pressure.png"
	@scripts/print_table.sh $(DEMO)/table.tsv pressure_Pa alpha_mean chi_mean k_eff_flux k_eff_gradient \
	  kzz_volume_mean pearson_S6_kzz pearson_S6_theta_z pearson_phiV_kzz

# ---------------------------------------------------------------------------------------------
# Snapshot regression (make test runs the check through ctest).
regress-update: build
	pipeline/tests/regress.sh update $(BIN) $(BIN)/pipeline_regression_update

# ---------------------------------------------------------------------------------------------
# make paper: the studies of the paper. PAPER_SCALE=full (default: Table 2, 5000 grains, hours)
# or small (500 grains per geometry, the same chain in minutes).
PAPER_SCALE ?= full
ifeq ($(PAPER_SCALE),small)
PAPER := $(RUNS)/paper-small
PAPER_PACK_DIR := configs/pipeline/small
else ifeq ($(PAPER_SCALE),full)
PAPER := $(RUNS)/paper
PAPER_PACK_DIR := configs/packer
else
$(error PAPER_SCALE must be full or small (got '$(PAPER_SCALE)'))
endif
GEOMS := D30_H75 D40_H60 D50_H25
FIG := $(PAPER)/figures
# DEM seeds per geometry: case DIR = $(PAPER)/GEOM_seedN (claims.py groups cases by geometry).
# Three for every geometry (issue 23). With the quasi-equilibrium rule (64 s caps for D40 and D50,
# 32 s for D30) a 5000-grain run costs 16-60 min on one core (packer/README.md), so `make paper`
# no longer fits 2 h: PAPER_SEEDS_D30_H75=1 drops two of its nine runs. PAPER_SEEDS="1 2 3" sets
# every geometry at once.
PAPER_SEEDS_D30_H75 ?= 1 2 3
PAPER_SEEDS_D40_H60 ?= 1 2 3
PAPER_SEEDS_D50_H25 ?= 1 2 3
seeds_of = $(if $(PAPER_SEEDS),$(PAPER_SEEDS),$(PAPER_SEEDS_$(1)))
PAPER_CASES := $(foreach g,$(GEOMS),$(foreach n,$(call seeds_of,$(g)),$(g)_seed$(n)))
# The first seed of a geometry: its maps (Figs. 6, 8, 9) and artificial media (Fig. 11).
MAP_CASE = $(1)_seed$(word 1,$(call seeds_of,$(1)))
case_geom = $(word 1,$(subst _seed, ,$(1)))
case_seed = $(word 2,$(subst _seed, ,$(1)))
PAPER_THERMAL := configs/pipeline/paper_thermal.toml
MAP_SOLVE_PAPER := 4
$(foreach c,$(PAPER_CASES),$(eval $(call PACK_RULE,$(PAPER)/$(c)/packing.h5,$(PAPER_PACK_DIR)/$(call case_geom,$(c)).toml,--seed $(call case_seed,$(c)))))
# make paper-periodic (below): D40 on laterally periodic beds, P40_H60 (same grains, seeds and
# cross-section, no side wall); its cases sit beside the cylinders in $(PAPER).
PAPER_SEEDS_P40_H60 ?= 1 2 3
PERIODIC_CASES := $(foreach n,$(call seeds_of,P40_H60),P40_H60_seed$(n))
D40_CASES := $(filter D40_H60_%,$(PAPER_CASES))
$(foreach c,$(PERIODIC_CASES),$(eval $(call PACK_RULE,$(PAPER)/$(c)/packing.h5,$(PAPER_PACK_DIR)/P40_H60.toml,--seed $(call case_seed,$(c)))))
PAPER_PACKINGS := $(foreach c,$(PAPER_CASES),$(PAPER)/$(c)/packing.h5)
PERIODIC_PACKINGS := $(foreach c,$(D40_CASES) $(PERIODIC_CASES),$(PAPER)/$(c)/packing.h5)
# Snapshots: 0 settled (soft, no plate), 1 compressed (no vibration), 2... vibrated until S6 is
# steady, so their number is known only after the DEM. The paper goals therefore run in two
# steps: GOAL-files makes the packings, then a recursive make of GOAL-outputs reads every
# existing packing's own record (X.run.json, written with it) as it parses, SNAPS_<case> := 1 2 ...,
# and makes the analysis. No included makefile is remade (GNU make remakes those even under -n,
# which made `make -n paper` start the DEM): a dry run prints the packers' commands and the
# analysis of the packings that exist, and runs nothing. `make demo` / `make test` read nothing.
SNAPSHOT_GOALS := paper-outputs figures-outputs report-outputs paper-periodic-outputs paper-models-outputs
ifneq ($(filter $(SNAPSHOT_GOALS),$(MAKECMDGOALS)),)
snapshot_records := $(foreach c,$(PAPER_CASES) $(PERIODIC_CASES),\
  $(if $(wildcard $(PAPER)/$(c)/packing.h5),$(c) $(PAPER)/$(c)/packing.run.json))
ifneq ($(snapshot_records),)
snapshot_lists := $(shell python3 scripts/snapshot_lists.py $(snapshot_records))
ifneq ($(.SHELLSTATUS),0)
$(error snapshot lists of the paper's packings: scripts/snapshot_lists.py failed (its message above))
endif
endif
comma := ,
# One word per case, CASE=1,2,... (scripts/snapshot_lists.py): the snapshots after the settled one.
$(foreach w,$(snapshot_lists),$(eval SNAPS_$(word 1,$(subst =, ,$(w))) := $(subst $(comma), ,$(word 2,$(subst =, ,$(w))))))
endif
$(foreach c,$(PAPER_CASES) $(PERIODIC_CASES),$(foreach s,$(SNAPS_$(c)),$(eval $(call SNAP_RULES,$(PAPER)/$(c)/s$(s),$(PAPER)/$(c)/packing.h5,$(s),$(PAPER_THERMAL),,$(MAP_SOLVE_PAPER)))))
PAPER_SNAP_DIRS := $(foreach c,$(PAPER_CASES),$(foreach s,$(SNAPS_$(c)),$(PAPER)/$(c)/s$(s)))
PAPER_SNAP_OUT := $(foreach d,$(PAPER_SNAP_DIRS),$(call SNAP_OUTPUTS,$(d)))
$(eval $(call TABLE_RULE,$(PAPER)/tables/vibration.tsv,$(foreach c,$(PAPER_CASES),$(foreach s,$(SNAPS_$(c)),$(c)=$(PAPER)/$(c)/s$(s))),$(PAPER_SNAP_OUT)))
# Means and spreads over seeds per geometry and snapshot (the figures plot these).
$(PAPER)/tables/vibration_seeds.tsv: $(PAPER)/tables/vibration.tsv scripts/seed_means.py
	/usr/bin/python3 scripts/seed_means.py $< $@
	@$(PROV) $@ $<

# k_eff of the D40 packings with chi from our FEM table beside the paper's fit (issue 11): the
# same snapshots solved again with model.chi = "fem" (one directory per snapshot, chi_fem/).
define CHI_FEM_RULES
$(1)/chi_fem/thermal.json: $(2) $(PAPER_THERMAL) $(DB) $(CHI_TABLE) $(THERMAL_SRC) | $(THERMAL)
	@mkdir -p $$(@D)
	$(THERMAL) solve $(2) --snapshot $(3) --config $(PAPER_THERMAL) --set model.chi=fem --set model.chi_table=$(CHI_TABLE) \
	  --out $$(@D)/thermal.h5 --json $$@ --quiet > $$(@D)/thermal.log
$(1)/chi_fem/snapshot.json: $(1)/snapshot.json
	@mkdir -p $$(@D)
	cp $$< $$@
endef
$(foreach c,$(D40_CASES),$(foreach s,$(SNAPS_$(c)),$(eval $(call CHI_FEM_RULES,$(PAPER)/$(c)/s$(s),$(PAPER)/$(c)/packing.h5,$(s)))))
CHI_ROWS := $(foreach c,$(D40_CASES),$(foreach s,$(SNAPS_$(c)),$(c)=$(PAPER)/$(c)/s$(s) $(c)_chifem=$(PAPER)/$(c)/s$(s)/chi_fem))
$(eval $(call TABLE_RULE,$(PAPER)/tables/chi_d40.tsv,$(CHI_ROWS),$(foreach r,$(CHI_ROWS),$(addprefix $(word 2,$(subst =, ,$(r)))/,snapshot.json thermal.json))))

# The D40 study with both network models (issue 19): the same snapshots and structure solved
# again with model.name = "partitioned-bob" (one directory per snapshot, partitioned/), their
# vibration table (same case names, so claims.py gives the same verdicts on them) and
# models_d40.md, the two models side by side (scripts/model_compare.py).
define PARTITIONED_RULES
$(1)/partitioned/thermal.json: $(2) $(PAPER_THERMAL) $(DB) configs/unit_table.h5 $(THERMAL_SRC) | $(THERMAL)
	@mkdir -p $$(@D)
	$(THERMAL) solve $(2) --snapshot $(3) --config $(PAPER_THERMAL) --set model.name=partitioned-bob \
	  --out $$(@D)/thermal.h5 --json $$@ --quiet > $$(@D)/thermal.log
$(1)/partitioned/snapshot.json: $(1)/snapshot.json
	@mkdir -p $$(@D)
	cp $$< $$@
$(1)/partitioned/structure.json: $(1)/structure.json
	@mkdir -p $$(@D)
	cp $$< $$@
$(1)/partitioned/tensor.json: $(1)/structure.json $(1)/partitioned/thermal.json $(STRUCTURE_SRC) | $(STRUCTURE)
	$(STRUCTURE) correlate $(1)/structure.h5 $$(@D)/thermal.h5 --out $$(@D)/tensor.h5 --json $$@ > $$(@D)/tensor.log
endef
$(foreach c,$(D40_CASES),$(foreach s,$(SNAPS_$(c)),$(eval $(call PARTITIONED_RULES,$(PAPER)/$(c)/s$(s),$(PAPER)/$(c)/packing.h5,$(s)))))
D40_DIRS := $(foreach c,$(D40_CASES),$(foreach s,$(SNAPS_$(c)),$(PAPER)/$(c)/s$(s)))
$(eval $(call TABLE_RULE,$(PAPER)/tables/vibration_d40.tsv,$(foreach c,$(D40_CASES),$(foreach s,$(SNAPS_$(c)),$(c)=$(PAPER)/$(c)/s$(s))),$(foreach d,$(D40_DIRS),$(addprefix $(d)/,snapshot.json structure.json thermal.json tensor.json))))
$(eval $(call TABLE_RULE,$(PAPER)/tables/vibration_d40_partitioned.tsv,$(foreach c,$(D40_CASES),$(foreach s,$(SNAPS_$(c)),$(c)=$(PAPER)/$(c)/s$(s)/partitioned)),$(foreach d,$(D40_DIRS),$(addprefix $(d)/partitioned/,snapshot.json structure.json thermal.json tensor.json))))
$(PAPER)/tables/models_d40.md: $(PAPER)/tables/vibration_d40.tsv $(PAPER)/tables/vibration_d40_partitioned.tsv scripts/model_compare.py scripts/claims.py
	/usr/bin/python3 scripts/model_compare.py $(PAPER)/tables/vibration_d40.tsv $(PAPER)/tables/vibration_d40_partitioned.tsv $@
	@$(PROV) $@ $(PAPER)/tables/vibration_d40.tsv $(PAPER)/tables/vibration_d40_partitioned.tsv

# The wall effect (issue 13): every snapshot of the periodic beds also gets its bulk conductivity
# tensor K at the study's pressures (thermal tensor: x, y jump problems, z between the plates);
# tables of both bed kinds per snapshot, and wall_effect.py sets cylinder against periodic bed
# (means and sd over seeds) with K, its eigenvalues and anisotropy.
define CONDUCTIVITY_RULE
$(1)/conductivity.json: $(2) $(PAPER_THERMAL) $(DB) $(THERMAL_SRC) | $(THERMAL)
	@mkdir -p $(1)
	$(THERMAL) tensor $(2) --snapshot $(3) --config $(PAPER_THERMAL) --out $(1)/conductivity.h5 --json $$@ --quiet > $(1)/conductivity.log
endef
$(foreach c,$(PERIODIC_CASES),$(foreach s,$(SNAPS_$(c)),$(eval $(call CONDUCTIVITY_RULE,$(PAPER)/$(c)/s$(s),$(PAPER)/$(c)/packing.h5,$(s)))))
WALL_CASES := $(D40_CASES) $(PERIODIC_CASES)
WALL_DIRS := $(foreach c,$(WALL_CASES),$(foreach s,$(SNAPS_$(c)),$(PAPER)/$(c)/s$(s)))
PERIODIC_DIRS := $(foreach c,$(PERIODIC_CASES),$(foreach s,$(SNAPS_$(c)),$(PAPER)/$(c)/s$(s)))
$(eval $(call TABLE_RULE,$(PAPER)/tables/wall_beds.tsv,$(foreach c,$(WALL_CASES),$(foreach s,$(SNAPS_$(c)),$(c)=$(PAPER)/$(c)/s$(s))),$(foreach d,$(WALL_DIRS),$(call SNAP_OUTPUTS,$(d)))))
$(PAPER)/tables/wall_effect.tsv: $(PAPER)/tables/wall_beds.tsv $(addsuffix /conductivity.json,$(PERIODIC_DIRS)) scripts/wall_effect.py scripts/claims.py
	/usr/bin/python3 scripts/wall_effect.py $(PAPER)/tables/wall_beds.tsv $@ $(PAPER)/tables/wall_effect.md $(PERIODIC_DIRS)
	@$(PROV) $@ $(PAPER)/tables/wall_beds.tsv $(addsuffix /conductivity.json,$(PERIODIC_DIRS))
$(FIG)/fig_wall_effect.png: $(PAPER)/tables/wall_effect.tsv scripts/fig_wall_effect.gp scripts/plot.sh scripts/common.gp
	PLOT_RUN="make paper-periodic PAPER_SCALE=$(PAPER_SCALE): D40 cylinder seeds $(subst $() ,+,$(call seeds_of,D40_H60)), periodic P40 seeds $(subst $() ,+,$(call seeds_of,P40_H60)); git $$(git rev-parse --short HEAD 2>/dev/null)" \
	  scripts/plot.sh scripts/fig_wall_effect.gp $@ $(PAPER)
paper-periodic-outputs: $(PAPER)/tables/wall_effect.tsv $(FIG)/fig_wall_effect.png
paper-periodic-files: $(PERIODIC_PACKINGS)
	@$(MAKE) --no-print-directory paper-periodic-outputs PAPER_SCALE=$(PAPER_SCALE)
# make paper-periodic: the D40 cylinders of make paper (made here if missing) and the periodic
# beds, then tables/wall_effect.{tsv,md} and figures/fig_wall_effect.png.
paper-periodic: build
	@start=$$(date +%s); $(MAKE) --no-print-directory paper-periodic-files PAPER_SCALE=$(PAPER_SCALE) && \
	  echo "paper-periodic ($(PAPER_SCALE)): $(PAPER)/tables/wall_effect.md ($$(( $$(date +%s) - start )) s this invocation)"

paper-models-outputs: $(PAPER)/tables/models_d40.md
paper-models-files: $(foreach c,$(D40_CASES),$(PAPER)/$(c)/packing.h5)
	@$(MAKE) --no-print-directory paper-models-outputs PAPER_SCALE=$(PAPER_SCALE)
# make paper-models: the D40 packings of make paper (made here if missing), solved with both
# network models; tables/models_d40.md sets them side by side.
paper-models: build
	@$(MAKE) --no-print-directory paper-models-files PAPER_SCALE=$(PAPER_SCALE)
	@echo "paper-models: $(PAPER)/tables/models_d40.md"

# alpha(P) of Fig. 7a: a tiny SC lattice of 2.3 mm SiO2 grains (contacts and gaps) in helium,
# 1 Pa ... 1e5 Pa; alpha_mean is the mean over its units.
ALPHA := $(PAPER)/alpha
$(ALPHA)/lattice.h5: $(PACKER_SRC) | $(PACKER)
	@mkdir -p $(@D)
	$(PACKER) lattice --kind sc --radius 0.00115 --n 4,4,4 --gap 5e-5 --plate-gap -1e-6 --material SiO2 \
	  --youngs-modulus 72e9 --poisson 0.17 --out $@ > $(ALPHA)/lattice.log
$(ALPHA)/thermal.json: $(ALPHA)/lattice.h5 $(PAPER_THERMAL) $(DB) $(THERMAL_SRC) | $(THERMAL)
	$(THERMAL) solve $< --config $(PAPER_THERMAL) --pressures 1,2,5,10,20,50,100,200,500,1000,2000,5000,10000,20000,50000,100000 \
	  --out $(ALPHA)/thermal.h5 --json $@ --quiet > $(ALPHA)/thermal.log
$(eval $(call TABLE_RULE,$(PAPER)/tables/alpha.tsv,alpha=$(ALPHA),$(ALPHA)/thermal.json))

# Artificial media (Fig. 11): centres of the least (s1) and most (last) vibrated snapshots of the first seed, all
# radii scaled, Smoluchowski off, fixed k_g = k_s/alpha for alpha = 1000 and 10.
ART_FACTORS := 0.90 0.93 0.96 0.98 0.99 1.00 1.01 1.02 1.04 1.07 1.10
ART_ALPHAS := 1000 10
ART_STATES := disorder:1 order:-1
SIO2_KS := $(shell awk '/^\[SiO2\]/{f=1;next} /^\[/{f=0} f&&$$1=="k_s"{print $$3}' configs/materials.toml)
ART := $(PAPER)/artificial
# ART_RULES(geom, state, snapshot, factor): the scaled packing; ART_SOLVE(dir, alpha): its solve.
define ART_RULES
$(ART)/$(1)_$(2)/f$(4)/scaled.json: $(PAPER)/$(call MAP_CASE,$(1))/packing.h5 $(GKPIPE_SRC) | $(GKPIPE)
	@mkdir -p $$(@D)
	$(GKPIPE) scale-radii $$< --snapshot $(3) --factor $(4) --out $$(@D)/scaled.h5 > $$(@D)/scaled.log
endef
define ART_SOLVE
$(1)/a$(2)/thermal.json: $(1)/scaled.json $(PAPER_THERMAL) $(DB) $(THERMAL_SRC) | $(THERMAL)
	@mkdir -p $$(@D)
	cp $$< $$(@D)/scaled.json
	$(THERMAL) solve $(1)/scaled.h5 --config $(PAPER_THERMAL) --pressures 100000 \
	  --set model.smoluchowski=false --set gas.conductivity=$(shell awk 'BEGIN{printf "%.10g", $(SIO2_KS)/$(2)}') \
	  --set model.contact_radius=overlap --allow-overlap --out $$(@D)/thermal.h5 --json $$@ --quiet > $$(@D)/thermal.log
endef
ART_ROWS := $(foreach g,$(GEOMS),$(foreach st,$(ART_STATES),$(foreach f,$(ART_FACTORS),$(foreach a,$(ART_ALPHAS),\
  $(g)_$(word 1,$(subst :, ,$(st)))_a$(a)=$(ART)/$(g)_$(word 1,$(subst :, ,$(st)))/f$(f)/a$(a)))))
ART_OUT := $(foreach r,$(ART_ROWS),$(word 2,$(subst =, ,$(r)))/thermal.json)
$(foreach g,$(GEOMS),$(foreach st,$(ART_STATES),$(foreach f,$(ART_FACTORS),\
  $(eval $(call ART_RULES,$(g),$(word 1,$(subst :, ,$(st))),$(word 2,$(subst :, ,$(st))),$(f)))\
  $(foreach a,$(ART_ALPHAS),$(eval $(call ART_SOLVE,$(ART)/$(g)_$(word 1,$(subst :, ,$(st)))/f$(f),$(a)))))))
$(eval $(call TABLE_RULE,$(PAPER)/tables/artificial.tsv,$(ART_ROWS),$(ART_OUT)))

# Validation (Fig. 4): glass and 304 steel beads in air under a load sweep; Li4SiO4 in helium
# over pressure. Every loaded snapshot is solved (snapshot 0 is the soft settled state).
VAL := $(PAPER)/validation
VAL_CFG := configs/pipeline/validation
$(foreach v,glass_air steel_air li4sio4_helium,$(eval $(call PACK_RULE,$(VAL)/$(v)/packing.h5,$(VAL_CFG)/$(v).toml)))
# snapshots of the load sweep configs (packer order): 1, 2 loaded_<P>Pa of the sweep (1e5, 3e5), 3 compressed
# (the 1 MPa target); snapshot 0 is the soft settled state. Structure and thermal per snapshot.
VAL_LOAD_SNAPS := 1 2 3
$(foreach v,glass_air steel_air,$(foreach s,$(VAL_LOAD_SNAPS),\
  $(eval $(call SNAP_RULES,$(VAL)/$(v)/s$(s),$(VAL)/$(v)/packing.h5,$(s),$(VAL_CFG)/thermal_$(v).toml,,0))))
$(eval $(call SNAP_RULES,$(VAL)/li4sio4_helium/s1,$(VAL)/li4sio4_helium/packing.h5,1,$(VAL_CFG)/thermal_li4sio4_helium.toml,,0))
VAL_ROWS := $(foreach v,glass_air steel_air,$(foreach s,$(VAL_LOAD_SNAPS),$(v)=$(VAL)/$(v)/s$(s))) li4sio4_helium=$(VAL)/li4sio4_helium/s1
$(eval $(call TABLE_RULE,$(PAPER)/tables/validation.tsv,$(VAL_ROWS),$(foreach r,$(VAL_ROWS),$(addprefix $(word 2,$(subst =, ,$(r)))/,snapshot.json structure.json thermal.json))))

PAPER_TABLES := $(addprefix $(PAPER)/tables/,vibration.tsv vibration_seeds.tsv chi_d40.tsv alpha.tsv artificial.tsv validation.tsv)
paper-outputs: $(PAPER_TABLES)
paper-files: $(PAPER_PACKINGS)
	@$(MAKE) --no-print-directory paper-outputs PAPER_SCALE=$(PAPER_SCALE)
paper: build
	@start=$$(date +%s); $(MAKE) --no-print-directory paper-files PAPER_SCALE=$(PAPER_SCALE) && \
	  echo "paper ($(PAPER_SCALE)): tables in $(PAPER)/tables ($$(( $$(date +%s) - start )) s this invocation)"

# ---------------------------------------------------------------------------------------------
# make figures: gnuplot PNGs from the tables and maps.
# Maps of the first seed: every D40 snapshot (Figs. 6, 8) and the last of each geometry (Fig. 9).
D40_MAPS := $(foreach s,$(SNAPS_$(call MAP_CASE,D40_H60)),$(PAPER)/$(call MAP_CASE,D40_H60)/s$(s)/map.csv)
# (A dry run before the DEM knows no snapshots: no map then, rather than a map of snapshot "s".)
LAST_MAPS := $(foreach g,$(GEOMS),$(if $(SNAPS_$(call MAP_CASE,$(g))),\
  $(PAPER)/$(call MAP_CASE,$(g))/s$(lastword $(SNAPS_$(call MAP_CASE,$(g))))/map.csv))
FIGURES := $(addprefix $(FIG)/,fig7a_alpha_pressure.png fig5_phi_s6_vibration.png fig5b_s6_per_seed.png \
  fig7_keff_phi_s6.png fig6_fig8_maps_D40.png fig9_scatter.png fig11_artificial.png fig4_validation.png)
$(FIG)/fig7a_alpha_pressure.png: $(PAPER)/tables/alpha.tsv
$(FIG)/fig5_phi_s6_vibration.png: $(PAPER)/tables/vibration_seeds.tsv
$(FIG)/fig5b_s6_per_seed.png: $(PAPER)/tables/vibration.tsv
$(FIG)/fig7_keff_phi_s6.png: $(PAPER)/tables/vibration_seeds.tsv
$(FIG)/fig6_fig8_maps_D40.png: $(D40_MAPS)
$(FIG)/fig6_fig8_maps_D40.png: PLOT_VARS = d40='$(call MAP_CASE,D40_H60)'; snaps='$(SNAPS_$(call MAP_CASE,D40_H60))'
$(FIG)/fig9_scatter.png: $(LAST_MAPS) $(PAPER)/tables/vibration.tsv
$(FIG)/fig9_scatter.png: PLOT_VARS = cases='$(foreach g,$(GEOMS),$(call MAP_CASE,$(g)))'; lastsnaps='$(foreach g,$(GEOMS),$(lastword $(SNAPS_$(call MAP_CASE,$(g)))))'
$(FIG)/fig11_artificial.png: $(PAPER)/tables/artificial.tsv
$(FIG)/fig4_validation.png: $(PAPER)/tables/validation.tsv data/validation/measured.tsv $(PAPER)/tables/zehner_schlunder.tsv
$(PAPER)/tables/zehner_schlunder.tsv: $(PAPER)/tables/validation.tsv $(GKPIPE_SRC) scripts/zs_table.sh $(DB) | $(GKPIPE)
	scripts/zs_table.sh $(GKPIPE) $(PAPER)/tables/validation.tsv $@
	@$(PROV) $@ $(PAPER)/tables/validation.tsv
PAPER_RUN_small := 500 SiO2 grains of 2.3 mm per geometry (configs/pipeline/small, containers x 0.464)
PAPER_RUN_full := 5000 SiO2 grains of 2.3 mm per geometry (configs/packer/D*_H*.toml, Table 2)
$(FIGURES): $(FIG)/%.png: scripts/%.gp scripts/plot.sh scripts/common.gp
	PLOT_RUN="make paper PAPER_SCALE=$(PAPER_SCALE): $(PAPER_RUN_$(PAPER_SCALE)), seeds $(foreach g,$(GEOMS),$(g):$(subst $() ,+,$(call seeds_of,$(g)))); git $$(git rev-parse --short HEAD 2>/dev/null)" \
	  PLOT_VARS="$(PLOT_VARS)" scripts/plot.sh scripts/$*.gp $@ $(PAPER)
# Fig. 3 from FEM contact units (thermal chi-table over the paper's grid, ~2-4 min on 2 cores):
# the table (HDF5 + .units.tsv + .fit.tsv) does not depend on any packing.
$(CHI_TABLE): $(THERMAL_SRC) | $(THERMAL)
	@mkdir -p $(@D)
	@echo "thermal chi-table -> $@ (progress in $(CHI_DIR)/chi_table.log)"
	@$(MPIRUN_ENV) $(THERMAL) chi-table --out $@ > $(CHI_DIR)/chi_table.log 2>&1 || { tail -n 20 $(CHI_DIR)/chi_table.log; exit 1; }
	@grep '^fit\|^paper\|units in' $(CHI_DIR)/chi_table.log
$(CHI_DIR)/fig3_fem_units.png: $(CHI_TABLE) scripts/fig3_fem_units.gp scripts/plot.sh
	PLOT_RUN="make chi: thermal chi-table over the paper's grid; git $$(git rev-parse --short HEAD 2>/dev/null)" \
	  scripts/plot.sh scripts/fig3_fem_units.gp $@ $(CHI_DIR)/chi_table.units.tsv
chi-files: $(CHI_DIR)/fig3_fem_units.png
# make chi: just the FEM chi table and Fig. 3 (no packings needed).
chi: build
	@$(MAKE) --no-print-directory chi-files
figures-outputs: $(FIGURES) $(CHI_DIR)/fig3_fem_units.png
figures-files: $(PAPER_PACKINGS)
	@$(MAKE) --no-print-directory figures-outputs PAPER_SCALE=$(PAPER_SCALE)
figures: build
	@$(MAKE) --no-print-directory figures-files PAPER_SCALE=$(PAPER_SCALE)

# make report: runs/report/REPORT.md (or runs/report-small) with tables, figures and one line
# per claim of sections 4.2-4.3 and the conclusion, and the D40 study with both network models.
REPORT_DIR := $(if $(filter small,$(PAPER_SCALE)),$(RUNS)/report-small,$(RUNS)/report)
$(REPORT_DIR)/REPORT.md: $(PAPER_TABLES) $(PAPER)/tables/models_d40.md $(PAPER)/tables/zehner_schlunder.tsv $(FIGURES) $(CHI_DIR)/fig3_fem_units.png data/validation/measured.tsv scripts/report.sh scripts/claims.py scripts/chi_compare.py
	scripts/report.sh $(PAPER) $(REPORT_DIR) $(PAPER_SCALE) $(CHI_DIR)/chi_table.fit.tsv
	@$(PROV) $@ $(PAPER_TABLES)
report-outputs: $(REPORT_DIR)/REPORT.md
report-files: $(PAPER_PACKINGS)
	@$(MAKE) --no-print-directory report-outputs PAPER_SCALE=$(PAPER_SCALE)
report: build
	@$(MAKE) --no-print-directory report-files PAPER_SCALE=$(PAPER_SCALE)
	@echo "report: $(REPORT_DIR)/REPORT.md"

bench: build
	$(BIN)/bench/thermal_bench --thermal $(THERMAL) --packer $(PACKER)
	$(BIN)/bench/fem_unit_bench
	$(BIN)/bench/structure/structure_bench
	$(BIN)/bench/packer/liggghts_heat_bench

# The network against a continuum FEM of periodic lattices (issue 19): SC, BCC, FCC with necks
# a/r 0.02-0.1 and gaps h/r 0.001-0.1, alpha 4-1000 and vacuum; the paper's model and
# chi = "fem" and partitioned-bob against thermal-fem cell (mirror cells, two meshes, < 0.5 % target), with the
# Hashin-Shtrikman bounds, and eight random periodic cells from packer cell (straight-sided P2).
# ~11 min on 2 cores for the lattices (most of it the FCC cells), ~10-16 min per random cell;
# FEM_TABLE_RANDOM=0 leaves the random cells out.
FEM_TABLE_DIR := $(RUNS)/fem-table
$(FEM_TABLE_DIR)/error_table.tsv: scripts/fem_error_table.py $(CHI_TABLE) configs/unit_table.h5 $(THERMAL_SRC) $(PACKER_SRC) | $(THERMAL) $(PACKER)
	@mkdir -p $(@D)
	@echo "fem_error_table.py -> $@ (commands in $(@D)/fem_error_table.log)"
	@$(MPIRUN_ENV) /usr/bin/python3 scripts/fem_error_table.py --bin $(BIN) --out $(@D) --chi-table $(CHI_TABLE) \
	  --unit-table configs/unit_table.h5 $(if $(filter 0,$(FEM_TABLE_RANDOM)),--no-random)
$(FEM_TABLE_DIR)/fig_fem_error.png: $(FEM_TABLE_DIR)/error_table.tsv scripts/fig_fem_error.gp scripts/plot.sh scripts/common.gp
	PLOT_RUN="make fem-table: thermal-fem cell against thermal tensor on periodic lattices and random DEM cells; git $$(git rev-parse --short HEAD 2>/dev/null)" \
	  scripts/plot.sh scripts/fig_fem_error.gp $@ $<
fem-table-files: $(FEM_TABLE_DIR)/fig_fem_error.png
.PHONY: fem-table fem-table-files
fem-table: build
	@$(MAKE) --no-print-directory fem-table-files

# The FEM units partitioned-bob reads by default, committed as configs/unit_table.h5 (with its
# .units.tsv and .fit.tsv): alpha 1 ... 1e6 (1e6 stands for a vacuum), necks r_cont/r_c 0.002 ...
# 0.2, gaps h/r_c 1e-5 ... 0.5. About 10 min on 2 cores.
UNIT_TABLE_GRID := --alphas 1,2,4,10,20,50,100,200,500,1000,1e4,1e5,1e6 \
  --contact-radii 0.002,0.005,0.01,0.02,0.05,0.1,0.2 --gaps 1e-5,1e-4,1e-3,0.01,0.05,0.1,0.2,0.5
.PHONY: unit-table
unit-table: build
	$(BIN)/thermal/thermal-fem chi-table --out configs/unit_table.h5 $(UNIT_TABLE_GRID)

# Hot beds (issue 20, report section): k_eff(T) with k_s(T), k_g(T) and radiation between grains
# on the Li4SiO4 box bed and the 2.3 mm SiO2 D40 bed (helium, vacuum), ZBS beside them, a T^3 fit
# on a 1.2 mm bed against Earnshaw et al. (1998), and a heated bed (5e6 W/m^3). scripts/hot_beds.py
# runs every CLI call (one --temperatures sweep per curve) and writes the tables and README.md;
# gnuplot draws the figures; the results are then copied to HOT_BEDS_DOCS. About 13 min on 2 cores.
# Builds only the three tools it runs (not the whole tree).
HOT_BEDS_DIR := $(RUNS)/hot-beds
HOT_BEDS_DOCS := docs/results/hot-beds-2026-12-21
HOT_BEDS_FIGS := $(addprefix $(HOT_BEDS_DIR)/figures/,fig_hot_keff.png fig_hot_share.png fig_hot_map.png)
HOT_BEDS_TABLES := li4sio4_helium.tsv sio2_d40.tsv earnshaw_1.2mm.tsv heated_bed.tsv heated_profile.tsv
$(HOT_BEDS_DIR)/README.md: scripts/hot_beds.py $(DB) data/external/box_1mm_pebbles_FFSN1_05.dat \
    data/external/D40_glass_E5MPa_10kPa.dump $(THERMAL_SRC) $(PACKER_SRC) $(GKPIPE_SRC) | $(THERMAL) $(PACKER) $(GKPIPE)
	@mkdir -p $(@D)
	/usr/bin/python3 scripts/hot_beds.py --bin $(BIN) --out $(@D)
$(HOT_BEDS_DIR)/figures/%.png: $(HOT_BEDS_DIR)/README.md scripts/%.gp scripts/plot.sh scripts/common.gp
	PLOT_RUN="make hot-beds: $*, thermal solve with k(T) and radiation (issue 20); git $$(git rev-parse --short HEAD 2>/dev/null)" \
	  scripts/plot.sh scripts/$*.gp $@ $(HOT_BEDS_DIR)
.PHONY: hot-beds hot-beds-files hot-beds-build
hot-beds-files: $(HOT_BEDS_FIGS)
	@mkdir -p $(HOT_BEDS_DOCS)
	cp $(HOT_BEDS_DIR)/README.md $(HOT_BEDS_DOCS)/README.md
	cp $(addprefix $(HOT_BEDS_DIR)/tables/,$(HOT_BEDS_TABLES)) $(HOT_BEDS_DOCS)/
	cp $(HOT_BEDS_FIGS) $(addsuffix .prov,$(HOT_BEDS_FIGS)) $(HOT_BEDS_DOCS)/
hot-beds-build: deps
	@mkdir -p $(BUILD)
	flock $(BUILD)/.build.lock sh -c 'cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS) >/dev/null && \
	  cmake --build $(BUILD) -j$(JOBS) --target thermal packer gkpipe'
hot-beds: hot-beds-build
	@$(MAKE) --no-print-directory hot-beds-files
