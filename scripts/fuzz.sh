#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan; Tests/Fuzz/CMakeLists.txt) into build/fuzz
# and fuzzes the glTF importer, render-graph construction and the runner's command line.
#
#   scripts/fuzz.sh                        reproducible run (CI): the same inputs on every run
#   scripts/fuzz.sh --open-ended [seconds] exploration: a fresh random seed, time-bounded
#                                          (default 90 s, split 4:3:2 between the targets)
#
# Both first replay each target's committed corpora once (a regression on a known input shows
# up before any fuzzing). The reproducible run then executes a fixed number of inputs per
# target (-runs) from a fixed -seed, in one process (no -jobs or -workers), and prints the
# SHA-256 of the corpus it ends with: two runs of one commit execute the same inputs and end
# with the same hash, wherever the checkout lies. What that needs, and why (docs/DESIGN.md,
# "Sanitizers and fuzzing"):
#   - address-space randomization off (setarch -R), and the same environment, working directory
#     (the repository root) and argument strings on every machine (env -i, paths relative to the
#     root): the comparisons libFuzzer traces to steer its mutations see pointer values, and
#     stack addresses move with the size of the environment and the arguments;
#   - the targets open their files by paths relative to the root, and the compiler maps the
#     checkout's location out of the paths it embeds (Tests/Fuzz/CMakeLists.txt);
#   - -detect_leaks=0: libFuzzer's per-input leak check re-runs an input whenever the driver's
#     threads allocated more than they freed during it, which is a matter of timing; leaks are
#     still found by LeakSanitizer at exit (ASAN_OPTIONS detect_leaks=1), which fails the run;
#   - fresh, empty Mesa and SPIR-V shader caches, so warm caches take no other code paths;
#   - for the render-graph target, no comparison hints (-use_cmp=0 -use_memmem=0): the operands
#     it compares include pointers into the driver's memory, which differ from one checkout
#     folder to another; its dictionary carries the keywords instead;
#   - -reload=0: nothing is read back from the corpus folder while fuzzing.
# Any crash, hang (an input over the per-input limit), leak, memory blow-up (> 2 GiB RSS) or
# sanitizer report fails the script; the offending input is kept under build/fuzz/artifacts/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${VISCACHE_FUZZ_BUILD_DIR:-$ROOT/build/fuzz}"
FUZZ="$ROOT/Tests/Fuzz"

MODE=reproducible
SECONDS_TO_FUZZ=90
case "${1:-}" in
  "") ;;
  --open-ended)
    MODE=open-ended
    SECONDS_TO_FUZZ="${2:-90}"
    case "$SECONDS_TO_FUZZ" in
      ''|*[!0-9]*) echo "fuzz: --open-ended takes the fuzzing time in whole seconds, got '$SECONDS_TO_FUZZ'" >&2; exit 2 ;;
    esac ;;
  *) echo "fuzz: usage: scripts/fuzz.sh [--open-ended [seconds]]; got '$*'" >&2; exit 2 ;;
esac

# Per target: committed corpus, -max_len, dictionary, and for the reproducible run the number
# of inputs and the seed. The run counts give about 20, 17 and 8 s on the 2-core CI machine
# (docs/USAGE.md has the measured times); the seeds are arbitrary and fixed.
IMPORTER_RUNS=100000 IMPORTER_SEED=1001
GRAPH_RUNS=20000 GRAPH_SEED=2002
COMMAND_LINE_RUNS=200000 COMMAND_LINE_SEED=3003
IMAGE_RUNS=100000 IMAGE_SEED=4004
# Per-input limit, from times measured under ASan + lavapipe on the 2-core machine: the slowest
# committed input takes 0.35 s (the importer's 10,000-node chain; a render-graph program whose
# first execute JIT-compiles its shaders cold takes 0.25 s), and none of the 320,000 inputs of a
# reproducible run reaches 1 s (-report_slow_units=1 counts those): 10 s is 30 times the
# slowest, so only a real hang reaches it, even on a loaded machine.
PER_INPUT_SECONDS=10

