# The two Quick-start commands. Each installs missing Debian packages,
# configures and builds in Release, then runs.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)

.PHONY: deps deps-demo deps-bench build test demo bench format clean

# scripts/install_deps.sh installs per profile: demo (build + demo), bench, test (everything).
deps:
	bash scripts/install_deps.sh test

deps-demo:
	bash scripts/install_deps.sh demo

deps-bench:
	bash scripts/install_deps.sh bench

build: deps-demo
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Tests configure with PRONK_REQUIRE_ALL_TESTS=ON: a missing test dependency fails the configure
# step instead of leaving a green suite with tests silently absent (docs/testing.md).
test: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release -DPRONK_REQUIRE_ALL_TESTS=ON
	cmake --build $(BUILD_DIR) -j $(JOBS)
	bash scripts/run_tests.sh $(BUILD_DIR)

demo: build
	bash scripts/demo.sh $(BUILD_DIR)

bench: deps-bench build
	bash scripts/bench.sh $(BUILD_DIR)

format:
	find common services planner sim learner hw_bridge tools tests -name '*.cpp' -o -name '*.hpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR)
