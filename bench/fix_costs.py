"""Benchmark: what each fix and setting of a case costs inside LIGGGHTS.

Reruns finished case folders (each one self-contained: its `in.liggghts` and the meshes and
clump files it names, from any run; thesis fidelity is what the issue measured) with one fix
or setting changed at a time (removed where that is meaningful, or replaced by a cheaper
equivalent; a variant marked `cost only` is not a valid run, it measures what a part costs),
and prints LIGGGHTS's own loop time and its breakdown (Pair: particle-particle contact; Neigh:
neighbour lists; Other: the fixes, mesh walls included), summed over the case's runs, beside
the case as run. One core, one run after another; on a busy machine repeat (`--repeat`) and
read only large differences.

    .venv/bin/python bench/fix_costs.py results/sims/preliminary/square_flat_n1800_a90_r0_h*/ \
        results/sims/tube/iron_ore_rectangular_batch_e0.2_mu0.7_r0_h*/ \
        results/sims/space/iron_ore_square_e0.2_mu0.7_r0_h*/ [--repeat 2] [--only skin]
"""

from __future__ import annotations

import argparse
import re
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
    Variant("neighbour skin x0.5", _scale_setting("neighbor", 0.5)),
    Variant("neighbour skin x2", _scale_setting("neighbor", 2.0)),
    Variant("thermo every x10", _scale_setting("thermo", 10)),
    Variant("track dump every x2", _every("track", 2), valid=False),
    Variant("inertia constant", _constant_inertia, valid=False),
    Variant("sieve not a wall", _without_wall_mesh("sieve"), valid=False),
    Variant("box not a wall", _without_wall_mesh("box"), valid=False),
]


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
    proc = subprocess.run(
        ["liggghts", "-in", "in.liggghts", "-log", "log.liggghts"],
        cwd=work,
        env=_serial_env(),
        capture_output=True,
        text=True,
    )
    if proc.returncode:
        tail = "\n".join((proc.stdout + proc.stderr).splitlines()[-5:])
        raise RuntimeError(f"{case.name} in {work}: LIGGGHTS failed:\n{tail}")
    return breakdown((work / "log.liggghts").read_text())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="+", type=Path, help="finished case folders")
    parser.add_argument("--repeat", type=int, default=1, help="runs per variant (the fastest)")
    parser.add_argument("--only", help="variants whose name contains this")
    args = parser.parse_args()
    header = f"{'case':44} {'variant':34} {'loop s':>7} {'vs run':>7} " + " ".join(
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
                    f"{best['loop_s']:7.2f} {best['loop_s'] / base:7.2f} {shares} "
                    f"{best['neighbor_builds']:8.0f}",
                    flush=True,
                )


if __name__ == "__main__":
    main()
