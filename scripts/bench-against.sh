#!/usr/bin/env bash
# Times this tree's master against the one of an earlier commit, side by side in one run on
# this machine:
#  - the criterion benchmark of the master's step (`cargo bench --bench master`), in both trees,
#    one after the other, twice each (old, new, old, new);
#  - the 10 h course-keeping run (A1-1, Jacobi, h = 0.1 s, 360,000 steps) through each release
#    binary, alternating, RUNS times each, with the median wall time.
# Usage: bash scripts/bench-against.sh REV [RUNS]   (e.g. REV = 323a481, RUNS = 7)
# Run it on a quiet machine: what else runs shows in the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
rev=${1:?usage: bench-against.sh REV [RUNS]}
runs=${2:-7}
root=$(pwd)
old=$(mktemp -d)
trap 'git -C "$root" worktree remove --force "$old" >/dev/null 2>&1 || true' EXIT
git worktree add --detach "$old" "$rev" >/dev/null

build() {
  (cd "$1" && cargo xtask package >/dev/null && cargo build --release --quiet)
}
echo "== building $rev and this tree (release)"
build "$old"
build "$root"

bench() {
  (cd "$1" && cargo bench --quiet --bench master -- --noplot 2>/dev/null \
    | grep -E "^(coupled|B6-2|[A-Za-z].*/)|time:" | sed "s/^/[$2] /")
}
echo "== cargo bench --bench master (old, new, old, new)"
for pass in 1 2; do
  bench "$old" "old $rev, pass $pass"
  bench "$root" "new, pass $pass"
done

ssd=experiments/a1-1/SystemStructure.ssd
long_run() {
  local binary=$1 dir=$2 out
  out=$(mktemp)
  local start end
  start=$(date +%s%N)
  (cd "$dir" && "$binary" run "$ssd" --algorithm jacobi --stop 36000 --step 0.1 \
    --output "$out" >/dev/null)
  end=$(date +%s%N)
  rm -f "$out"
  awk -v ns=$((end - start)) 'BEGIN { printf "%.3f", ns / 1e9 }'
}
echo "== the 10 h run, $runs times each, alternating"
old_times=()
new_times=()
for _ in $(seq "$runs"); do
  old_times+=("$(long_run "$old/target/release/ship-cosim" "$old")")
  new_times+=("$(long_run "$root/target/release/ship-cosim" "$root")")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
echo "old $rev: median $(median "${old_times[@]}") s of ${old_times[*]}"
echo "new:      median $(median "${new_times[@]}") s of ${new_times[*]}"
