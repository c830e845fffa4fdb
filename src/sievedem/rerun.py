"""`sievedem rerun ARCHIVE STAGE/CASE`: one case of an archive again, with the archive's config
and today's code, in a scratch copy of the workflow; its counts beside the archived ones.

LIGGGHTS is deterministic for the same input, so the same code gives the same counts and the
same `input_sha256`; a different hash means today's code renders another input for the case.
"""

from __future__ import annotations

import io
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from sievedem.config import todays_keys
from sievedem.outputs import archive

REPO = Path(__file__).resolve().parents[2]
WORKFLOW_PARTS = ("Snakefile", "workflow", "config", "resources", "profiles")
SCHEMA = "workflow/schemas/config.schema.yaml"
# what may differ between two runs of the same input: timing and the machine
# timings, and the folder's name hash (over the template's text too: a template edit that
# renders the same in.liggghts, compared by input_sha256, renames the folder, not the result)
# what a rerun need not reproduce: its timing, fidelity label, folder hash, the parser's version
# (the counts say whether today's parser reads the run alike) and the table's own checksum
VOLATILE = {
    "wall_time_s",
    "cpu_time_s",
    "job_cpu_time_s",
    "steps_per_s",
    "fidelity",
    "case_hash",
    "parser_sha256",
    "row_sha256",
}


def copy_workflow(dest: Path, repo: Path = REPO) -> Path:
    """The workflow's own files in `dest` (a new folder), so a run never touches `repo`'s
    results/."""
    dest.mkdir(parents=True)
    for part in WORKFLOW_PARTS:
        src = repo / part
        if src.is_dir():
            shutil.copytree(src, dest / part)
        else:
            shutil.copy2(src, dest / part)
    return dest


def archived_tables(members: dict, stage: str, case: str) -> list[str]:
    """The archive members that are a case's one-row table: `case` is its folder's name (one),
    or its label alone (the folder's input hash left out: the thesis study's case and those of
    its studies with the same label, if any)."""
    from sievedem.stages import registry

    table = registry.stage(stage).table
    exact = f"results/sims/{stage}/{case}/{table}"
    if exact in members:
        return [exact]
    return sorted(
        n
        for n in members
        if n.startswith(f"results/sims/{stage}/{case}_h") and n.endswith(f"/{table}")
    )


