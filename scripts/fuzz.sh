#!/usr/bin/env bash
# Fuzz the expert-rule reader, the rule-base reader and the checkpoint reader for a bounded
# time each, one after the other (not in CI).
#   scripts/fuzz.sh [SECONDS] [TARGET…]   (default 600 per target; all three targets)
# cargo-fuzz drives libFuzzer with AddressSanitizer, which needs `-Z` flags: on a stable
# toolchain RUSTC_BOOTSTRAP=1 allows them. The corpora start from the shipped files and from
# checkpoints of two short runs (Mountain car, and Pendulum with its random stream).
set -euo pipefail
seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(expert_rules rule_base checkpoint)
root="$(cd "$(dirname "$0")/.." && pwd)"
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
mkdir -p "$root/fuzz/corpus/expert_rules" "$root/fuzz/corpus/rule_base" "$root/fuzz/corpus/checkpoint"
cp "$root"/experts/mountain_car/*.rules "$root/fuzz/corpus/expert_rules/"
cp "$root"/experts/mountain_car/*.json "$root/fuzz/corpus/rule_base/"
if [ ! -e "$root/fuzz/corpus/checkpoint/mountain-car.json" ]; then
    seeds="$(mktemp -d)"
    (cd "$root" && cargo run -q -- train -q --max-episodes 2 --out "$seeds/mc" &&
        cargo run -q -- train -q --env gym-pendulum --max-episodes 1 --out "$seeds/pendulum")
    cp "$seeds/mc/checkpoint.json" "$root/fuzz/corpus/checkpoint/mountain-car.json"
    cp "$seeds/pendulum/checkpoint.json" "$root/fuzz/corpus/checkpoint/gym-pendulum.json"
    rm -rf "$seeds"
fi
cd "$root/fuzz"
for target in "${targets[@]}"; do
    RUSTC_BOOTSTRAP=1 cargo fuzz run "$target" "corpus/$target" -- -max_total_time="$seconds" -max_len=65536
done
