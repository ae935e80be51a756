#!/usr/bin/env bash
# Fuzz the expert-rule reader and the rule-base reader for a bounded time each (not in CI).
#   scripts/fuzz.sh [SECONDS]   (default 600 per target)
# cargo-fuzz drives libFuzzer with AddressSanitizer, which needs `-Z` flags: on a stable
# toolchain RUSTC_BOOTSTRAP=1 allows them. The corpora start from the shipped files.
set -euo pipefail
seconds="${1:-600}"
root="$(cd "$(dirname "$0")/.." && pwd)"
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
mkdir -p "$root/fuzz/corpus/expert_rules" "$root/fuzz/corpus/rule_base"
cp "$root"/experts/mountain_car/*.rules "$root/fuzz/corpus/expert_rules/"
cp "$root"/experts/mountain_car/*.json "$root/fuzz/corpus/rule_base/"
cd "$root/fuzz"
for target in expert_rules rule_base; do
    RUSTC_BOOTSTRAP=1 cargo fuzz run "$target" "corpus/$target" -- -max_total_time="$seconds" -max_len=65536
done