start=$(date +%s)
bash "$ROOT/scripts/install-deps.sh"
# A build folder configured before the targets needed C (MikkTSpace) has no clang for it.
if [ -f "$BUILD_DIR/CMakeCache.txt" ] && ! grep -q '^CMAKE_C_COMPILER:.*clang' "$BUILD_DIR/CMakeCache.txt"; then
  rm -rf "$BUILD_DIR"
fi
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -G Ninja -S "$FUZZ" -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
cmake --build "$BUILD_DIR" -- -j "${VISCACHE_JOBS:-$(nproc)}"
built=$(date +%s)

# abort_on_error: libFuzzer records a sanitizer report as a crash and keeps the input.
source "$ROOT/scripts/sanitizer-env.sh" abort_on_error=1
LIMITS=(-timeout="$PER_INPUT_SECONDS" -rss_limit_mb=2048)
rm -rf "$BUILD_DIR/artifacts"
# Everything below runs in the repository root and names files relative to it.
cd "$ROOT"
BUILD_REL="$(realpath --relative-to="$ROOT" "$BUILD_DIR")"
WORK="$BUILD_REL/work"
rm -rf "$WORK"
mkdir -p "$WORK"
trap 'rm -rf "$ROOT/$WORK"' EXIT
if [ "$MODE" = reproducible ]; then
  setarch -R true 2>/dev/null ||
    { echo "fuzz: 'setarch -R' (util-linux) cannot turn off address-space randomization here; a reproducible run needs it" >&2; exit 1; }
fi

# fuzzer_command NAME: the command that runs target NAME's fuzzing. Reproducible: only these
# variables, with the same values on every machine (the suppressions file relative), and no
# address-space randomization.
fuzzer_command() {
  local caches="$WORK/$1.caches"
  if [ "$MODE" = reproducible ]; then
    FUZZER_COMMAND=(env -i PATH=/usr/bin:/bin LC_ALL=C "ASAN_OPTIONS=$ASAN_OPTIONS"
      "LSAN_OPTIONS=suppressions=Tests/Sanitizers/lsan.supp:print_suppressions=0" "UBSAN_OPTIONS=$UBSAN_OPTIONS"
      "MESA_SHADER_CACHE_DIR=$caches/mesa" "VISCACHE_SHADER_CACHE_DIR=$caches/spirv" setarch -R)
  else
    FUZZER_COMMAND=(env "MESA_SHADER_CACHE_DIR=$caches/mesa" "VISCACHE_SHADER_CACHE_DIR=$caches/spirv")
  fi
}

corpus_hash() { (cd "$1" && sha256sum -- * | sort | sha256sum | cut -c1-16); }

