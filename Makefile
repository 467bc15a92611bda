# What a user types. Every target installs missing Debian packages first (scripts/install-deps.sh).
.PHONY: all deps build studio test demo bench asan fuzz format clean maya-module blender-addon

JOBS ?= $(shell nproc)
FUZZ_SECONDS ?= 30

all: build

deps:
	@./scripts/install-deps.sh

build: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)
	@echo "built: build/bin/wiresculpt"

# WireSculpt Studio (docs/studio.md): build/bin/wiresculpt-studio. `make build` builds it too when
# the GL packages are installed.
studio: deps
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS) --target wiresculpt_studio
	@echo "built: build/bin/wiresculpt-studio (start it with: build/bin/wiresculpt-studio data/models/spot.obj)"

test: build
	@ctest --preset release -j $(JOBS)

# The Maya module (docs/maya.md): build/wiresculpt-maya.zip, staged in build/maya-module/.
# MAYA_WITH_BINARY=1 copies build/bin/wiresculpt into the module's bin/.
maya-module: build
	@/usr/bin/python3 maya/make_module.py --binary build/bin/wiresculpt \
		--out build/wiresculpt-maya.zip $(if $(MAYA_WITH_BINARY),--with-binary)

# The Blender add-on (docs/blender.md): build/wiresculpt-blender.zip, staged in build/blender-addon/.
# BLENDER_WITH_BINARY=1 copies build/bin/wiresculpt into the add-on, where it is found.
blender-addon: build
	@/usr/bin/python3 blender/make_addon.py --binary build/bin/wiresculpt \
		--out build/wiresculpt-blender.zip $(if $(BLENDER_WITH_BINARY),--with-binary)

demo: build
	@./scripts/demo.sh

bench: build
	@cmake --build --preset release --target benchmarks -j $(JOBS)
	@./scripts/bench.sh

asan: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	@ctest --preset asan -j $(JOBS)

fuzz: deps
	@cmake --preset fuzz >/dev/null
	@cmake --build --preset fuzz --target fuzzers -j $(JOBS)
	@./scripts/fuzz.sh $(FUZZ_SECONDS)

format:
	@find src apps tests bench fuzz -name '*.h' -o -name '*.cpp' | xargs clang-format -i

clean:
	@rm -rf build build-debug build-asan build-fuzz
