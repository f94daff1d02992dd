#!/usr/bin/env bash
# A real Slurm: scripts/slurm_cluster.sh starts a one-node cluster on this machine (munge,
# slurmctld, slurmd), `sbatch --array=0-3 --wait` runs `facemote augment --shard auto` into one
# directory, and the same jobs with --format npy into another, `dataset finish` completes each,
# and each equals a one-machine run bit for bit (manifest order aside). Needs root and slurm-wlm + munge (scripts/setup.sh); a cluster that
# does not start is a failure, with the daemons' logs.
# Usage: slurm.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$(realpath "$1")
data=$(realpath "$2")
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
source "$(dirname "${BASH_SOURCE[0]}")/dataset.bash"
cluster="$(dirname "${BASH_SOURCE[0]}")/../../scripts/slurm_cluster.sh"
[ "$(id -u)" -eq 0 ] || fail "the Slurm test needs root (it runs slurmctld and slurmd)"

export FACEMOTE_SLURM_DIR="$tmp/slurm" FACEMOTE_SLURM_PORT=$((20000 + $$ % 10000 * 2))
trap 'bash "$cluster" stop >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT
eval "$(bash "$cluster" start)" || fail "the Slurm cluster did not start (see above)"

sweep=(augment "$data/xface" "$data/dialects/greta-69mask.fap" --count 40 --seed 3 --per-clip
  --backend cpu --progress never)
# Both runs write to the same path: provenance.json records the command line, -o too.
out="$tmp/run/out"
"$bin" "${sweep[@]}" -o "$out" 2>"$tmp/err" || fail "one-machine run: $(cat "$tmp/err")"
mv "$out" "$tmp/whole"
# The NumPy dataset of the same jobs, sharded by the same array tasks (a second small run in each).
npy_out="$tmp/run/npy"
"$bin" "${sweep[@]}" --format npy -o "$npy_out" 2>"$tmp/err" || fail "one-machine npy: $(cat "$tmp/err")"
mv "$npy_out" "$tmp/whole.npy"

cat >"$tmp/job.sh" <<JOB
#!/usr/bin/env bash
#SBATCH --job-name=facemote-augment
#SBATCH --ntasks=1
"$bin" ${sweep[*]} -o "$out" --shard auto && exec "$bin" ${sweep[*]} --format npy -o "$npy_out" --shard auto
JOB
timeout 120 sbatch --array=0-3 --wait --chdir "$tmp" -o "$tmp/task-%a.log" "$tmp/job.sh" \
  >"$tmp/sbatch" 2>&1 || fail "sbatch: $(cat "$tmp/sbatch") $(cat "$tmp"/task-*.log 2>/dev/null)"
for k in 0 1 2 3; do
  [ "$(grep -c "^augment: shard $k of 4: " "$tmp/task-$k.log")" -eq 2 ] \
    || fail "task $k: $(cat "$tmp/task-$k.log")"
done
"$bin" dataset finish "$out" 2>"$tmp/err" || fail "finish: $(cat "$tmp/err")"
same_dataset "$tmp/whole" "$out" || fail "the Slurm run differs from the one-machine run"
"$bin" dataset finish "$npy_out" 2>"$tmp/err" || fail "npy finish: $(cat "$tmp/err")"
same_dataset "$tmp/whole.npy" "$npy_out" || fail "the Slurm dataset differs from the one-machine one"
bash "$cluster" stop || fail "the cluster did not stop"
echo "slurm.sh: ok: $(cat "$tmp/sbatch")"