# fuzz_target NAME SEED_DIR MAX_LEN DICT RUNS SEED SECONDS COMPARISON_HINTS [EXTRA_REPLAY_FILES...]
# COMPARISON_HINTS on|off: whether a reproducible run lets libFuzzer steer mutations by the
# operands of traced comparisons (-use_cmp, -use_memmem).
fuzz_target() {
  local name="$1" seeds="$2" max_len="$3" dict="$4" runs="$5" seed="$6" seconds="$7" hints="$8"
  shift 8
  local fuzzer="$BUILD_REL/$name" artifacts="$BUILD_REL/artifacts/$name"
  local replay_log="$BUILD_REL/$name.replay.log" fuzz_log="$BUILD_REL/$name.fuzz.log"
  mkdir -p "$artifacts" "$WORK/$name.caches/mesa" "$WORK/$name.caches/spirv"
  local limits=("${LIMITS[@]}" -artifact_prefix="$artifacts/")

  # Every committed file, once.
  if ! "$fuzzer" "${limits[@]}" "$seeds"/* "$@" >"$replay_log" 2>&1; then
    cat "$replay_log" >&2
    echo "fuzz: $name FAILED replaying the committed corpora (log: $replay_log)" >&2
    exit 1
  fi
  local replayed=$(( $(ls "$seeds" | wc -l) + $# ))
  local slowest_replay
  slowest_replay=$(sed -n 's/.*Executed .* in \([0-9]*\) ms$/\1/p' "$replay_log" | sort -n | tail -1)

  cp -r "$seeds" "$WORK/$name"
  local seed_count=$(ls "$WORK/$name" | wc -l) status=0 target_start=$(date +%s)
  local budget=()
  if [ "$MODE" = reproducible ]; then
    budget=(-runs="$runs" -seed="$seed" -reload=0 -detect_leaks=0)
    if [ "$hints" = off ]; then budget+=(-use_cmp=0 -use_memmem=0); fi
  else
    budget=(-max_total_time="$seconds")
  fi
  fuzzer_command "$name"
  "${FUZZER_COMMAND[@]}" "$fuzzer" "${limits[@]}" "${budget[@]}" -max_len="$max_len" -print_final_stats=1 \
    -report_slow_units=1 -dict="$dict" "$WORK/$name" >"$fuzz_log" 2>&1 || status=$?
  local execs rate coverage features findings slow
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$fuzz_log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$fuzz_log" | tail -1)
  coverage=$(grep -o 'cov: [0-9]*' "$fuzz_log" | tail -1 | cut -d' ' -f2 || true)
  features=$(grep -o 'ft: [0-9]*' "$fuzz_log" | tail -1 | cut -d' ' -f2 || true)
  slow=$(grep -c 'Slowest unit' "$fuzz_log" || true)
  findings=$(ls "$artifacts" | wc -l)
  local seed_used
  seed_used=$(sed -n 's/^INFO: Seed: //p' "$fuzz_log" | head -1)
  echo "fuzz: $name ($MODE, seed ${seed_used:-?}): ${execs:-?} inputs (${rate:-?}/s), coverage ${coverage:-?},"\
" features ${features:-?}, corpus ${seed_count} -> $(ls "$WORK/$name" | wc -l) inputs (sha256 $(corpus_hash "$WORK/$name")),"\
" ${replayed} committed files replayed (slowest ${slowest_replay:-?} ms), ${slow} inputs over 1 s,"\
" ${findings} findings, $(( $(date +%s) - target_start ))s"
  if [ "$status" -ne 0 ] || [ "$findings" -ne 0 ]; then
    tail -n 60 "$fuzz_log" >&2
    echo "fuzz: $name FAILED (libFuzzer exit $status); inputs in $artifacts, log $fuzz_log" >&2
    ls -l "$artifacts" >&2
    exit 1
  fi
}

# Open-ended: 4:3:2:2; the importer parses the most hostile bytes; the graph target is the slowest
# per input (it records and submits lavapipe work); the command line saturates quickly, and so do
# the image decoders' headers.
importer_seconds=$(( SECONDS_TO_FUZZ * 4 / 11 ))
graph_seconds=$(( SECONDS_TO_FUZZ * 3 / 11 ))
image_seconds=$(( SECONDS_TO_FUZZ * 2 / 11 ))
command_line_seconds=$(( SECONDS_TO_FUZZ - importer_seconds - graph_seconds - image_seconds ))
FUZZ_REL=Tests/Fuzz
fuzz_target FuzzSceneImporter "$FUZZ_REL/corpus/scene_importer" 16384 "$FUZZ_REL/gltf.dict" \
  "$IMPORTER_RUNS" "$IMPORTER_SEED" "$importer_seconds" on Tests/Data/gltf/hostile/*.gl*
fuzz_target FuzzRenderGraph "$FUZZ_REL/corpus/render_graph" 4096 "$FUZZ_REL/render_graph.dict" \
  "$GRAPH_RUNS" "$GRAPH_SEED" "$graph_seconds" off
fuzz_target FuzzMogwaiCommandLine "$FUZZ_REL/corpus/mogwai_command_line" 1024 "$FUZZ_REL/mogwai_command_line.dict" \
  "$COMMAND_LINE_RUNS" "$COMMAND_LINE_SEED" "$command_line_seconds" on
fuzz_target FuzzImageDecoder "$FUZZ_REL/corpus/image_decoder" 4096 "$FUZZ_REL/image.dict" \
  "$IMAGE_RUNS" "$IMAGE_SEED" "$image_seconds" on

end=$(date +%s)
echo "fuzz: all targets clean ($MODE): build $((built - start))s, total $((end - start))s"
