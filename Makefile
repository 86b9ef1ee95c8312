# The two README commands: `make demo` (install, build, run the default example) and `make test`.
BUILD   ?= build/release
JOBS    ?= $(shell nproc)
MATERIA := $(BUILD)/materia
PREFIX  ?= /usr/local
DEMO    ?= examples/04_dam_break/scene.toml
# The compiler: empty = CMake's default (g++ on Debian, that of the verification results).
# clang++ (`make CXX_COMPILER=clang++ BUILD=build/clang`) against g++: docs/performance.md#compilers.
CXX_COMPILER ?=

.PHONY: deps configure build app demo test verify asan asan-fuzz install format clean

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

# The bad-input corpus and the mutation fuzzer (tests/integration/fuzz_test.py; the fast tier runs
# them on the release build) under AddressSanitizer + UndefinedBehaviorSanitizer. Only the materia
# executable is built (at -O1, in build/asan): about 35 minutes on 2 cores the first time. After an
# interrupted `make asan`, remove build/asan: objects finished before the interruption may lack
# their header dependencies and stay stale (a sanitizer then reports the mismatched layouts).
ASAN_BUILD ?= build/asan
FUZZ_RUNS  ?= 300

asan: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
	  -DMATERIA_SANITIZE=ON -DMATERIA_TESTS=OFF $(if $(CXX_COMPILER),-DCMAKE_CXX_COMPILER=$(CXX_COMPILER)) >/dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS) --target materia

asan-fuzz: asan
	ASAN_OPTIONS=detect_leaks=1:exitcode=86 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=87 \
	  OMP_NUM_THREADS=1 /usr/bin/python3 tests/integration/fuzz_test.py $(ASAN_BUILD)/materia all --runs $(FUZZ_RUNS) \
	  --time-limit 1200 --sanitized

install: app
	cmake --install $(BUILD) --prefix $(PREFIX)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build
