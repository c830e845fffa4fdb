"""Benchmark: what each fix and setting of a case costs inside LIGGGHTS.

Reruns finished case folders (each one self-contained: its `in.liggghts` and the meshes and
clump files it names, from any run; thesis fidelity is what the issue measured) with one fix
or setting changed at a time (removed where that is meaningful, or replaced by a cheaper
equivalent; a variant marked `cost only` is not a valid run, it measures what a part costs),
and prints LIGGGHTS's own loop time and its breakdown (Pair: particle-particle contact; Neigh:
neighbour lists; Other: the fixes, mesh walls included), summed over the case's runs, and the
process's CPU (the set-up before the loop included: a clump's Monte Carlo), beside the case as
run. One core, one run after another; on a busy machine repeat (`--repeat`) and read only large
differences. `--profile` (needs `perf`, Debian's linux-perf) samples the case as run and sums
LIGGGHTS's functions into the parts of a case (`PARTS`): where "Other" goes, as shares of the
samples, which a drifting machine leaves alone.

    .venv/bin/python bench/fix_costs.py results/sims/preliminary/square_flat_n1800_a90_r0_h*/ \
        results/sims/tube/iron_ore_rectangular_batch_e0.2_mu0.7_r0_h*/ \
        results/sims/space/iron_ore_square_e0.2_mu0.7_r0_h*/ [--repeat 2] [--only skin] [--profile]
"""

from __future__ import annotations

import argparse
import re
import resource
import shutil
import subprocess
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from sievedem.run.liggghts import _serial_env

SECTIONS = ("Pair", "Neigh", "Comm", "Outpt", "Other")


@dataclass(frozen=True)
class Variant:
    name: str
    edit: Callable[[str], str | None]  # the script changed, or None where it does not apply
    valid: bool = True  # False: a measurement of cost, not a run whose counts mean anything


def _drop(prefixes: tuple[str, ...], thermo: tuple[str, ...] = ()) -> Callable[[str], str | None]:
    """Drop the lines starting with `prefixes` and the thermo columns `thermo` they feed."""

    def edit(script: str) -> str | None:
        lines = script.splitlines()
        kept = [ln for ln in lines if not ln.lstrip().startswith(prefixes)]
        if len(kept) == len(lines):
            return None
        text = "\n".join(kept) + "\n"
        for column in thermo:
            text = text.replace(f" {column}", "")
        return text

    return edit


def _scaled(pattern: str, factor: float) -> Callable[[str], str | None]:
    """Multiply the number `pattern` (a regex of a prefix group and a number group) finds."""
    found = re.compile(pattern, re.M)

    def edit(script: str) -> str | None:
        if not found.search(script):
            return None
        return found.sub(lambda m: f"{m.group(1)}{float(m.group(2)) * factor:g}", script)

    return edit


def _scale_setting(command: str, factor: float) -> Callable[[str], str | None]:
    """The first number after `command` (e.g. the neighbour skin) times `factor`."""
    return _scaled(rf"^({re.escape(command)}\s+)([0-9.eE+-]+)", factor)


def _every(dump: str, factor: int) -> Callable[[str], str | None]:
    """A dump's interval times `factor`."""
    return _scaled(rf"^(dump\s+{dump}\s+all\s+custom\s+)(\d+)", factor)


def _without_wall_mesh(mesh: str) -> Callable[[str], str | None]:
    """The wall contact with one mesh fewer (cost only: particles pass through it)."""
    pattern = re.compile(r"n_meshes (\d+) meshes ([\w ]+)$", re.M)

    def edit(script: str) -> str | None:
        found = pattern.search(script)
        if not found or mesh not in found.group(2).split():
            return None
        meshes = [m for m in found.group(2).split() if m != mesh]
        return pattern.sub(f"n_meshes {len(meshes)} meshes {' '.join(meshes)}", script)

    return edit


