# inkmat — the two commands of a fresh machine are `make demo` and `make test`.
BUILD      ?= build
BUILD_ASAN ?= build-asan
BUILD_FUZZ ?= build-fuzz
FUZZ_SECONDS ?= 30
JOBS       ?= $(shell nproc)
DEMO_OUT   ?= out/demo

PREFIX     ?= /usr/local

.PHONY: deps build demo test test-asan fuzz fuzz-run bench gallery clean install package python

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DINKMAT_BUILD_TESTS=ON -DINKMAT_BUILD_BENCH=ON >/dev/null
	@cmake --build $(BUILD) -j $(JOBS) -- --no-print-directory

demo: build
	@rm -rf $(DEMO_OUT) && mkdir -p $(DEMO_OUT)
	@./$(BUILD)/inkmat photoreal --default -o $(DEMO_OUT)/photoreal.png
	@./$(BUILD)/inkmat gbuffer --default --out $(DEMO_OUT)/gbuffer
	@./$(BUILD)/inkmat analyze -q --default --out $(DEMO_OUT)/abstraction
	@./$(BUILD)/inkmat render -q --default --resolution 1024 -o $(DEMO_OUT)/stipple.svg --png $(DEMO_OUT)/stipple.png --pdf $(DEMO_OUT)/stipple.pdf >/dev/null
	@./$(BUILD)/inkmat render -q --default --resolution 1024 --style hatch -o $(DEMO_OUT)/hatch.svg --png $(DEMO_OUT)/hatch.png --pdf $(DEMO_OUT)/hatch.pdf --gcode $(DEMO_OUT)/hatch.gcode --hpgl $(DEMO_OUT)/hatch.hpgl --debug-dir $(DEMO_OUT)/hatch-stages >/dev/null
	@echo ""
	@echo "demo: photoreal image  $(DEMO_OUT)/photoreal.png"
	@echo "demo: G-buffer + maps  $(DEMO_OUT)/gbuffer/ (mask, depth, uv, normals, tone, specular maps, material ids; .png and .exr)"
	@echo "demo: abstraction      $(DEMO_OUT)/abstraction/abstraction.json and its figures (fig4_*.png ... fig8_*.png)"
	@echo "demo: stipple drawing  $(DEMO_OUT)/stipple.svg (layers for plotters), stipple.png, stipple.pdf"
	@echo "demo: hatch drawing    $(DEMO_OUT)/hatch.svg, hatch.png, hatch.pdf; the engine's stages in $(DEMO_OUT)/hatch-stages/"
	@echo "demo: pen plotters     $(DEMO_OUT)/hatch.gcode (GRBL) and hatch.hpgl (HP 7475A), in plotting order"

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@$(MAKE) --no-print-directory test-asan
	@$(MAKE) --no-print-directory fuzz-run

# The same suite under AddressSanitizer + UndefinedBehaviorSanitizer. -O1 -g1 (line tables:
# reports keep file and line) compiles in half the time of -O2 -g, which with both sanitizers
# took 8x the release build's time per file.
test-asan: deps
	@cmake -S . -B $(BUILD_ASAN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
	       -DINKMAT_SANITIZE=ON -DINKMAT_BUILD_BENCH=OFF >/dev/null
	@cmake --build $(BUILD_ASAN) -j $(JOBS) -- --no-print-directory
	@cd $(BUILD_ASAN) && INKMAT_SANITIZED=1 ctest --output-on-failure -j $(JOBS)

# The libFuzzer targets (tests/fuzz/README.md), built with clang and instrumented throughout;
# fuzz-run runs each for FUZZ_SECONDS over its seed corpus (make test: 30 s each).
fuzz: deps
	@cmake -S . -B $(BUILD_FUZZ) -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	       -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DINKMAT_FUZZ=ON -DINKMAT_BUILD_TESTS=OFF -DINKMAT_BUILD_BENCH=OFF >/dev/null
	@cmake --build $(BUILD_FUZZ) -j $(JOBS) --target fuzz_targets -- --no-print-directory

fuzz-run: fuzz
	@bash tests/fuzz/run.sh $(BUILD_FUZZ) $(FUZZ_SECONDS)

bench: build
	@./$(BUILD)/inkmat_bench --benchmark_min_time=1
	@echo ""
	@echo "inkmat render of the default scene at 1024x1024 (stipples, then hatching), with its peak memory:"
	@./$(BUILD)/inkmat render -q --default --resolution 1024 -o /tmp/inkmat-bench.svg --png /tmp/inkmat-bench.png --timings >/dev/null
	@./$(BUILD)/inkmat render -q --default --resolution 1024 --style hatch -o /tmp/inkmat-bench.svg --png /tmp/inkmat-bench.png --timings >/dev/null
	@./$(BUILD)/inkmat eval
	@echo ""
	@echo "inkmat render of the default scene by view size (issue 16's goals: <= 48 bytes a pixel at 4096², <= 6 s there; 8192² within 4 GiB):"
	@bash bench/view_sizes.sh ./$(BUILD)/inkmat
	@echo ""
	@echo "inkmat gallery: every built-in material and the figure pages at 512x512 (issue 5's goal: <= 60 s):"
	@rm -rf /tmp/inkmat-bench-gallery && /usr/bin/time -f "gallery: %e s wall, %U s user, %M KB peak" ./$(BUILD)/inkmat gallery -q --out /tmp/inkmat-bench-gallery

# Every built-in material and the paper's figures as a web page (docs/BENCHMARKS.md times it);
# Fig. 11 adds the real light probes when ../shared/data is beside the clone.
GALLERY_OUT ?= out/gallery
ENVMAPS     ?= ../shared/data/envmaps
gallery: build
	@./$(BUILD)/inkmat gallery --out $(GALLERY_OUT) $(if $(wildcard $(ENVMAPS)),--envmaps $(ENVMAPS))

# The installation (cmake/InkmatInstall.cmake): the header, libinkmat, inkmatConfig.cmake,
# inkmat.pc, the CLI and its helpers under PREFIX. The prefix is the build's own install prefix,
# so that a statically linked program finds the helpers there.
install: build
	@cmake -S . -B $(BUILD) -DCMAKE_INSTALL_PREFIX=$(PREFIX) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS) -- --no-print-directory
	@cmake --install $(BUILD) --prefix $(PREFIX)

# A Debian package of the installation under /usr (build/inkmat_VERSION_ARCH.deb).
package: build
	@cmake -S . -B $(BUILD) -DCMAKE_INSTALL_PREFIX=/usr >/dev/null
	@cmake --build $(BUILD) -j $(JOBS) -- --no-print-directory
	@cd $(BUILD) && cpack -G DEB
	@echo "package: $$(ls $(BUILD)/inkmat_*.deb)"

# The Python package in BUILD/python (python/README.md): PYTHONPATH=$(BUILD)/python.
python: build
	@cmake --build $(BUILD) -j $(JOBS) --target inkmat_python -- --no-print-directory
	@echo "python: PYTHONPATH=$(BUILD)/python /usr/bin/python3 -c 'import inkmat'"

clean:
	rm -rf $(BUILD) $(BUILD_ASAN) $(BUILD_FUZZ) out
