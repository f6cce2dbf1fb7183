# Sourced by scripts/test-sanitizers.sh and scripts/fuzz.sh: the sanitizer runtime options they
# share. Symbolized stack traces in every report; leaks (LeakSanitizer at process exit) and UB
# fail like a crash; Tests/Sanitizers/lsan.supp suppresses third-party leaks only.
#   source scripts/sanitizer-env.sh [further ASAN_OPTIONS, colon separated]
_sanitizer_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
_symbolizer="$(command -v llvm-symbolizer || command -v llvm-symbolizer-14 || true)"
export ASAN_OPTIONS="detect_leaks=1:symbolize=1${_symbolizer:+:external_symbolizer_path=$_symbolizer}${1:+:$1}"
export LSAN_OPTIONS="suppressions=$_sanitizer_root/Tests/Sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
unset _sanitizer_root _symbolizer
