# interlock — the user's entry point.
#   make test   install deps, configure, build, run the test suite
#   make demo   install deps, build, run the main job on the embedded default
BUILD   ?= build
JOBS    ?= 2
OUT     ?= out
CMAKE_FLAGS ?=

# Every Debian package the project needs. Keep in sync with docs/install.md.
DEB_PKGS = build-essential cmake pkg-config \
  libeigen3-dev libcgal-dev libassimp-dev libhdf5-dev libhdf5-cpp-103 \
  libvtk9-dev catch2 libcli11-dev libtomlplusplus-dev libfmt-dev libnlopt-dev libnlopt-cxx-dev \
  gnuplot-nox xvfb xauth

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
STAMP := $(BUILD)/.deps-ok

.PHONY: deps configure build test demo bench clean rib-tension pullout direct-shear shear-run \
  aperture-extension triaxial triaxial-run triaxial-strength pullout-ballast pullout-ballast-seeds pullout-ballast-rate direct-shear-seeds direct-shear-rate diagnose-demo diagnose-shear-proof \
  FORCE

# A pipeline's settings (grid, size, seed, scene keys) in OUT/<test>/settings.txt, rewritten only
# when they differ: the pipeline's inputs depend on it, so `make pullout SEED=2` after `make
# pullout` runs again, and a second `make pullout` finds nothing to do. Thread counts are not
# settings (a run does not depend on them). Use: $(call keep_settings,FILE,VARIABLE) in a FORCE rule.
keep_settings = mkdir -p $(dir $1) && printf '%s\n' '$(subst ','\'',$($2))' | cmp -s - $1 || \
  printf '%s\n' '$(subst ','\'',$($2))' > $1
FORCE:

# Laboratory tests (docs/protocols.md). SIZE=small (default, minutes) or paper (seed dimensions).
SIZE      ?= small
# Packing seed of the specimen preparation (protocol.seed): repeat a test on other packings.
SEED      ?= 1
GRID      ?= seed000-biaxial65
DIRECTION ?= MD CMD
STRESSES  ?= 12.5 25 50
# Threads per solver run (a run does not depend on them): auto takes the cores the other jobs
# of make -j leave free, so the last runs of a target take both cores.
PULL_THREADS ?= auto
PULL_SIZE_small = examples/03-pullout/scene.toml
PULL_SIZE_paper = examples/03-pullout/scene.toml --set protocol.length=300mm --set protocol.width=300mm \
  --set protocol.height=400mm --set protocol.d50=16.8mm --set protocol.cu=1.5 --set protocol.pull_distance=45mm
PULL_APERTURES_small = 2x2
PULL_APERTURES_paper = 4x4
# Direct shear: GRID and STRESSES given on the command line apply; otherwise seed 001's grid at 50 kPa.
SHEAR_GRID     = $(if $(filter command line,$(origin GRID)),$(GRID),seed001-biaxial40)
SHEAR_STRESSES = $(if $(filter command line,$(origin STRESSES)),$(STRESSES),50)
SHEAR_THREADS ?= auto
SHEAR_SEEDS   ?= 1 2 3
SHEAR_SIZE_small = examples/04-direct-shear/scene.toml
# (paper: a 200 mm layer is poured from ~320 mm, so it falls and compacts for longer than the
# small one; checkpoints every 0.25 s of simulated time: a stopped run resumes)
SHEAR_SIZE_paper = examples/04-direct-shear/scene.toml --set protocol.upper_length=300mm \
  --set protocol.lower_length=360mm --set protocol.width=300mm --set protocol.upper_height=200mm \
  --set protocol.lower_height=200mm --set protocol.d50=16.8mm --set protocol.cu=1.5 --set protocol.shear_distance=30mm \
  --set protocol.deposit_time=0.3s --set protocol.compact_speed=0.5 \
  --set run.checkpoint_interval=0.25s