def rerun(archive_path, stage_case: str, workdir=None, keep: bool = False) -> tuple[bool, str]:
    """Rerun one archived case; (identical, report). ArchiveError or ValueError if the archive
    or the case cannot be used; RuntimeError (with Snakemake's last lines) if the run fails.
    The scratch copy of the workflow is removed afterwards unless `keep` (a `workdir` given is
    the caller's and stays)."""
    import pandas as pd

    from sievedem.core.naming import wildcard
    from sievedem.core.preset import fidelity_folder
    from sievedem.run.plan import Plan
    from sievedem.stages import registry

    stage, _, case = stage_case.strip("/").partition("/")
    if workdir is not None and Path(workdir).exists():
        raise ValueError(
            f"--workdir {workdir} exists: give a new folder (the workflow is copied there)"
        )
    members = archive.sievedem_members(archive_path)
    found = archived_tables(members, stage, case)
    if not found:
        cases = sorted({n.split("/")[3] for n in members if n.startswith(f"results/sims/{stage}/")})
        hint = f" (its {stage} cases: {', '.join(cases[:5])}{' ...' if len(cases) > 5 else ''})"
        raise ValueError(f"{archive_path}: no case {stage_case}" + (hint if cases else ""))
    old = pd.read_csv(io.BytesIO(members[found[0]])).iloc[0]
    scratch = None if workdir else Path(tempfile.mkdtemp(prefix="sievedem-rerun-"))
    work = Path(workdir) if workdir else scratch / "wf"
    try:
        copy_workflow(work)
        config, left_out = todays_keys(
            archive.load_config(archive_path, members[archive.CONFIG]), work / SCHEMA
        )
        (work / "config/config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
        write_archived_studies(work, members)
        # where today's code puts this case: its folder is named by today's input hash
        stage_of = registry.stage(stage)
        validated = validated_config(work, config)
        wildcards = {k: wildcard(_scalar(old[k])) for k in stage_of.wildcards}
        target = Plan(validated, work).path(stage_of, wildcards)
        named = {**wildcards, "case_hash": str(old["case_hash"])}
        baselines = Path(target).parent.name == found[0].split("/")[3]
        if len(found) == 1 and not baselines and study_renders(validated, work, stage_of, named):
            target = found[0]  # a study's case, whose input today's code renders alike
        if len(found) > 1:  # one label, several inputs: the thesis study's is today's name
            folder = Path(target).parent.name
            ours = todays_case(found, members, folder, (stage_of, validated, wildcards), work)
            if not ours:
                names = ", ".join(n.split("/")[3] for n in found)
                raise ValueError(
                    f"{archive_path}: {stage_case} names {len(found)} archived cases ({names}), "
                    f"none of them the archive config's input today ({folder}): name one"
                )
            old = pd.read_csv(io.BytesIO(members[ours])).iloc[0]
        run_snakemake(work, target, stage_case)
        new = pd.read_csv(work / fidelity_folder(validated["fidelity"]) / target).iloc[0]
    finally:
        if scratch is not None and not keep:
            shutil.rmtree(scratch, ignore_errors=True)
    where = work if keep or workdir else f"{work} (removed; --keep keeps it)"
    identical, report = compare(old, new, stage_case, where)
    return identical, left_out_note(left_out) + report


def left_out_note(keys: list[str]) -> str:
    """The line a rerun's report opens with when it left out archive config keys."""
    known = ", ".join(keys)
    return (
        f"the archive's config keys today's schema does not know, left out: {known}\n"
        if keys
        else ""
    )


def write_archived_studies(work: Path, members: dict) -> None:
    """The archive's study files in place of today's, so that a study's case is found by the
    overlay that made it."""
    studies_dir = work / "config/studies"
    for path in studies_dir.glob("*.yaml"):
        path.unlink()
    for name, data in members.items():
        if name.startswith("config/studies/") and name.endswith(".yaml") and name.count("/") == 2:
            (studies_dir / Path(name).name).write_bytes(study_under_todays_keys(data, work))


def study_under_todays_keys(study_file: bytes, work: Path) -> bytes:
    """An archived study file whose overlay holds only keys today's schema knows, under their
    names of today."""
    study = yaml.safe_load(study_file)
    overlay = study.get("config") if isinstance(study, dict) else None
    if not isinstance(overlay, dict):
        return study_file
    kept = todays_keys(overlay, work / SCHEMA)[0]
    if kept == overlay:
        return study_file
    return yaml.safe_dump({**study, "config": kept}, sort_keys=False).encode()


def study_renders(config: dict, work: Path, stage, wildcards: dict) -> bool:
    """Whether some config of the archive (the baseline's or a study variant's) renders the
    case of `wildcards` (its folder's `case_hash` among them) with that hash today."""
    from sievedem import studies
    from sievedem.run.plan import Plan

    try:
        Plan(config, work, lambda: studies.all_variants(config, work)).params(stage, wildcards)
    except ValueError:  # no config of the archive renders that input today
        return False
    return True


def todays_case(found: list[str], members: dict, folder: str, case: tuple, work) -> str | None:
    """Of the archived case tables `found` (one label, several inputs), the one of today's
    folder name, or, where a template edit renamed every folder, the one whose in.liggghts
    today's code renders alike for `case` (stage, config, wildcards); None if neither."""
    ours = [n for n in found if n.split("/")[3] == folder]
    if not ours:
        script = todays_script(*case, work).encode()
        ours = [n for n in found if members.get(_beside(n, "in.liggghts")) == script]
    return ours[0] if ours else None


def todays_script(stage, config: dict, wildcards: dict, work: Path) -> str:
    """The in.liggghts today's code renders for the case of `wildcards` under `config`."""
    from sievedem.run import liggghts
    from sievedem.run.plan import case_params
    from sievedem.run.stage import template_params

    params = case_params(stage, config, {k: str(v) for k, v in wildcards.items()})
    return liggghts.render((work / stage.template_path).read_text(), template_params(params))


def _beside(member: str, name: str) -> str:
    """The archive member `name` in the same case folder as `member`."""
    return f"{member.rsplit('/', 1)[0]}/{name}"


def _scalar(value):
    """A table cell as Python (numpy scalars have .item())."""
    return value.item() if hasattr(value, "item") else value


def validated_config(work: Path, config: dict) -> dict:
    """`config` validated (defaults filled) as the workflow in `work` validates it."""
    import copy

    from sievedem.config import validate_config

    return validate_config(copy.deepcopy(config), work / SCHEMA)


# Snakemake's lines that say how the case is getting on
PROGRESS = ("rule ", "localrule ", "Finished job", "steps (", "Error", "Nothing to be done")


def run_snakemake(work: Path, target: str, stage_case: str) -> None:
    """Snakemake for `target` in `work`, its progress lines echoed to stderr as they come;
    RuntimeError with its last lines if it fails."""
    start = time.monotonic()
    lines: list[str] = []
    with subprocess.Popen(
        [sys.executable, "-m", "snakemake", "-j1", target],
        cwd=work,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        errors="replace",
    ) as proc:
        for line in proc.stdout:
            lines.append(line.rstrip())
            if line.startswith(PROGRESS):
                print(f"[{time.monotonic() - start:5.0f} s] {line.rstrip()}", file=sys.stderr)
    if proc.returncode:
        tail = "\n".join(lines[-15:])
        raise RuntimeError(f"rerun of {stage_case} failed in {work}:\n{tail}")


def compare(old, new, stage_case: str, work) -> tuple[bool, str]:
    """The archived and the new row side by side; identical if every non-volatile value is."""
    columns = [c for c in old.index if c not in VOLATILE]
    rows, same = [], True
    for c in columns:
        a, b = old.get(c), new.get(c)
        equal = str(a) == str(b)
        same &= equal
        rows.append(f"{c:32} {str(a)[:24]:>24}  {str(b)[:24]:>24}  {'' if equal else 'DIFFERS'}")
    lines = [f"{stage_case} rerun in {work}", f"{'':32} {'archived':>24}  {'rerun':>24}", *rows]
    if str(old.get("input_sha256")) != str(new.get("input_sha256")):
        lines.append(
            "the input changed: today's code renders another in.liggghts for this case (or reads "
            "other meshes) from the same config, so the counts need not agree"
        )
    lines.append("identical: same input, same counts" if same else "NOT identical")
    return same, "\n".join(lines)
