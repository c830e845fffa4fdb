#!/usr/bin/env bash
# Set-up for a fresh Debian/Ubuntu machine; safe to run again (it only adds what is missing).
#  1. LIGGGHTS 3.8.0 from Debian's packages `liggghts` and `liggghts-doc`, unless already there;
#  2. a virtual environment (.venv, or $SIEVEDEM_VENV), created once and then reused;
#  3. the sievedem package with its test tools, installed into it (editable), at the versions
#     pinned in constraints.txt (those of the published run; `pip freeze` in its archive).
# Options (what running and testing do not need):
#  --report-check  Debian's `chromium`, to look at the HTML report headless (tools/check_report.sh)
#  --slurm         the SLURM executor plugins, into $VENV/slurm-plugins (tools/snakemake-slurm)
#  --all           both (CI uses it)
set -euo pipefail
cd "$(dirname "$0")"
VENV=${SIEVEDEM_VENV:-.venv}
PYTHON=${PYTHON:-python3}

say() { echo "setup: $*"; }
fail() { echo "setup: ERROR: $*" >&2; exit 1; }

REPORT_CHECK=0 SLURM=0
for option in "$@"; do
  case "$option" in
    --report-check) REPORT_CHECK=1 ;;
    --slurm) SLURM=1 ;;
    --all) REPORT_CHECK=1 SLURM=1 ;;
    *) fail "unknown option $option (options: --report-check, --slurm, --all)" ;;
  esac
done

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null; then sudo "$@"
  else fail "need root (or sudo) to run: $*"; fi
}

# Python first: the rest is of no use without it
command -v "$PYTHON" >/dev/null || fail "no $PYTHON: install Python 3.11 or later (or set PYTHON=...)"
"$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 11))' \
  || fail "$PYTHON is $("$PYTHON" --version 2>&1); sievedem needs Python >= 3.11 (set PYTHON=...)"
[ -x "$VENV/bin/python" ] || "$PYTHON" -c 'import venv, ensurepip' 2>/dev/null \
  || fail "$PYTHON cannot make a virtual environment: install python3-venv (apt-get install python3-venv)"

missing_debs=()
command -v liggghts >/dev/null || missing_debs+=(liggghts)
[ -d /usr/share/doc/liggghts/doc ] || missing_debs+=(liggghts-doc)
if [ ${#missing_debs[@]} -gt 0 ]; then
  command -v apt-get >/dev/null \
    || fail "missing ${missing_debs[*]} and no apt-get: install LIGGGHTS 3.8.0 so 'liggghts' is on PATH"
  say "installing Debian packages: ${missing_debs[*]}"
  as_root apt-get update -qq || fail "apt-get update failed (no access to the package registry?)"
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq "${missing_debs[@]}" >/dev/null \
    || fail "apt-get install ${missing_debs[*]} failed"
fi
if [ "$REPORT_CHECK" = 1 ] && ! command -v chromium >/dev/null && command -v apt-get >/dev/null; then
  say "installing Debian package: chromium (for tools/check_report.sh and its test)"
  as_root apt-get update -qq || fail "apt-get update failed (no access to the package registry?)"
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends chromium \
    >/dev/null || fail "apt-get install chromium failed"
fi
command -v liggghts >/dev/null || fail "'liggghts' is still not on PATH after installing"
say "LIGGGHTS: $(command -v liggghts) ($(cd "${TMPDIR:-/tmp}" && echo | liggghts -log none 2>/dev/null | head -n 1))"

if [ -x "$VENV/bin/python" ]; then
  say "reusing virtual environment $VENV"
else
  say "creating virtual environment $VENV"
  "$PYTHON" -m venv "$VENV" || fail "could not create a virtual environment in $VENV"
fi
say "installing sievedem and its dependencies into $VENV"
"$VENV/bin/python" -m pip install -q --disable-pip-version-check -c constraints.txt -e '.[test]' \
  || fail "pip could not install sievedem (see the messages above)"
# The SLURM executor plugins go to a folder of their own, on the path only of cluster runs
# (tools/snakemake-slurm): Snakemake imports every installed executor plugin at each start, and
# this one imports pandas, 0.4 s of every `snakemake` call. Their other dependencies come with
# Snakemake.
if "$VENV/bin/python" -m pip show -q snakemake-executor-plugin-slurm 2>/dev/null; then
  say "moving the SLURM executor plugins out of $VENV's site-packages (an older set-up had them there)"
  "$VENV/bin/python" -m pip uninstall -q -y snakemake-executor-plugin-slurm \
    snakemake-executor-plugin-slurm-jobstep
fi
if [ "$SLURM" = 1 ]; then
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check -c constraints.txt --no-deps \
    --upgrade --target "$VENV/slurm-plugins" snakemake-executor-plugin-slurm \
    snakemake-executor-plugin-slurm-jobstep \
    || fail "pip could not install the SLURM executor plugins into $VENV/slurm-plugins"
fi
say "done: snakemake $("$VENV/bin/snakemake" --version), sievedem $("$VENV/bin/python" -c 'import sievedem; print(sievedem.__version__)')"
