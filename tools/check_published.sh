#!/usr/bin/env bash
# A few cheap cases of the published archive rerun with this checkout's code (`sievedem rerun`),
# one per stage: a drop test, a tube single drop (iron ore: a clump, its Monte Carlo mass), a
# calibration batch drop, a space run and the README's 200-particle preliminary case, each a few
# seconds of LIGGGHTS; any difference in a case's input or counts fails (exit 1).
# .ci/run runs it, so that a change that alters numbers must republish or say in its commit why
# the published archive stays.
set -euo pipefail
cd "$(dirname "$0")/.."
shopt -s nullglob
archives=(published/sievedem-thesis-*.tar.gz)
[ ${#archives[@]} -eq 1 ] || { echo "check_published: expected one published/sievedem-thesis-*.tar.gz, found ${#archives[@]}" >&2; exit 1; }
start=$SECONDS
cases=(
  drop_test/yellow_pellet
  tube/iron_ore_square_single_e0.2_mu0.7_r0
  tube/yellow_pellet_square_batch_e0.7_mu0.1_r0
  space/steel_pellet_square_e0.6_mu0.3_r0
  preliminary/square_flat_n200_a45_r0
)
for case in "${cases[@]}"; do
  if report=$(.venv/bin/sievedem rerun "${archives[0]}" "$case" 2>&1); then
    echo "check_published: ${case}: $(tail -n 1 <<<"$report")"
  else
    echo "$report" >&2
    echo "check_published: ${case} no longer reproduces with this code: republish, or keep the archive and say why" >&2
    exit 1
  fi
done
echo "check_published: every case identical ($((SECONDS - start)) s)"
