"""`sievedem archive verify PATH`, `sievedem archive diff A B`,
`sievedem rerun ARCHIVE STAGE/CASE`, `sievedem plan STUDY`, `sievedem show CASE` and
`sievedem front-page ARCHIVE`."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sievedem.core.preset import fidelity_folder
from sievedem.outputs import archive


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sievedem",
        description="The sievedem study's commands: plan a study, show or rerun a case, check "
        "or compare result archives (the study itself runs with snakemake; see README.md)",
    )
    parser.add_argument("--version", action="version", version=version())
    sub = parser.add_subparsers(dest="command", required=True)
    arch = sub.add_parser("archive", help="check or compare result archives")
    actions = arch.add_subparsers(dest="action", required=True)
    verify = actions.add_parser("verify", help="check every checksum and that every cube opens")
    verify.add_argument("path", help="an archive, results/archive/<name>.tar.gz")
    compare = actions.add_parser(
        "diff", help="compare two archives: config, cubes value by value, tables, case inputs"
    )
    compare.add_argument("a", help="an archive")
    compare.add_argument("b", help="the archive to compare it with")
    again = sub.add_parser(
        "rerun", help="rerun one archived case with today's code; compare its counts"
    )
    again.add_argument("archive", help="an archive, e.g. published/sievedem-thesis-*.tar.gz")
    again.add_argument("case", help="STAGE/CASE, e.g. preliminary/square_flat_n200_a45_r0")
    again.add_argument("--workdir", help="run in this folder, kept (default: a temporary one)")
    again.add_argument("--keep", action="store_true", help="keep the temporary folder")
    priced = sub.add_parser("plan", help="the cases a study adds and their predicted cost")
    priced.add_argument("study", help="a study file, config/studies/<name>.yaml")
    priced.add_argument(
        "--fidelity", help="at this fidelity (thesis, demo, smoke; default: the config's)"
    )
    shown = sub.add_parser("show", help="one case folder: its numbers, how to run it by hand")
    shown.add_argument(
        "case", help="a case folder, or STAGE/LABEL, e.g. space/iron_ore_square_e0.2_mu0.7_r0"
    )
    shown.add_argument("dir", nargs="?", help="run it again in this folder with VTK output")
    shown.add_argument("--every-s", type=float, default=0.01, help="VTK frame interval (s)")
    shown.add_argument("--movie", action="store_true", help="also DIR/movie.gif (pyvista)")
    shown.add_argument(
        "--archive", help="the case of this archive, rerun first with today's code into DIR"
    )
    front = sub.add_parser(
        "front-page", help="render the README's numbers from an archive (its marked blocks)"
    )
    front.add_argument("archive", help="an archive, e.g. published/sievedem-thesis-*.tar.gz")
    front.add_argument("files", nargs="*", help="pages (default: README.md, docs/studies.md)")
    front.add_argument(
        "--check", action="store_true", help="only say which blocks differ (exit 1 if any)"
    )
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "front-page":
            return _front_page(args)
        if args.command == "show":
            return _show(args)
        if args.command == "plan":
            text = plan_study(args.study, fidelity=args.fidelity)
            print(text)
            return 1 if "\nconfig error: " in text else 0  # a case it would kill
        if args.command == "rerun":
            from sievedem import rerun

            identical, report = rerun.rerun(args.archive, args.case, args.workdir, args.keep)
            print(report)
            return 0 if identical else 1
        return _run(args)
    except (archive.ArchiveError, ValueError, RuntimeError) as error:
        print(error, file=sys.stderr)
        return 1


def version() -> str:
    """The package's version and the checkout its code comes from."""
    from sievedem import __version__
    from sievedem.core.provenance import git_state

    return f"sievedem {__version__} (code: {git_state()})"


def _show(args) -> int:
    from sievedem import show

    if args.archive:
        if not args.dir:
            raise ValueError("show --archive ARCHIVE CASE needs DIR: the case is made there")
        folder = show.from_archive(args.archive, args.case, Path(args.dir))
    else:
        folder = show.find_case(args.case)
    print(show.describe(folder))
    if args.dir:
        print(show.paraview(folder, Path(args.dir), args.every_s, args.movie))
    return 0