def _without_zero_gravity(script: str) -> str | None:
    """No `fix gravity` of magnitude 0 (it adds m x 0 to every force each step)."""
    found = re.compile(r"^fix gravity all gravity 0(?:\.0*)? vector .*\n", re.M)
    return found.sub("", script) if found.search(script) else None


def _with_neigh_modify(words: str) -> Callable[[str], str | None]:
    """`words` added to the `neigh_modify` line."""
    found = re.compile(r"^(neigh_modify\s+.*?)\s*$", re.M)

    def edit(script: str) -> str | None:
        return found.sub(rf"\1 {words}", script, count=1) if found.search(script) else None

    return edit


def _constant_inertia(script: str) -> str | None:
    """The box frame's inertial force at a constant 1 m/s^2 instead of the per-step variable
    (cost only: the stroke is gone)."""
    if "v_inertia_m_s2" not in script:
        return None
    return script.replace("v_inertia_m_s2", "1.0")


VARIANTS = [
    Variant("as run", lambda script: script),
    Variant(
        "no mass-flow count", _drop(("fix count",), ("f_count[2]",)), valid=False
    ),  # the count is the result; here only its cost
    Variant("no contact dump", _drop(("dump            contact", "dump_modify     contact"))),
    Variant("no time-step check", _drop(("fix dt_check",), ("f_dt_check[1]",))),
    Variant("no zero-g gravity fix", _without_zero_gravity),
    Variant("clump Monte Carlo x0.2", _scaled(r"( ntry )(\d+)", 0.2)),
    Variant("neighbour pages /10", _with_neigh_modify("page 10000 one 1000")),
    Variant("neighbour skin x0.5", _scale_setting("neighbor", 0.5)),
    Variant("neighbour skin x2", _scale_setting("neighbor", 2.0)),
    Variant("thermo every x10", _scale_setting("thermo", 10)),
    Variant("track dump every x2", _every("track", 2), valid=False),
    Variant("inertia constant", _constant_inertia, valid=False),
    Variant("sieve not a wall", _without_wall_mesh("sieve"), valid=False),
    Variant("box not a wall", _without_wall_mesh("box"), valid=False),
]


# LIGGGHTS's functions (perf's symbols, by substring) summed into the parts of a case
PARTS = {
    "particle contacts": ("PairStyles::Granular", "ContactModels::"),
    "particle neighbour lists": ("Neighbor::",),
    "mesh neighbour lists": ("FixNeighlistMesh",),
    "wall contacts": ("TriMesh::resolve", "FixWallGran", "Walls::Granular"),
    "wall contact history": ("FixContactHistoryMesh", "memset"),
    "moving mesh": ("MultiNodeMesh", "MeshMover", "FixMoveMesh"),
    "integration": ("FixNVESphere", "FixMultisphere", "Multisphere::", "MathExtra::"),
    "gravity and inertia": ("FixGravity", "Variable::"),
    "clump set-up Monte Carlo": ("FixTemplateMultisphere", "FixTemplateMultiplespheres", "RanPark"),
    "insertion": ("FixInsert",),
    "dumps and thermo": ("Dump", "printf", "Thermo", "Output"),
}


