# The two README commands: `make demo` (install, build, run the default example) and `make test`.
BUILD   ?= build/release
JOBS    ?= $(shell nproc)
MATERIA := $(BUILD)/materia
PREFIX  ?= /usr/local
DEMO    ?= examples/04_dam_break/scene.toml
# The compiler: empty = CMake's default (g++ on Debian, that of the verification results).
# clang++ (`make CXX_COMPILER=clang++ BUILD=build/clang`) against g++: docs/performance.md#compilers.
CXX_COMPILER ?=

.PHONY: deps configure build app demo test verify install format clean

deps:
	@bash tools/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(if $(CXX_COMPILER),-DCMAKE_CXX_COMPILER=$(CXX_COMPILER)) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

app: configure
	@cmake --build $(BUILD) -j $(JOBS) --target materia

demo: app
	$(MATERIA) run $(DEMO) --output out/demo --overwrite
	@echo ""
	@echo "Output: out/demo  (open out/demo/particles.pvd in ParaView: File > Open, then Apply)"
	@echo "Energies: out/demo/energy.csv; run facts: out/demo/run.json"

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE verify_full

verify: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L verify_full; status=$$?; \
	  /usr/bin/python3 $(CURDIR)/verification/summary.py --results $(CURDIR)/$(BUILD)/verification; exit $$status

install: app
	cmake --install $(BUILD) --prefix $(PREFIX)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build
