#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan; Tests/Fuzz/CMakeLists.txt) into
# build/fuzz and fuzzes each for a share of a bounded time:  scripts/fuzz.sh [seconds]
# (default 90, split 4:3:2 between the glTF importer, render-graph construction and the
# runner's command line). Each target first replays its committed corpora once, then fuzzes a
# copy of its seed corpus, so the repository never grows. Any crash, hang (> 10 s per input),
# leak, memory blow-up (> 2 GiB RSS) or sanitizer report fails the script; the offending input
# is kept under build/fuzz/artifacts/<target>/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_TO_FUZZ="${1:-90}"
BUILD_DIR="${VISCACHE_FUZZ_BUILD_DIR:-$ROOT/build/fuzz}"
FUZZ="$ROOT/Tests/Fuzz"

case "$SECONDS_TO_FUZZ" in
  ''|*[!0-9]*) echo "fuzz: the argument is the fuzzing time in whole seconds, got '$SECONDS_TO_FUZZ'" >&2; exit 2 ;;
esac

start=$(date +%s)
bash "$ROOT/scripts/install-deps.sh"
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -G Ninja -S "$FUZZ" -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
cmake --build "$BUILD_DIR" -- -j "${VISCACHE_JOBS:-$(nproc)}"
built=$(date +%s)

# abort_on_error: libFuzzer records a sanitizer report as a crash and keeps the input.
source "$ROOT/scripts/sanitizer-env.sh" abort_on_error=1
LIMITS=(-timeout=10 -rss_limit_mb=2048)
rm -rf "$BUILD_DIR/artifacts"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
summaries=()

# fuzz_target NAME SECONDS SEED_DIR MAX_LEN DICT [EXTRA_REPLAY_FILES...]
fuzz_target() {
  local name="$1" seconds="$2" seeds="$3" max_len="$4" dict="$5"
  shift 5
  local fuzzer="$BUILD_DIR/$name" artifacts="$BUILD_DIR/artifacts/$name"
  local replay_log="$BUILD_DIR/$name.replay.log" fuzz_log="$BUILD_DIR/$name.fuzz.log"
  mkdir -p "$artifacts"
  local limits=("${LIMITS[@]}" -artifact_prefix="$artifacts/")

  # Every committed file, once: a regression on a known input shows up before any fuzzing.
  if ! "$fuzzer" "${limits[@]}" "$seeds"/* "$@" >"$replay_log" 2>&1; then
    cat "$replay_log" >&2
    echo "fuzz: $name FAILED replaying the committed corpora (log: $replay_log)" >&2
    exit 1
  fi
  local replayed=$(( $(ls "$seeds" | wc -l) + $# ))

  cp -r "$seeds" "$WORK/$name"
  local seed_count=$(ls "$WORK/$name" | wc -l) status=0 target_start=$(date +%s)
  "$fuzzer" "${limits[@]}" -max_total_time="$seconds" -max_len="$max_len" -print_final_stats=1 \
    -dict="$dict" "$WORK/$name" >"$fuzz_log" 2>&1 || status=$?
  local execs rate coverage findings
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$fuzz_log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$fuzz_log" | tail -1)
  coverage=$(grep -o 'cov: [0-9]*' "$fuzz_log" | tail -1 | cut -d' ' -f2 || true)
  findings=$(ls "$artifacts" | wc -l)
  summaries+=("fuzz: $name ${seconds}s: ${execs:-?} execs (${rate:-?}/s), coverage ${coverage:-?},"\
" corpus ${seed_count} -> $(ls "$WORK/$name" | wc -l) inputs, ${replayed} committed files replayed,"\
" ${findings} findings, $(( $(date +%s) - target_start ))s")
  echo "${summaries[-1]}"
  if [ "$status" -ne 0 ] || [ "$findings" -ne 0 ]; then
    tail -n 60 "$fuzz_log" >&2
    echo "fuzz: $name FAILED (libFuzzer exit $status); inputs in $artifacts, log $fuzz_log" >&2
    ls -l "$artifacts" >&2
    exit 1
  fi
}

# 4:3:2: the importer parses the most hostile bytes; the graph target is the slowest per input
# (it records and submits lavapipe work); the command line is small and saturates quickly.
importer_seconds=$(( SECONDS_TO_FUZZ * 4 / 9 ))
graph_seconds=$(( SECONDS_TO_FUZZ * 3 / 9 ))
command_line_seconds=$(( SECONDS_TO_FUZZ - importer_seconds - graph_seconds ))
fuzz_target FuzzSceneImporter "$importer_seconds" "$FUZZ/corpus/scene_importer" 16384 "$FUZZ/gltf.dict" \
  "$ROOT"/Tests/Data/gltf/hostile/*.gl*
fuzz_target FuzzRenderGraph "$graph_seconds" "$FUZZ/corpus/render_graph" 4096 "$FUZZ/render_graph.dict"
fuzz_target FuzzMogwaiCommandLine "$command_line_seconds" "$FUZZ/corpus/mogwai_command_line" 1024 \
  "$FUZZ/mogwai_command_line.dict"

end=$(date +%s)
echo "fuzz: all targets clean: build $((built - start))s, total $((end - start))s"