SHEAR_APERTURES_small = 4x3
SHEAR_APERTURES_paper = 8x7
# The shear band (postproc shear-band): edges above and below the shear plane (the lower box's
# height), mean displacements in slices of half a D50 (thinner slices are noise to the curvature).
SHEAR_BAND_small = --grid-z 100mm --d50 20mm --slice 10mm
SHEAR_BAND_paper = --grid-z 200mm --d50 16.8mm --slice 8.4mm
# The specimen's solid fraction by height as the shear starts (postproc porosity), over the upper
# box's plan: the lower box's overhang is empty above the shear plane.
SHEAR_POROSITY_small = --x-lo 30mm --x-hi 180mm
SHEAR_POROSITY_paper = --x-lo 30mm --x-hi 330mm
# Aperture extension: GRID on the command line applies; otherwise seed 001's 40 mm grid.
EXT_GRID = $(if $(filter command line,$(origin GRID)),$(GRID),seed001-biaxial40)
EXT_SIZE_small = --set run.density_scaling=1e4
EXT_SIZE_paper = --set run.density_scaling=1e2
# Triaxial: GRID on the command line applies; otherwise seed 004's rectangular grid. CONFINING in kPa.
TRI_GRID = $(if $(filter command line,$(origin GRID)),$(GRID),seed004-rect46x64)
# Sphere layers through the grid's ribs: 2 (seed 003's model) bends out of plane as a rib does,
# a one-layer rib has a twelfth of its second moment and dishes in the specimen (docs/validation.md;
# with 1 set material.grid.mass_scaling=2e4 in TRI_SET).
TRI_LAYERS ?= 2
CONFINING ?= 34.5
TRI_THREADS ?= auto
# The triaxial aggregate: clumps at this E_V, and further scene keys (TRI_SET="--set ..."); the
# stronger, calibrated variant of docs/validation.md is TRI_EV=0.2 TRI_SET="$(TRI_STRONG)".
TRI_EV ?= 0.3
TRI_SET ?=
TRI_INPUTS = $(OUT)/triaxial/inputs.stamp
TRI_STRONG = --set contact.agg.rolling=elastic_plastic --set contact.agg.mu_r=0.2 --set protocol.platen=load \
  --set protocol.compact_cap=400kPa
# Ten cycles at SIZE=small keep `make -j2 triaxial` under 10 minutes with the grid lightened for
# the loading (the scene's load_mass_scaling; twelve took 10 min 45 s).
CYCLES_small = 10
CYCLES_paper = 100
TRI_SIZE_small = examples/06-triaxial/scene.toml
TRI_SIZE_paper = examples/06-triaxial/scene.toml --set protocol.radius=152.5mm --set protocol.height=610mm \
  --set protocol.d50=40mm
TRI_RADIUS_small = 75mm
TRI_RADIUS_paper = 152.5mm
TRI_APERTURES_small = 4x3
TRI_APERTURES_paper = 8x6
# Pullout in ballast: the triangular and the square grid of seed 003 in the same box.
BALLAST_GRIDS ?= seed003-triangular75 seed003-square65
BALLAST_SEEDS ?= 1 2 3
BALLAST_THREADS ?= auto
# The pull's rate and distance (empty: the scene's 5 mm/s over 20 mm). The quasi-static runs of
# the rate check take e.g. BALLAST_RATE=0.625mm/s BALLAST_PULL=15mm (docs/validation.md).
BALLAST_RATE  ?=
BALLAST_PULL  ?=
# BALLAST_SETTLE=25s: the normal load lasts until the plate rests (settles slower than 0.02 mm/s
# over a second) or that long, so the pull starts from a specimen at rest (minutes more).
# BALLAST_DENSE=1: the clumps' spheres carry the stone's mass (1872 = 2600 kg/m3 x the clumps'
# 0.72 of the polyhedra's volume, seed 002's convention), compacted without friction to 1340
# kg/m3: a clump solid fraction of 0.51 where the default's is 0.43. BALLAST_PMS=: the grid's mass
# scaling in the pull (the scene's 2e3). docs/validation.md, pullout in ballast.
BALLAST_SETTLE ?=
BALLAST_DENSE ?=
BALLAST_PMS ?=
BALLAST_DENSE_SET = --set material.agg.density=1872 --set protocol.prep_mu_factor=0 --set protocol.compact_cap=300kPa \
  --set protocol.dry_density=1340
BALLAST_SIZE_small = examples/07-pullout-ballast/scene.toml
BALLAST_SIZE_paper = examples/07-pullout-ballast/scene.toml --set protocol.length=600mm --set protocol.width=400mm \
  --set protocol.height=400mm --set protocol.pull_distance=50mm
