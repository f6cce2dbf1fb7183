#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan; Tests/Fuzz/CMakeLists.txt) into
# build/fuzz and fuzzes the glTF importer for a bounded time:  scripts/fuzz.sh [seconds]
# (default 60). It first replays the committed seed and hostile corpora once, then fuzzes a
# copy of the seed corpus, so the repository never grows. Any crash, hang (> 10 s per input),
# leak, memory blow-up (> 2 GiB RSS) or sanitizer report fails the script; the offending
# input is kept under build/fuzz/artifacts/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_TO_FUZZ="${1:-60}"
BUILD_DIR="${VISCACHE_FUZZ_BUILD_DIR:-$ROOT/build/fuzz}"
SEEDS="$ROOT/Tests/Fuzz/corpus/scene_importer"
HOSTILE="$ROOT/Tests/Data/gltf/hostile"
FUZZER="$BUILD_DIR/FuzzSceneImporter"

case "$SECONDS_TO_FUZZ" in
  ''|*[!0-9]*) echo "fuzz: the argument is the fuzzing time in whole seconds, got '$SECONDS_TO_FUZZ'" >&2; exit 2 ;;
esac

start=$(date +%s)
bash "$ROOT/scripts/install-deps.sh"
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -G Ninja -S "$ROOT/Tests/Fuzz" -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
cmake --build "$BUILD_DIR" -- -j "${VISCACHE_JOBS:-$(nproc)}"
built=$(date +%s)

# Symbolized stack traces in every report; a leak or UB report is a failure like a crash.
SYMBOLIZER="$(command -v llvm-symbolizer || command -v llvm-symbolizer-14 || true)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1${SYMBOLIZER:+:external_symbolizer_path=$SYMBOLIZER}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

ARTIFACTS="$BUILD_DIR/artifacts"
rm -rf "$ARTIFACTS"
mkdir -p "$ARTIFACTS"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
LIMITS=(-timeout=10 -rss_limit_mb=2048 -artifact_prefix="$ARTIFACTS/")

# Every committed file, once: a regression on a known input shows up before any fuzzing.
replay_log="$BUILD_DIR/replay.log"
if ! "$FUZZER" "${LIMITS[@]}" "$SEEDS"/* "$HOSTILE"/*.gl* >"$replay_log" 2>&1; then
  cat "$replay_log" >&2
  echo "fuzz: FAILED replaying the committed corpora (log: $replay_log)" >&2
  exit 1
fi
replayed=$(ls "$SEEDS"/* "$HOSTILE"/*.gl* | wc -l)

cp -r "$SEEDS" "$WORK/corpus"
seed_count=$(ls "$WORK/corpus" | wc -l)
fuzz_log="$BUILD_DIR/fuzz.log"
status=0
"$FUZZER" "${LIMITS[@]}" -max_total_time="$SECONDS_TO_FUZZ" -max_len=16384 -print_final_stats=1 \
  -dict="$ROOT/Tests/Fuzz/gltf.dict" "$WORK/corpus" 2>&1 | tee "$fuzz_log" || status=$?
end=$(date +%s)

execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$fuzz_log" | tail -1)
rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$fuzz_log" | tail -1)
coverage=$(grep -o 'cov: [0-9]*' "$fuzz_log" | tail -1 | cut -d' ' -f2)
corpus_count=$(ls "$WORK/corpus" | wc -l)
findings=$(ls "$ARTIFACTS" | wc -l)
echo "fuzz: FuzzSceneImporter ${SECONDS_TO_FUZZ}s: ${execs:-?} execs (${rate:-?}/s), coverage ${coverage:-?}," \
     "corpus ${seed_count} -> ${corpus_count} inputs, ${replayed} committed files replayed, ${findings} findings;" \
     "build $((built - start))s, total $((end - start))s"
if [ "$status" -ne 0 ] || [ "$findings" -ne 0 ]; then
  echo "fuzz: FAILED (libFuzzer exit $status); inputs in $ARTIFACTS, log $fuzz_log" >&2
  ls -l "$ARTIFACTS" >&2
  exit 1
fi
