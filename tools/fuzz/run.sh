#!/usr/bin/env bash
# Coverage-guided fuzzing of the parsers on the stable toolchain (libFuzzer through the
# libfuzzer-sys crate, coverage from LLVM's SanitizerCoverage pass; no nightly, no cargo-fuzz).
#
#   tools/fuzz/run.sh [seconds-per-target] [target ...]
#
# Targets (fuzz/fuzz_targets/, what each input exercises: fuzz/entry.rs): osim, storage,
# external_loads, json_request. Default: 60 s each, all four, one after the other.
#
# Nothing is written into the checkout: the build goes to $CARGO_TARGET_DIR/fuzz (default
# target/fuzz), the growing corpus and any crash to $FUZZ_WORK (default target/fuzz-work),
# seeded from the committed fuzz/corpus/<target>/ and fuzz/regressions/<target>/. A crash,
# hang (> 10 s for one input) or allocation above 512 MB ends that target's run: the script
# prints the reproducer's path and exits 1. To keep a finding, minimise it
# (`<binary> -minimize_crash=1 -runs=10000 <file>`), fix the parser, and commit the file under
# fuzz/regressions/<target>/: tests/fuzz_corpus.rs replays every committed file on `cargo test`.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
secs="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(osim storage external_loads json_request)

host="$(rustc -vV | sed -n 's/^host: //p')"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}/fuzz"
work="${FUZZ_WORK:-$root/target/fuzz-work}"
# The flags cargo-fuzz passes (without -Zsanitizer, which needs nightly: the parsers are safe
# Rust, so what the fuzzer looks for is panics, overflows, hangs and huge allocations).
# --target makes cargo keep these flags away from build scripts and proc macros.
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing -Cdebug-assertions -Coverflow-checks"

(cd "$root/fuzz" && cargo build --release --target "$host" --bins)
bin="$CARGO_TARGET_DIR/$host/release"

status=0
for t in "${targets[@]}"; do
  mkdir -p "$work/corpus/$t" "$work/artifacts/$t"
  log="$work/$t.log"
  seeds=("$root/fuzz/corpus/$t")
  [ -d "$root/fuzz/regressions/$t" ] && seeds+=("$root/fuzz/regressions/$t")
  echo "== $t: ${secs}s (log: $log)"
  # The first corpus directory is the one libFuzzer adds new inputs to: the work copy.
  if "$bin/$t" "$work/corpus/$t" "${seeds[@]}" \
      -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$work/artifacts/$t/" \
      >"$log" 2>&1; then
    grep -E '^Done [0-9]+ runs|stat::number_of_executed_units|stat::peak_rss_mb' "$log" || true
    echo "   corpus: $(find "$work/corpus/$t" -type f | wc -l) inputs"
  else
    status=1
    echo "   FOUND a failure:"
    grep -E 'ERROR: libFuzzer|panicked at|SUMMARY|Test unit written to|==ERROR' "$log" | head -20 || true
  fi
done
exit "$status"
