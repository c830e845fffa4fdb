"""Study dip_30_60 read further: is there a dip in the passed % between 30 and 60 deg? Within
the study's own cube, each cell's passed % at 45 and at 60 deg against 30 deg, the seeds as
the unit: a replicate runs the same insertion (its seed) at every angle, so the angles are
compared replicate by replicate (paired), and the contrasts get Benjamini-Hochberg q-values and
the three verdicts of a comparison (sievedem.studies.compare)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from sievedem import studies

if TYPE_CHECKING:
    import pandas as pd

OUTPUTS = {"table": "angle_contrasts.csv", "summary": "angle_contrasts.md"}
FROM_DEG = 30.0
TO_DEG = (45.0, 60.0)
QUANTITIES = ("passed_pct", "retained_pct")  # the question's passed %, then the manual count


def inputs(ctx) -> dict:
    return {"cube": ctx.cube("preliminary")}


def params(ctx) -> dict:
    return {}


def make(study, inputs, params, outputs, fidelity, log) -> None:
    import xarray as xr

    from sievedem.core import io

    rows = contrasts(xr.load_dataset(inputs["cube"]), study.equivalence_margin_pp)
    io.write_table(rows, outputs["table"], fidelity, log)
    with io.atomic_path(outputs["summary"]) as tmp:
        tmp.write_text(summary(study, rows, fidelity) + "\n")


def contrasts(ds, margin_pp: float) -> pd.DataFrame:
    """Per quantity, sieve and particle count: the % at 30 deg and at each later angle (seeds
    pooled), their difference with its 95% interval, p, q and verdict, paired by seed."""
    import itertools
    import math

    import pandas as pd

    from sievedem.studies import compare

    rows = []
    for quantity in QUANTITIES:
        name = studies.BY_REPLICATE[quantity]
        for shape, config, n in itertools.product(
            ds.shape.values, ds.sieve_config.values, ds.n_particles.values
        ):
            cell = {"shape": shape, "sieve_config": config, "n_particles": n}

            def counts(angle, cell=cell, name=name):
                at = cell | {"stroke_angle_deg": angle}
                k, n_ = (ds[f"{name}_{x}"].sel(at).values.astype(float) for x in "kn")
                return k, n_

            base = counts(FROM_DEG)
            for angle in TO_DEG:
                other = counts(angle)
                paired = len(base[0]) >= 2
                phi, df = compare.dispersion([other[0], base[0]], [other[1], base[1]])
                if not (df >= 1 and math.isfinite(phi)):  # unpaired and unmeasured: counting
                    phi, df = 1.0, math.inf
                result = compare.cell_test(other, base, phi, df, margin_pp, paired)
                rows.append(
                    {
                        "quantity": quantity,
                        "shape": shape,
                        "sieve_config": config,
                        "n_particles": int(n),
                        "from_deg": FROM_DEG,
                        "to_deg": angle,
                        "replicates": len(base[0]),
                        "from_pct": 100 * base[0].sum() / base[1].sum(),
                        "to_pct": 100 * other[0].sum() / other[1].sum(),
                        **compare.tested(result),
                        "verdict": "",
                    }
                )
    return compare.verdicts(pd.DataFrame(rows))


def summary(study, rows: pd.DataFrame, fidelity: str) -> str:
    """angle_contrasts.md: the passed % first (the question), then the retained %."""
    lines = [
        *studies.summary_head(study, "the dip between 30 and 60 deg, seed by seed"),
        f"Simulated by LIGGGHTS (fidelity {fidelity}); each replicate runs the same insertion "
        "at every angle, so an angle's difference from 30 deg is taken replicate by replicate "
        "(paired t, the seeds the unit), with Benjamini-Hochberg q-values over the rows below "
        f"and the verdicts of a comparison (equivalent: within +-{study.equivalence_margin_pp:g}"
        " pp by two one-sided tests).",
        "",
    ]
    for quantity, title in (("passed_pct", "Passed %"), ("retained_pct", "Retained %")):
        part = rows[rows.quantity == quantity]
        lines += [
            f"**{title}** (the question asks about the passed %)"
            if quantity == "passed_pct"
            else f"**{title}** (the thesis's manual count)",
            "",
            "| sieve | particles | from 30 deg | to | % there | difference pp (95% CI) | q "
            "| verdict |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for r in part.itertuples():
            lines.append(
                f"| {r.shape} {r.sieve_config} | {r.n_particles} | {r.from_pct:.1f} | "
                f"{r.to_deg:g} | {r.to_pct:.1f} | {r.difference_pp:+.1f} ({r.ci_low_pp:+.1f}, "
                f"{r.ci_high_pp:+.1f}) | {r.q_value:.2g} | {r.verdict} |"
            )
        lines.append("")
    return "\n".join(lines)