BALLAST_GRID_small = --length 210 --width 190 --layers 1 --junction-extra 0
BALLAST_GRID_paper = --length 480 --width 390
# The rib-tension and aperture-extension solvers take the cores other work leaves free (results
# do not depend on the count), as the other pipelines do.
RIB_THREADS ?= auto
EXT_THREADS ?= auto
RIB_SIZE_small = --set run.density_scaling=100
RIB_SIZE_paper = --set run.density_scaling=1

# What each pipeline's runs depend on (keep_settings, above).
PULL_SETTINGS = SIZE=$(SIZE) GRID=$(GRID) SEED=$(SEED) $(PULL_SIZE_$(SIZE))
SHEAR_SETTINGS = SIZE=$(SIZE) GRID=$(SHEAR_GRID) SEED=$(SEED) $(SHEAR_SIZE_$(SIZE)) $(SHEAR_BAND_$(SIZE))
BALLAST_SETTINGS = SIZE=$(SIZE) SEED=$(SEED) $(BALLAST_SIZE_$(SIZE)) $(BALLAST_GRID_$(SIZE)) RATE=$(BALLAST_RATE) \
  PULL=$(BALLAST_PULL) SETTLE=$(BALLAST_SETTLE) DENSE=$(BALLAST_DENSE) PMS=$(BALLAST_PMS)
TRI_SETTINGS = SIZE=$(SIZE) GRID=$(TRI_GRID) LAYERS=$(TRI_LAYERS) SEED=$(SEED) EV=$(TRI_EV) CONFINING=$(CONFINING) \
  CYCLES=$(CYCLES_$(SIZE)) $(TRI_SIZE_$(SIZE)) $(TRI_SET)

