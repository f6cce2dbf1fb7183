#!/usr/bin/env bash
# The sanitizer configuration: configures the `asan` preset (gcc, AddressSanitizer with leak
# checking + UndefinedBehaviorSanitizer, -O1, asserts on) into build/asan, builds it, and runs
# the CTest suite under it:  scripts/test-sanitizers.sh [extra ctest arguments]
#
# What runs: the CTest suite. Every CPU test (Unit.*, Graph.*), every GPU test on lavapipe
# except the long statistical ones (STATISTICAL_TESTS below: hundreds of frames each to
# measure bias, run once in the release stage; the same code paths run here in the shorter
# ReSTIRDI and VisCache pipeline tests), and the Python and image tests (python3 is not
# instrumented; Tests/CMakeLists.txt preloads the sanitizer runtimes into them) except
# Python.soak_short: its criterion is resident-memory growth after warm-up, which under ASan
# measures the quarantine of freed blocks (+625 MiB over 270 frames), not the program; the
# leak check at exit stands in for it here. Python.test_falcor_rtxdi_agreement is statistical
# (nine 64-frame runs compared across seeds) and runs once, in the release stage;
# Python.test_falcor_rtxdi runs the same passes here.
# Any report fails the test that produced it: UB aborts (-fno-sanitize-recover), ASan stops at
# the first error, and LeakSanitizer fails the process at exit. Tests/Sanitizers/lsan.supp
# suppresses leaks of third-party code only (Mesa, LLVM, Python, numpy, kiwisolver,
# pybind11's registry); a leak allocated by our code is reported.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${VISCACHE_ASAN_BUILD_DIR:-$ROOT/build/asan}"

start=$(date +%s)
bash "$ROOT/scripts/install-deps.sh"
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake --preset asan -S "$ROOT" -B "$BUILD_DIR"
fi
cmake --build "$BUILD_DIR" -- -j "${VISCACHE_JOBS:-$(nproc)}"
built=$(date +%s)

# strict_init_order: static initialisers that read another library's globals before it is
# initialised are reported.
source "$ROOT/scripts/sanitizer-env.sh" strict_init_order=1
CTEST=(ctest --test-dir "$BUILD_DIR" --output-on-failure -j "${VISCACHE_TEST_JOBS:-2}")
PYTHON_TESTS='^(Python|Image)\.'
STATISTICAL_TESTS='^GPU\.(ReSTIRDIConvergence(Bias)?Test\.|Pipelines/ReSTIRDIStaticConvergenceTest\.|Shipped/ReSTIRDIConfigurationTest\.|Scenes/VisCachePipelineUnbiasedTest\.|ClosedFormLightTest\.|Pipelines/ScaleSweepTest\.|ReSTIRDITest\.ReuseConvergesToTheReferenceImageMean$)'
# Native executables first, with full allocation stacks.
"${CTEST[@]}" -E "$PYTHON_TESTS|$STATISTICAL_TESTS" "$@"
# Then everything that runs in python3 (and the runners it starts): stacks 3 frames deep, so
# that the suppressions for the interpreter's own leaks cannot hide ours (lsan.supp says why).
ASAN_OPTIONS="$ASAN_OPTIONS:malloc_context_size=3" "${CTEST[@]}" -R "$PYTHON_TESTS" -E '^Python\.(soak_short|test_falcor_rtxdi_agreement)$' "$@"
end=$(date +%s)
echo "test-sanitizers: build $((built - start))s, tests $((end - built))s, total $((end - start))s"
