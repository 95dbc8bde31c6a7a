#!/usr/bin/env bash
# Sweep scaling (issue 16, docs/sweep.md): episodes/s of rftaxis_sweep_mpi on 1 and 2 ranks (one
# thread each) on the same spec in one run, the parallel efficiency (rate_2 / (2 rate_1)), and the
# peak memory (max RSS, /usr/bin/time -v) of a sweep and of one with 10x the episodes.
# The machine's load average is printed before and after: on a shared machine the efficiency is
# only meaningful when both are well below the core count.
# Usage: bench/sweep_scaling.sh BUILD_DIR [RUNS]   (RUNS per point of the timing sweep, default 40)
set -eu
build=$1 runs=${2:-40}
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpi=(mpirun --oversubscribe --mca btl self,tcp)
if [[ $(id -u) -eq 0 ]]; then mpi+=(--allow-run-as-root); export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
spec=$work/spec.yaml
make_spec() {  # make_spec RUNS: fdsa, spsa and chemotaxis on open_space (episodes differ several-fold)
  cat >"$1" <<YAML
scenario: $src/examples/open_space.yaml
set: {taxis.iterations: 40}
runs: $2
seed: 3
axes:
  - {key: taxis.algorithm, values: [fdsa, spsa, chemotaxis]}
  - {key: radio.noise_sigma_db, values: [1, 3]}
YAML
}
make_spec "$spec" "$runs"
episodes=$((6 * runs))
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
rate() {  # rate NP: episodes/s
  local t0 t1
  rm -rf "$work/out$1"
  t0=$(date +%s.%N)
  "${mpi[@]}" -np "$1" "$build/apps/mpi/rftaxis_sweep_mpi" "$spec" --out "$work/out$1" --quiet --no-figures
  t1=$(date +%s.%N)
  awk -v n="$episodes" -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", n / (b - a) }'
}
r1=$(rate 1)
r2=$(rate 2)
cmp -s "$work/out1/episodes.csv" "$work/out2/episodes.csv" && same=identical || same=DIFFERENT
echo "episodes: $episodes (6 points x $runs)"
echo "1 rank:  $r1 episodes/s"
echo "2 ranks: $r2 episodes/s   (results $same)"
awk -v a="$r1" -v b="$r2" 'BEGIN { printf "efficiency at 2 ranks: %.2f\n", b / (2 * a) }'
echo "load average after:  $(cut -d' ' -f1-3 /proc/loadavg)"
# Memory against the number of episodes: the same grid with RUNS_M and 10 RUNS_M runs per point.
for m in 50 500; do
  make_spec "$work/mem$m.yaml" "$m"
  sed -i 's/taxis.iterations: 40/taxis.iterations: 2/' "$work/mem$m.yaml"
  /usr/bin/time -v "$build/apps/rftaxis/rftaxis" sweep "$work/mem$m.yaml" --out "$work/mem$m" --quiet --no-figures \
    2>"$work/time$m.txt" >/dev/null
  rss=$(awk -F: '/Maximum resident set size/ { gsub(/ /, "", $2); print $2 }' "$work/time$m.txt")
  echo "max RSS, $((6 * m)) episodes: $rss kB"
done