deps: $(STAMP)
$(STAMP):
	@missing=$$(for p in $(DEB_PKGS); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing:$$missing"; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get update -q && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $$missing || exit 1; \
	else echo "make deps: all Debian packages present"; fi
	@mkdir -p $(BUILD) && touch $(STAMP)

configure: deps
	@[ -f $(BUILD)/CMakeCache.txt ] || cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest -j $(JOBS) --output-on-failure

bench: build
	$(BUILD)/bench/bench_gridgen
	$(BUILD)/bench/bench_clumpgen
	$(BUILD)/bench/bench_postproc
	bench/solver_vs_peers.sh $(BUILD)
	bench/solver_scaling.sh $(BUILD)
	$(BUILD)/bench/bench_solver_bodies 1

# The README's main job: the small pullout at 25 kPa, from the grid and the clumps to the figures.
# Its threads are PULL_THREADS' (auto: the cores other work leaves free; two fixed threads on a
# machine with one core busy took 273 s against auto's 84 s, the same figures).
demo: build
	$(MAKE) --no-print-directory pullout STRESSES=25
	$(BUILD)/postproc/postproc roses $(OUT)/pullout/25kPa/run.h5 --contacts aggregate -o $(OUT)/pullout/25kPa -q
	@echo "demo: out/pullout/grid.png (the grid), out/pullout/25kPa/curve.png (pullout force against"
	@echo "      clamp displacement), roses, porosity.png (solid fraction by height) and report.csv there,"
	@echo "      vtk/run.pvd for ParaView"

rib-tension: build
	@[ -n "$(RIB_SIZE_$(SIZE))" ] || { echo "SIZE must be small or paper, not '$(SIZE)'"; exit 2; }
	@mkdir -p $(OUT)/rib-tension
	$(BUILD)/gridgen/gridgen --preset $(GRID) --apertures 3x3 -o $(OUT)/rib-tension/grid.h5 \
	  --png $(OUT)/rib-tension/grid.png -q
	@for d in $(DIRECTION); do \
	  echo "rib-tension: $$d"; mkdir -p $(OUT)/rib-tension/$$d; \
	  $(BUILD)/solver/solver examples/02-rib-tension/scene.toml -o $(OUT)/rib-tension/$$d/run.h5 -q \
	    --set grid.g.file=$(OUT)/rib-tension/grid.h5 --set protocol.direction=$$d $(RIB_SIZE_$(SIZE)) --threads $(RIB_THREADS) && \
	  $(BUILD)/postproc/postproc curves $(OUT)/rib-tension/$$d/run.h5 --x tension.strain --y tension.force_per_rib \
	    -o $(OUT)/rib-tension/$$d -q && \
	  $(BUILD)/postproc/postproc report $(OUT)/rib-tension/$$d/run.h5 -o $(OUT)/rib-tension/$$d | grep -E "J2|J5|peak|strain_at" \
	  || exit 1; done

# The diagnose workflow on shipped, generated rib-tension curves (docs/diagnose.md): the model is
# one aperture of seed 000's grid, one sphere across, linear bonds; the data hide an effect.
DIAG_GRID = --preset seed000-biaxial65 --apertures 1x1 --across 1 \
  $(foreach c,md cmd diag cross vertical junction,--set bond.$(c).soft-l2=1 --set bond.$(c).soft-l3=1)
diagnose-demo: build
	@mkdir -p $(OUT)/diagnose-demo
	$(BUILD)/gridgen/gridgen $(DIAG_GRID) -o $(OUT)/diagnose-demo/model-grid.h5 -q
	$(BUILD)/postproc/postproc diagnose --scene examples/08-diagnose-rib/scene.toml \
	  --set grid.g.file=$(OUT)/diagnose-demo/model-grid.h5 --measured data/diagnose/rib_md.csv \
	  --holdout data/diagnose/rib_md_fast.csv --fit grid.g.bond_emod_scale=0.3:3:1 --jobs $(JOBS) \
	  -o $(OUT)/diagnose-demo/report
	@grep -E '^(verdict|effects|flag_x0|flag_x1|baseline_chi2_dof|improved_chi2_dof|improved\.)' \
	  $(OUT)/diagnose-demo/report/verdict.csv

# The granular proof of the diagnose workflow (bench, not CI; docs/diagnose.md "Granular proof"):
# direct shear of balls, a hidden rolling resistance at random values, SEEDS noise seeds and
# CONTROLS seeds of each negative control. Hours: about 7 minutes a seed on two cores.
SEEDS ?= 20
CONTROLS ?= 4
$(OUT)/diagnose-shear/balls.h5: | build
	@mkdir -p $(OUT)/diagnose-shear
	$(BUILD)/clumpgen/clumpgen synth -o $(OUT)/diagnose-shear/ball.stl --vertices 300 --elongation 1 --flatness 1 \
	  --roughness 0 --size 20 -q
	$(BUILD)/clumpgen/clumpgen $(OUT)/diagnose-shear/ball.stl --max-spheres 1 --ev 0.1 -o $@ -q
diagnose-shear-proof: build $(OUT)/diagnose-shear/balls.h5
	$(BUILD)/bench/bench_diagnose_shear --seeds $(SEEDS) --controls $(CONTROLS) --jobs $(JOBS) \
	  --out $(OUT)/diagnose-shear-proof

# Pullout at several normal stresses: independent runs, parallel under make -j.
pullout: $(foreach s,$(STRESSES),$(OUT)/pullout/$(s)kPa/report.csv)
	@examples/03-pullout/summary.sh $(OUT)/pullout $(STRESSES)

$(OUT)/pullout/settings.txt: FORCE
	@$(call keep_settings,$@,PULL_SETTINGS)
$(OUT)/pullout/inputs.stamp: $(OUT)/pullout/settings.txt | build
	@[ -n "$(PULL_SIZE_$(SIZE))" ] || { echo "SIZE must be small or paper, not '$(SIZE)'"; exit 2; }
	@mkdir -p $(OUT)/pullout
	$(BUILD)/gridgen/gridgen --preset $(GRID) --apertures $(PULL_APERTURES_$(SIZE)) --clamp-length 30 \
	  --trim-transverse back -o $(OUT)/pullout/grid.h5 --png $(OUT)/pullout/grid.png -q
	$(BUILD)/clumpgen/clumpgen synth --count 6 --seed 1 -o $(OUT)/pullout/gravel -q
	$(BUILD)/clumpgen/clumpgen $(OUT)/pullout/gravel --ev 0.3 -o $(OUT)/pullout/clumps.h5 -q
	@touch $@

$(OUT)/pullout/%kPa/report.csv: $(OUT)/pullout/inputs.stamp
	@mkdir -p $(OUT)/pullout/$*kPa
	$(BUILD)/solver/solver $(PULL_SIZE_$(SIZE)) -o $(OUT)/pullout/$*kPa/run.h5 -q \
	  --set grid.g.file=$(OUT)/pullout/grid.h5 --set protocol.library=$(OUT)/pullout/clumps.h5 \
	  --set protocol.normal_stress=$*kPa --set protocol.seed=$(SEED) --threads $(PULL_THREADS) --vtk $(OUT)/pullout/$*kPa/vtk
	$(BUILD)/postproc/postproc curves $(OUT)/pullout/$*kPa/run.h5 --stage pull --x pullout.displacement --y pullout.force_per_m \
	  -o $(OUT)/pullout/$*kPa -q
	$(BUILD)/postproc/postproc rib-strain $(OUT)/pullout/$*kPa/run.h5 --stage pull -o $(OUT)/pullout/$*kPa -q
	$(BUILD)/postproc/postproc junction-strain $(OUT)/pullout/$*kPa/run.h5 --stage pull -o $(OUT)/pullout/$*kPa -q
	$(BUILD)/postproc/postproc porosity $(OUT)/pullout/$*kPa/run.h5 --stage normal.load -o $(OUT)/pullout/$*kPa -q
	$(BUILD)/postproc/postproc report $(OUT)/pullout/$*kPa/run.h5 -o $(OUT)/pullout/$*kPa -q

# Direct shear, the aggregate alone (soil-*) and the grid-aggregate interface (grid-*) at each
# normal stress: independent runs, parallel under make -j; the summary gives a = tau(s-g)/tau(s).
direct-shear: $(foreach s,$(SHEAR_STRESSES),$(OUT)/direct-shear/soil-$(s)kPa/report.csv $(OUT)/direct-shear/grid-$(s)kPa/report.csv)
	@examples/04-direct-shear/summary.sh $(OUT)/direct-shear $(SHEAR_STRESSES)

$(OUT)/direct-shear/settings.txt: FORCE
	@$(call keep_settings,$@,SHEAR_SETTINGS)
$(OUT)/direct-shear/inputs.stamp: $(OUT)/direct-shear/settings.txt | build
	@[ -n "$(SHEAR_SIZE_$(SIZE))" ] || { echo "SIZE must be small or paper, not '$(SIZE)'"; exit 2; }
	@mkdir -p $(OUT)/direct-shear
	$(BUILD)/gridgen/gridgen --preset $(SHEAR_GRID) --apertures $(SHEAR_APERTURES_$(SIZE)) \
	  -o $(OUT)/direct-shear/grid.h5 --png $(OUT)/direct-shear/grid.png -q
	$(BUILD)/clumpgen/clumpgen synth --count 6 --seed 1 -o $(OUT)/direct-shear/gravel -q
	$(BUILD)/clumpgen/clumpgen $(OUT)/direct-shear/gravel --ev 0.3 -o $(OUT)/direct-shear/clumps.h5 -q
	@touch $@

$(OUT)/direct-shear/soil-%kPa/report.csv: $(OUT)/direct-shear/inputs.stamp
	@$(MAKE) --no-print-directory shear-run RUN=$(OUT)/direct-shear/soil-$*kPa SIGMA=$* EXTRA="--set protocol.grid=none"
$(OUT)/direct-shear/grid-%kPa/report.csv: $(OUT)/direct-shear/inputs.stamp
	@$(MAKE) --no-print-directory shear-run RUN=$(OUT)/direct-shear/grid-$*kPa SIGMA=$* GRIDRUN=1

# The same over several packings (SHEAR_SEEDS), each in OUT/direct-shear-seeds/seedS/, then the
# peaks and a per packing and from the mean curves (the first of STRESSES).
direct-shear-seeds: $(foreach s,$(SHEAR_SEEDS),$(OUT)/direct-shear-seeds/seed$(s)/direct-shear/summary.csv)
	@examples/04-direct-shear/seeds.sh $(OUT)/direct-shear-seeds "$(SHEAR_SEEDS)" $(firstword $(SHEAR_STRESSES))

$(OUT)/direct-shear-seeds/seed%/direct-shear/summary.csv: | build
	@$(MAKE) --no-print-directory direct-shear SEED=$* OUT=$(OUT)/direct-shear-seeds/seed$*

# The rate check over the same packings: direct-shear-seeds at the scene's rate and at
# SHEAR_HALF_RATE (half the scene's 2.5 mm/s), then rate.csv with the peaks' change per packing
# and on their means (OUT/direct-shear-rate/direct-shear-seeds/rate.csv).
SHEAR_HALF_RATE ?= 1.25mm/s
direct-shear-rate: direct-shear-seeds
	@$(MAKE) --no-print-directory direct-shear-seeds OUT=$(OUT)/direct-shear-rate \
	  SHEAR_SIZE_$(SIZE)="$(SHEAR_SIZE_$(SIZE)) --set protocol.shear_rate=$(SHEAR_HALF_RATE)"
	@examples/04-direct-shear/rate.sh $(OUT)/direct-shear-seeds $(OUT)/direct-shear-rate/direct-shear-seeds

# One direct-shear run (used by the soil and grid rules above).
shear-run:
	@mkdir -p $(RUN)
	$(BUILD)/solver/solver $(SHEAR_SIZE_$(SIZE)) -o $(RUN)/run.h5 -q --threads $(SHEAR_THREADS) \
	  --set grid.g.file=$(OUT)/direct-shear/grid.h5 --set protocol.library=$(OUT)/direct-shear/clumps.h5 \
	  --set protocol.normal_stress=$(SIGMA)kPa --set protocol.seed=$(SEED) $(EXTRA) --vtk $(RUN)/vtk
	$(BUILD)/postproc/postproc curves $(RUN)/run.h5 --stage shear --x shear.displacement --y shear.stress -o $(RUN) -q
	mv $(RUN)/curve.csv $(RUN)/stress.csv && mv $(RUN)/curve.png $(RUN)/stress.png
	$(BUILD)/postproc/postproc curves $(RUN)/run.h5 --stage shear --x shear.displacement --y shear.vertical -o $(RUN) -q
	mv $(RUN)/curve.csv $(RUN)/vertical.csv && mv $(RUN)/curve.png $(RUN)/vertical.png
	$(BUILD)/postproc/postproc shear-band $(RUN)/run.h5 --stage shear $(SHEAR_BAND_$(SIZE)) -o $(RUN) -q
	$(BUILD)/postproc/postproc roses $(RUN)/run.h5 --stage shear --contacts aggregate -o $(RUN) -q
	$(BUILD)/postproc/postproc porosity $(RUN)/run.h5 --stage normal.load $(SHEAR_POROSITY_$(SIZE)) -o $(RUN) -q
	$(if $(GRIDRUN),$(BUILD)/postproc/postproc resistance $(RUN)/run.h5 --stage shear --total-series shear.force \
	  --clamp-series grid.clamp_force -o $(RUN) -q)
	$(BUILD)/postproc/postproc report $(RUN)/run.h5 -o $(RUN) -q

# Pullout in ballast, one run per grid (independent jobs under make -j2), then the comparison.
pullout-ballast: $(foreach g,$(BALLAST_GRIDS),$(OUT)/pullout-ballast/$(g)/report.csv)
	@examples/07-pullout-ballast/summary.sh $(OUT)/pullout-ballast $(BALLAST_GRIDS)

$(OUT)/pullout-ballast/settings.txt: FORCE
	@$(call keep_settings,$@,BALLAST_SETTINGS)
$(OUT)/pullout-ballast/clumps.h5: $(OUT)/pullout-ballast/settings.txt | build
	@[ -n "$(BALLAST_SIZE_$(SIZE))" ] || { echo "SIZE must be small or paper, not '$(SIZE)'"; exit 2; }
	@mkdir -p $(OUT)/pullout-ballast
	$(BUILD)/clumpgen/clumpgen synth --count 6 --seed 1 -o $(OUT)/pullout-ballast/ballast -q
	$(BUILD)/clumpgen/clumpgen $(OUT)/pullout-ballast/ballast --ev 0.3 -o $@ -q

$(OUT)/pullout-ballast/%/report.csv: $(OUT)/pullout-ballast/clumps.h5
	@mkdir -p $(OUT)/pullout-ballast/$*
	$(BUILD)/gridgen/gridgen --preset $* $(BALLAST_GRID_$(SIZE)) --clamp-length 30 --trim-transverse back \
	  -o $(OUT)/pullout-ballast/$*/grid.h5 --png $(OUT)/pullout-ballast/$*/grid.png -q
	$(BUILD)/solver/solver $(BALLAST_SIZE_$(SIZE)) -o $(OUT)/pullout-ballast/$*/run.h5 -q --threads $(BALLAST_THREADS) \
	  --set grid.g.file=$(OUT)/pullout-ballast/$*/grid.h5 --set protocol.library=$(OUT)/pullout-ballast/clumps.h5 \
	  --set protocol.seed=$(SEED) $(if $(BALLAST_RATE),--set protocol.pull_rate=$(BALLAST_RATE)) \
	  $(if $(BALLAST_PULL),--set protocol.pull_distance=$(BALLAST_PULL)) \
	  $(if $(BALLAST_SETTLE),--set protocol.normal_load_time=$(BALLAST_SETTLE) --set protocol.plate_rest_speed=0.02mm/s) \
	  $(if $(BALLAST_DENSE),$(BALLAST_DENSE_SET)) $(if $(BALLAST_PMS),--set protocol.pull_mass_scaling=$(BALLAST_PMS)) \
	  --vtk $(OUT)/pullout-ballast/$*/vtk
	$(BUILD)/postproc/postproc curves $(OUT)/pullout-ballast/$*/run.h5 --stage pull --x pullout.displacement \
	  --y pullout.force_per_m -o $(OUT)/pullout-ballast/$* -q
	$(BUILD)/postproc/postproc report $(OUT)/pullout-ballast/$*/run.h5 -o $(OUT)/pullout-ballast/$* -q

# The same over several packings (BALLAST_SEEDS), each in OUT/pullout-ballast-seeds/seedS/,
# then the mean over the packings.
pullout-ballast-seeds: $(foreach s,$(BALLAST_SEEDS),$(OUT)/pullout-ballast-seeds/seed$(s)/pullout-ballast/summary.csv)
	@examples/07-pullout-ballast/seeds.sh $(OUT)/pullout-ballast-seeds "$(BALLAST_SEEDS)" $(BALLAST_GRIDS)

# (built first: the packings' makes then find nothing to build and do not race in one build dir)
$(OUT)/pullout-ballast-seeds/seed%/pullout-ballast/summary.csv: | build
	@$(MAKE) --no-print-directory pullout-ballast SEED=$* OUT=$(OUT)/pullout-ballast-seeds/seed$*

# The rate check over the same grids and packings: pullout-ballast-seeds at the scene's rate (or
# BALLAST_RATE) and at BALLAST_HALF_RATE, then rate.csv with the means over the pull and the
# largest values per grid and packing and on their means
# (OUT/pullout-ballast-rate/pullout-ballast-seeds/rate.csv). The quasi-static one of
# docs/validation.md: BALLAST_PMS=1 BALLAST_DENSE=1 BALLAST_SETTLE=25s BALLAST_PULL=6mm.
BALLAST_HALF_RATE ?= 2.5mm/s
pullout-ballast-rate: pullout-ballast-seeds
	@$(MAKE) --no-print-directory pullout-ballast-seeds OUT=$(OUT)/pullout-ballast-rate BALLAST_RATE=$(BALLAST_HALF_RATE)
	@examples/07-pullout-ballast/rate.sh $(OUT)/pullout-ballast-seeds $(OUT)/pullout-ballast-rate/pullout-ballast-seeds

# Two-aperture extension: one run of a 2 x 1 aperture specimen.
aperture-extension: build
	@[ -n "$(EXT_SIZE_$(SIZE))" ] || { echo "SIZE must be small or paper, not '$(SIZE)'"; exit 2; }
	@mkdir -p $(OUT)/aperture-extension
	$(BUILD)/gridgen/gridgen --preset $(EXT_GRID) --apertures 2x1 -o $(OUT)/aperture-extension/grid.h5 \
	  --png $(OUT)/aperture-extension/grid.png -q
	$(BUILD)/solver/solver examples/05-aperture-extension/scene.toml -o $(OUT)/aperture-extension/run.h5 -q \
	  --set grid.g.file=$(OUT)/aperture-extension/grid.h5 $(EXT_SIZE_$(SIZE)) --threads $(EXT_THREADS) \
	  --vtk $(OUT)/aperture-extension/vtk
	$(BUILD)/postproc/postproc curves $(OUT)/aperture-extension/run.h5 --x extension.displacement \
	  --y extension.force -o $(OUT)/aperture-extension -q
	$(BUILD)/postproc/postproc curves $(OUT)/aperture-extension/run.h5 --x extension.force \
	  --y extension.hf_over_d -o $(OUT)/aperture-extension/hf -q
	$(BUILD)/postproc/postproc report $(OUT)/aperture-extension/run.h5 -o $(OUT)/aperture-extension \
	  | grep -E "rise|hf_over_d|final_force"

# Repeated-load triaxial, unreinforced (none/) and with GRID (grid/): independent runs under make -j.
triaxial: $(OUT)/triaxial/none/report.csv $(OUT)/triaxial/grid/report.csv
	@examples/06-triaxial/summary.sh $(OUT)/triaxial $(CYCLES_$(SIZE))

$(OUT)/triaxial/settings.txt: FORCE
	@$(call keep_settings,$@,TRI_SETTINGS)
$(TRI_INPUTS): $(OUT)/triaxial/settings.txt | build
	@[ -n "$(TRI_SIZE_$(SIZE))" ] || { echo "SIZE must be small or paper, not '$(SIZE)'"; exit 2; }
	@mkdir -p $(OUT)/triaxial
	$(BUILD)/gridgen/gridgen --preset $(TRI_GRID) --apertures $(TRI_APERTURES_$(SIZE)) --layers $(TRI_LAYERS) \
	  -o $(OUT)/triaxial/grid.h5 --png $(OUT)/triaxial/grid.png -q
	$(BUILD)/clumpgen/clumpgen synth --count 6 --seed 1 -o $(OUT)/triaxial/ballast -q
	$(BUILD)/clumpgen/clumpgen $(OUT)/triaxial/ballast --ev $(TRI_EV) -o $(OUT)/triaxial/clumps.h5 -q
	@touch $@

$(OUT)/triaxial/none/report.csv: $(TRI_INPUTS)
	@$(MAKE) --no-print-directory triaxial-run RUN=$(OUT)/triaxial/none EXTRA="--set protocol.grid=none"
$(OUT)/triaxial/grid/report.csv: $(TRI_INPUTS)
	@$(MAKE) --no-print-directory triaxial-run RUN=$(OUT)/triaxial/grid

# Monotonic triaxial on the same specimens (their strength: peak deviator, friction angle), both
# as independent jobs under make -j.
triaxial-strength: $(OUT)/triaxial-strength/none/report.csv $(OUT)/triaxial-strength/grid/report.csv
	@POSTPROC=$(BUILD)/postproc/postproc examples/06-triaxial/strength.sh $(OUT)/triaxial-strength

$(OUT)/triaxial-strength/none/report.csv: $(TRI_INPUTS)
	@$(MAKE) --no-print-directory triaxial-run RUN=$(OUT)/triaxial-strength/none EXTRA="--set protocol.grid=none --set protocol.loading=monotonic"
$(OUT)/triaxial-strength/grid/report.csv: $(TRI_INPUTS)
	@$(MAKE) --no-print-directory triaxial-run RUN=$(OUT)/triaxial-strength/grid EXTRA="--set protocol.loading=monotonic"

# One triaxial run (used by the rules above).
triaxial-run:
	@mkdir -p $(RUN)
	$(BUILD)/solver/solver $(TRI_SIZE_$(SIZE)) -o $(RUN)/run.h5 -q --threads $(TRI_THREADS) \
	  --set grid.g.file=$(OUT)/triaxial/grid.h5 --set protocol.library=$(OUT)/triaxial/clumps.h5 \
	  --set protocol.confining_stress=$(CONFINING)kPa --set protocol.cycles=$(CYCLES_$(SIZE)) --set protocol.seed=$(SEED) $(EXTRA) \
	  $(TRI_SET) --vtk $(RUN)/vtk
	$(BUILD)/postproc/postproc curves $(RUN)/run.h5 --x time --y triaxial.settlement -o $(RUN) -q
	$(BUILD)/postproc/postproc porosity $(RUN)/run.h5 --stage confine --radius $(TRI_RADIUS_$(SIZE)) -o $(RUN) -q
	$(BUILD)/postproc/postproc report $(RUN)/run.h5 -o $(RUN) -q

clean:
	rm -rf $(BUILD) $(OUT)
