#!/usr/bin/env bash
# rftaxis_sweep_mpi (issue 16): mpirun -np 1, 2 and 3 (oversubscribed) write byte-identical final
# files (the same as `rftaxis sweep` but for provenance.json, which names the program), with the
# world size and every rank's share of the episodes said (each rank ran some), and an MPI run killed
# with SIGKILL resumes to the same files; a torn journal line is noted as `rftaxis sweep` notes it.
# Works as root and as a normal user.
# Usage: sweep_mpi_test.sh RFTAXIS_SWEEP_MPI RFTAXIS_BINARY MPIEXEC SOURCE_DIR WORK_DIR
set -u
mpi_bin=$1 bin=$2 mpiexec=$3 src=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
spec=$src/tests/data/sweeps/small.yaml
failures=0 passes=0
pass() { echo "ok   $1"; passes=$((passes + 1)); }
fail() { echo "FAIL $1"; failures=$((failures + 1)); }
mpi=("$mpiexec" --oversubscribe --mca btl self,tcp --mca plm_rsh_agent false)
if [[ $(id -u) -eq 0 ]]; then mpi+=(--allow-run-as-root); export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_rmaps_base_oversubscribe=1
same() {  # same A B FILES...
  local a=$1 b=$2; shift 2
  for f in "$@"; do cmp -s "$a/$f" "$b/$f" || { echo "  $f differs"; return 1; }; done
}
"$bin" sweep "$spec" --out "$work/single" --quiet --no-figures >/dev/null 2>&1 || fail "rftaxis sweep"
for np in 1 2 3; do
  # From $work/npN with --out out: the same command line, so provenance.json must agree too.
  # (Not --quiet: rank 0 says how many ranks there were and how many episodes each ran.)
  mkdir -p "$work/np$np"
  if (cd "$work/np$np" && "${mpi[@]}" -np $np "$mpi_bin" "$spec" --out out --no-figures) >"$work/np$np.log" 2>&1; then
    pass "mpirun -np $np"; else fail "mpirun -np $np"; cat "$work/np$np.log"; fi
  # The work was spread: np ranks, each ran at least one of the 24 episodes, and they add up.
  ranks=$(grep -o "episodes run by rank:.*" "$work/np$np.log" | sed 's/^episodes run by rank://; s/,/\n/g')
  world=$(grep -o "sweep: [0-9]* MPI rank(s)" "$work/np$np.log" | grep -o "[0-9]*")
  counted=$(grep -c ":" <<<"$ranks") idle=$(awk -F: '$2 + 0 < 1' <<<"$ranks" | wc -l) sum=$(awk -F: '{s += $2} END {print s + 0}' <<<"$ranks")
  [[ "$world" == "$np" && $counted -eq $np && $idle -eq 0 && $sum -eq 24 ]] \
    && pass "-np $np: world size $world, every rank ran episodes ($(tr '\n' ' ' <<<"$ranks"))" \
    || { fail "-np $np: world size '$world', ranks '$(tr '\n' ' ' <<<"$ranks")' (want $np ranks, each > 0, 24 in all)"; cat "$work/np$np.log"; }
done
same "$work/np1/out" "$work/single" episodes.csv summary.csv summary.json && pass "-np 1 = rftaxis sweep" || fail "-np 1 differs from rftaxis sweep"
for np in 2 3; do
  same "$work/np1/out" "$work/np$np/out" episodes.csv summary.csv summary.json provenance.json && pass "-np $np = -np 1, byte for byte" \
    || fail "-np $np differs from -np 1"
done
# --threads 2 within each of 2 ranks.
"${mpi[@]}" -np 2 "$mpi_bin" "$spec" --out "$work/np2t2" --threads 2 --quiet --no-figures >"$work/np2t2.log" 2>&1
same "$work/np1/out" "$work/np2t2" episodes.csv summary.csv summary.json && pass "-np 2 --threads 2 = -np 1" || fail "-np 2 --threads 2 differs"
# Resume under MPI: SIGKILL mpirun after a few journal lines, twice, then run to the end.
for kill in 1 2; do
  "${mpi[@]}" -np 2 "$mpi_bin" "$spec" --out "$work/resume" --quiet --no-figures >>"$work/resume.log" 2>&1 &
  pid=$!
  want=$((kill * 6))
  for _ in $(seq 1 3000); do
    n=$([[ -f $work/resume/journal.txt ]] && wc -l <"$work/resume/journal.txt" || echo 0)
    ((n >= want)) && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.01
  done
  # The whole job at once, as a batch system cancels it: mpirun and its ranks (killing mpirun alone
  # leaves its ranks running to the end). The journal's lock then tells when they are gone.
  kill -9 $(pgrep -P $pid) $pid 2>/dev/null
  wait $pid 2>/dev/null
  flock -w 20 "$work/resume/journal.txt" true
  left=$(($(wc -l <"$work/resume/journal.txt") - 1))
  echo "kill $kill: $left of 24 episodes in the journal" >>"$work/resume.log"
  ((left < 24)) && mid=$((${mid:-0} + 1))
done
((${mid:-0} >= 1)) && pass "SIGKILL of the MPI job landed mid-run (${mid} of 2)" || fail "no MPI kill landed before the end"
"${mpi[@]}" -np 3 "$mpi_bin" "$spec" --out "$work/resume" --quiet --no-figures >>"$work/resume.log" 2>&1
same "$work/np1/out" "$work/resume" episodes.csv summary.csv summary.json && pass "killed MPI run resumed on 3 ranks: identical" \
  || { fail "MPI resume differs"; tail "$work/resume.log"; }
# A torn last journal line is cut off with the same note as `rftaxis sweep` gives, and redone.
cp -r "$work/np1/out" "$work/torn"
printf '17 torn-in-the-midd' >>"$work/torn/journal.txt"
"${mpi[@]}" -np 2 "$mpi_bin" "$spec" --out "$work/torn" --no-figures >"$work/torn.log" 2>&1
rc=$?
[[ $rc -eq 0 ]] && grep -q "cut off a torn last line (19 bytes)" "$work/torn.log" \
  && same "$work/np1/out" "$work/torn" episodes.csv summary.csv summary.json && pass "torn journal line under MPI: noted, same files" \
  || { fail "torn journal line under MPI: rc $rc"; cat "$work/torn.log"; }
# A changed spec is refused on every rank count, exit 2.
sed "s/^runs: 6/runs: 5/; s#\.\./\.\./\.\./examples#$src/examples#" "$spec" >"$work/changed.yaml"
"${mpi[@]}" -np 2 "$mpi_bin" "$work/changed.yaml" --out "$work/np1/out" --quiet >"$work/changed.log" 2>&1
rc=$?
[[ $rc -eq 2 ]] && grep -q "different sweep" "$work/changed.log" && pass "changed spec refused under MPI (exit 2)" \
  || { fail "changed spec under MPI: rc $rc"; cat "$work/changed.log"; }
echo "sweep mpi: $passes passed, $failures failed"
((failures == 0))