def profile(case: Path, script: str, work: Path) -> dict[str, float]:
    """% of perf's samples of the case's LIGGGHTS run in each of `PARTS` (the rest: "other")."""
    shutil.copytree(case, work, ignore=shutil.ignore_patterns("*.dump", "*.txt", "log.*"))
    (work / "in.liggghts").write_text(script)
    record = ["perf", "record", "-q", "-o", "perf.data", "--"]
    subprocess.run(
        [*record, "liggghts", "-in", "in.liggghts", "-log", "log.liggghts"],
        cwd=work,
        env=_serial_env(),
        capture_output=True,
        check=True,
    )
    report = subprocess.run(
        ["perf", "report", "-i", "perf.data", "--no-children", "--sort", "symbol", "--stdio"],
        cwd=work,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    shares = dict.fromkeys([*PARTS, "other"], 0.0)
    for share, symbol in re.findall(r"^\s+([0-9.]+)%\s+\[\.\]\s+(.+?)\s*$", report, re.M):
        part = next((p for p, keys in PARTS.items() if any(k in symbol for k in keys)), "other")
        shares[part] += float(share)
    return shares


def breakdown(log: str) -> dict[str, float]:
    """Loop seconds and each section's seconds, summed over every `run` of the log."""
    found = {"loop_s": 0.0, **dict.fromkeys(SECTIONS, 0.0), "neighbor_builds": 0.0}
    for seconds in re.findall(r"^Loop time of ([0-9.eE+-]+)", log, re.M):
        found["loop_s"] += float(seconds)
    for section, seconds in re.findall(r"^(\w+)\s+time \(%\) = ([0-9.eE+-]+)", log, re.M):
        if section in found:
            found[section] += float(seconds)
    for builds in re.findall(r"^Neighbor list builds = (\d+)", log, re.M):
        found["neighbor_builds"] += float(builds)
    return found


def run_variant(case: Path, script: str, work: Path) -> dict[str, float]:
    """The case folder copied to `work` with `script`, run by LIGGGHTS on one core."""
    shutil.copytree(case, work, ignore=shutil.ignore_patterns("*.dump", "*.txt", "log.*"))
    (work / "in.liggghts").write_text(script)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run(
        ["liggghts", "-in", "in.liggghts", "-log", "log.liggghts"],
        cwd=work,
        env=_serial_env(),
        capture_output=True,
        text=True,
    )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode:
        tail = "\n".join((proc.stdout + proc.stderr).splitlines()[-5:])
        raise RuntimeError(f"{case.name} in {work}: LIGGGHTS failed:\n{tail}")
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    return breakdown((work / "log.liggghts").read_text()) | {"cpu_s": cpu}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="+", type=Path, help="finished case folders")
    parser.add_argument("--repeat", type=int, default=1, help="runs per variant (the fastest)")
    parser.add_argument("--only", help="variants whose name contains this")
    parser.add_argument("--profile", action="store_true", help="perf's parts of each case as run")
    args = parser.parse_args()
    if args.profile:
        with tempfile.TemporaryDirectory(prefix="sievedem-fix-profile-") as tmp:
            for k, case in enumerate(args.cases):
                shares = profile(case, (case / "in.liggghts").read_text(), Path(tmp) / str(k))
                print(f"{case.parent.name}/{case.name[:36]} (% of perf's samples):")
                for part, share in sorted(shares.items(), key=lambda kv: -kv[1]):
                    print(f"  {part:28} {share:5.1f}")
        return
    header = f"{'case':44} {'variant':34} {'loop s':>7} {'vs run':>7} {'CPU s':>6} " + " ".join(
        f"{s:>6}" for s in SECTIONS
    )
    print(header + f" {'nbuilds':>8}  (sections: % of loop)")
    with tempfile.TemporaryDirectory(prefix="sievedem-fix-costs-") as tmp:
        for case in args.cases:
            script = (case / "in.liggghts").read_text()
            base = None
            for k, variant in enumerate(VARIANTS):
                if args.only and args.only not in variant.name and k:
                    continue
                edited = variant.edit(script)
                if edited is None:
                    continue
                runs = [
                    run_variant(case, edited, Path(tmp) / f"{case.name}_{k}_{r}")
                    for r in range(args.repeat)
                ]
                best = min(runs, key=lambda b: b["loop_s"])
                base = base or best["loop_s"]
                loop = best["loop_s"] or float("nan")
                shares = " ".join(f"{100 * best[s] / loop:6.1f}" for s in SECTIONS)
                label = variant.name + ("" if variant.valid else " (cost only)")
                print(
                    f"{case.parent.name + '/' + case.name[:36]:44} {label[:34]:34} "
                    f"{best['loop_s']:7.2f} {best['loop_s'] / base:7.2f} {best['cpu_s']:6.2f} "
                    f"{shares} "
                    f"{best['neighbor_builds']:8.0f}",
                    flush=True,
                )


if __name__ == "__main__":
    main()
