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
  libvtk9-dev catch2 libcli11-dev libtomlplusplus-dev libfmt-dev libnlopt-cxx-dev \
  gnuplot-nox xvfb xauth

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
STAMP := $(BUILD)/.deps-ok

.PHONY: deps configure build test demo bench clean rib-tension pullout

# Laboratory tests (docs/protocols.md). SIZE=small (default, minutes) or paper (seed dimensions).
SIZE      ?= small
GRID      ?= seed000-biaxial65
DIRECTION ?= MD CMD
STRESSES  ?= 12.5 25 50
PULL_THREADS ?= 1
PULL_SIZE_small = examples/03-pullout/scene.toml
PULL_SIZE_paper = examples/03-pullout/scene.toml --set protocol.length=300mm --set protocol.width=300mm \
  --set protocol.height=400mm --set protocol.d50=16.8mm --set protocol.cu=1.5 --set protocol.pull_distance=45mm
PULL_APERTURES_small = 2x2
PULL_APERTURES_paper = 4x4
RIB_SIZE_small = --set run.density_scaling=100
RIB_SIZE_paper = --set run.density_scaling=1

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
	$(BUILD)/bench/bench_solver_bodies 1

# The README's main job: the small pullout at 25 kPa, from the grid and the clumps to the figures.
demo: build
	$(MAKE) --no-print-directory pullout STRESSES=25 PULL_THREADS=$(JOBS)
	$(BUILD)/postproc/postproc roses $(OUT)/pullout/25kPa/run.h5 --contacts aggregate -o $(OUT)/pullout/25kPa -q
	@echo "demo: out/pullout/grid.png (the grid), out/pullout/25kPa/curve.png (pullout force against"
	@echo "      clamp displacement), roses and report.csv there, vtk/run.pvd for ParaView"

rib-tension: build
	@[ -n "$(RIB_SIZE_$(SIZE))" ] || { echo "SIZE must be small or paper, not '$(SIZE)'"; exit 2; }
	@mkdir -p $(OUT)/rib-tension
	$(BUILD)/gridgen/gridgen --preset $(GRID) --apertures 3x3 -o $(OUT)/rib-tension/grid.h5 \
	  --png $(OUT)/rib-tension/grid.png -q
	@for d in $(DIRECTION); do \
	  echo "rib-tension: $$d"; mkdir -p $(OUT)/rib-tension/$$d; \
	  $(BUILD)/solver/solver examples/02-rib-tension/scene.toml -o $(OUT)/rib-tension/$$d/run.h5 -q \
	    --set grid.g.file=$(OUT)/rib-tension/grid.h5 --set protocol.direction=$$d $(RIB_SIZE_$(SIZE)) --threads $(JOBS) && \
	  $(BUILD)/postproc/postproc curves $(OUT)/rib-tension/$$d/run.h5 --x tension.strain --y tension.force_per_rib \
	    -o $(OUT)/rib-tension/$$d -q && \
	  $(BUILD)/postproc/postproc report $(OUT)/rib-tension/$$d/run.h5 -o $(OUT)/rib-tension/$$d | grep -E "J2|J5|peak|strain_at" \
	  || exit 1; done

# Pullout at several normal stresses: independent runs, parallel under make -j.
pullout: $(foreach s,$(STRESSES),$(OUT)/pullout/$(s)kPa/report.csv)
	@examples/03-pullout/summary.sh $(OUT)/pullout $(STRESSES)

$(OUT)/pullout/inputs.stamp: | build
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
	  --set protocol.normal_stress=$*kPa --threads $(PULL_THREADS) --vtk $(OUT)/pullout/$*kPa/vtk
	$(BUILD)/postproc/postproc curves $(OUT)/pullout/$*kPa/run.h5 --x pullout.displacement --y pullout.force_per_m \
	  -o $(OUT)/pullout/$*kPa -q
	$(BUILD)/postproc/postproc report $(OUT)/pullout/$*kPa/run.h5 -o $(OUT)/pullout/$*kPa -q

clean:
	rm -rf $(BUILD) $(OUT)