def plan_study(path: str, root: str = ".", fidelity: str | None = None) -> str:
    """What `sievedem plan STUDY` prints: the cases the study adds to the baseline (the
    workflow in `root`, at `fidelity` or the config's), per stage, with their predicted CPU-h
    and wall minutes at -j2; those results/ already holds are counted apart, not priced."""
    from sievedem.outputs import cost

    study, added, baseline = _study_plan(path, root, fidelity)
    kept_count = int(added.held.sum())
    added = added[~added.held]
    too_long = cost.runtime_problems(added, baseline)
    table = cost.stage_table(added, None, cores=2)
    variants = f"{len(study.sweep_coords) or 1} variant(s)"
    if study.kind == "optimise":
        variants = f"{study.design['budget']} trials, priced as a Latin hypercube, 2 confirmed"
    head = (
        f"study {study.name} ({variants}, fidelity "
        f"{baseline['fidelity']}): {len(added) + kept_count} case(s) not in the baseline, "
        f"{kept_count} of them already in {fidelity_folder(baseline['fidelity'])}/results/; the "
        f"{len(added)} to run predicted by the "
        "cost model (resources/cost_model.csv) at -j2"
    )
    columns = ["stage", "jobs", "predicted_cpu_h", "predicted_wall_min"]
    unseen = added[added.predicted_cpu_s.isna()].family.value_counts()
    note = "".join(
        f"\nnot priced: {n} case(s) of family {family}, which resources/cost_model.csv has not "
        "measured (it is refitted from measured runs)"
        for family, n in unseen.items()
    )
    text = table[columns].to_string(index=False, float_format="%.3f", na_rep="unknown")
    return head + "\n" + text + note + "".join(f"\n{line}" for line in too_long)


def study_cases(path: str, root: str = ".", fidelity: str | None = None):
    """The cases a study adds to the baseline: stage, family, steps, bodies, case (its
    folder), predicted_cpu_s and held (its table already in results/)."""
    return _study_plan(path, root, fidelity)[1]


def _study_plan(path: str, root: str, fidelity: str | None):
    import pandas as pd
    import yaml

    from sievedem import studies
    from sievedem.config import validate_config
    from sievedem.core import thesis
    from sievedem.outputs import cost
    from sievedem.run.plan import same_cases
    from sievedem.stages import registry

    root = workflow_root(Path(path), Path(root))
    schema = root / "workflow/schemas/config.schema.yaml"
    baseline = yaml.safe_load((root / "config/config.yaml").read_text())
    baseline = validate_config({**baseline, **({"fidelity": fidelity} if fidelity else {})}, schema)
    study = studies.load_file(path)
    table10 = thesis.table10_parameters(root / "resources/thesis/table10_best_parameters.csv")
    if study.kind == "optimise":
        found = studies.priced_variants(study, baseline, schema)
    else:
        found = studies.variants(study, baseline, schema)
    answers = cost.PlannedAnswers(table10)
    stages = studies.compared_stages(
        study,
        found,
        lambda st, cfg: not same_cases(registry.stage(st), cfg, baseline, answers),
    )
    computed = study.module if study.own_made else None
    added = cost.added([v.config for v in found], baseline, table10, stages, root, computed)
    added["predicted_cpu_s"] = cost.price(added, pd.read_csv(root / "resources/cost_model.csv"))
    results = root / fidelity_folder(baseline["fidelity"])  # where that fidelity's runs are
    added["held"] = cost.held(added, results) if len(added) else pd.Series([], dtype=bool)
    return study, added, baseline


def workflow_root(study: Path, cwd: Path) -> Path:
    """The workflow a study file belongs to: the one it sits in (config/studies/<name>.yaml),
    else the one in `cwd`; ValueError if neither has a config."""
    for root in (study.resolve().parent.parent.parent, cwd):
        if (root / "config/config.yaml").is_file() and (root / "Snakefile").is_file():
            return root
    raise ValueError(
        f"sievedem plan {study}: no workflow (config/config.yaml and Snakefile) in "
        f"{cwd.resolve()} or around the study file: run it in the workflow's folder"
    )


def _front_page(args) -> int:
    from sievedem.outputs import front_page

    tables = front_page.tables_of(args.archive)
    stale_pages = 0
    for path in map(Path, args.files) if args.files else front_page.pages():
        text = path.read_text()
        stale = front_page.stale_blocks(text, tables)
        stale_pages += bool(stale)
        if args.check:
            for name in stale:
                print(f"{path}: block {name} is not what {args.archive} renders", file=sys.stderr)
            continue
        path.write_text(front_page.render(text, tables))
        print(f"{path}: rendered from {args.archive}; changed: {', '.join(stale) or 'nothing'}")
    return 1 if args.check and stale_pages else 0


def _run(args) -> int:
    if args.action == "verify":
        problems = archive.verify(args.path)
        for line in problems:
            print(f"FAILED {line}", file=sys.stderr)
        if not problems:
            print(f"{args.path}: every checksum matches and every cube opens")
        return 1 if problems else 0
    lines = archive.diff(args.a, args.b)
    for line in lines:
        print(line)
    if not lines:
        print("the archives are identical: config, cubes (coordinates and values), tables, inputs")
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main())
