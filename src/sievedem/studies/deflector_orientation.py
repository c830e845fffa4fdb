"""Study deflector_orientation (Section 5.2, first recommendation; Section 3.2.2): does the
orientation in which an iron-ore body meets the tube's deflector change its flight angle?
Read from the tube cases' `flight.csv` (each clump's orientation before the deflector and its
flight angle after it, sievedem.stages.tube)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from sievedem import studies

if TYPE_CHECKING:
    import pandas as pd

FACE_BINS_DEG = (0.0, 30.0, 60.0, 90.0)  # face to the deflector: flat on, oblique, edge on
SLIDING_DEG = 10.0  # a flight this flat ran along the deflector ("would slide along its surface")
COLUMNS = ("flight_angle_deg", "long_axis_tilt_deg", "face_to_deflector_deg")
OUTPUTS = {"table": "orientation.csv", "figure": "orientation.png", "summary": "summary.md"}


def drop_cases(config: dict, table10: dict) -> list[dict]:
    """The tube cases the study reads under one of its configs: iron ore's single drops at
    Table 10's pair on the config's tube sieves, its preset's replicates (wildcards)."""
    from sievedem.core.preset import preset

    e, mu = table10["iron_ore"]
    return [
        {
            "particle_type": "iron_ore",
            "sieve": sieve,
            "release": "single",
            "restitution": e,
            "friction": mu,
            "replicate": str(r),
        }
        for sieve in config["tube"]["sieves"]
        for r in range(preset(config)["replicates"])
    ]


def cases(config: dict, table10: dict) -> list[tuple[str, str, dict]]:
    """The LIGGGHTS cases the study reads under one of its configs, as (part, stage, wildcards)."""
    return [("tube", "tube", wc) for wc in drop_cases(config, table10)]


def inputs(ctx) -> dict:
    """Each variant's flight tables (`variant<i>`)."""
    from sievedem.stages import tube

    return {
        f"variant{i}": [
            ctx.case_path(tube.STAGE, wc, tube.FLIGHT, v.config)
            for wc in drop_cases(v.config, ctx.table10)
        ]
        for i, v in enumerate(ctx.variants)
    }


def params(ctx) -> dict:
    return {"settings": [v.config["tube"]["insertion_orientation"] for v in ctx.variants]}


def archived(ctx) -> list[str]:
    """The drops' case tables, beside their flight tables (so that they rerun)."""
    import os

    from sievedem.stages import tube

    return [
        os.path.join(os.path.dirname(f), tube.STAGE.table)
        for files in inputs(ctx).values()
        for f in files
    ]


def make(study, inputs, params, outputs, fidelity, log) -> None:
    from sievedem.core import io

    flights = {setting: inputs[f"variant{i}"] for i, setting in enumerate(params["settings"])}
    table = bodies(flights)
    io.write_table(table, outputs["table"], fidelity, log)
    with io.atomic_path(outputs["summary"]) as tmp:
        tmp.write_text(summary(study, table) + "\n")
    with io.atomic_path(outputs["figure"]) as tmp:
        figure(table, tmp, params["dpi"])


def bodies(flights: dict[str, list[str]]) -> pd.DataFrame:
    """Every body of every case, per orientation setting (`insertion_orientation`): one row
    each with its case's replicate, its orientation and its flight angle; bodies that never
    met the deflector or never crossed the flight plane are left out."""
    import re

    import pandas as pd

    parts = []
    for setting, paths in flights.items():
        for path in paths:
            replicate = int(re.search(r"_r(\d+)_h[0-9a-f]+/", str(path)).group(1))
            table = pd.read_csv(path).dropna(subset=list(COLUMNS))
            parts.append(table.assign(insertion_orientation=setting, replicate=replicate))
    columns = ["insertion_orientation", "replicate", "body", *COLUMNS]
    return pd.concat(parts, ignore_index=True)[columns]


def _median_interval(values) -> tuple[float, float, float]:
    """The median and its 95% interval from the order statistics (binomial, normal approx.)."""
    import numpy as np

    x = np.sort(np.asarray(values, float))
    n = len(x)
    half = 1.96 * np.sqrt(n) / 2
    low, high = int(max(0, np.floor(n / 2 - half))), int(min(n - 1, np.ceil(n / 2 + half)))
    return float(np.median(x)), float(x[low]), float(x[high])


def by_setting(table: pd.DataFrame) -> pd.DataFrame:
    """Per orientation setting: bodies, the flight angle's median [95%], the share that slid
    along the deflector, and the Spearman correlation of flight angle with the face's angle."""
    import pandas as pd
    from scipy.stats import spearmanr

    rows = []
    for setting, part in table.groupby("insertion_orientation", sort=False):
        median, low, high = _median_interval(part.flight_angle_deg)
        varied = part.face_to_deflector_deg.std() > 1.0
        rho = spearmanr(part.face_to_deflector_deg, part.flight_angle_deg) if varied else None
        rows.append(
            {
                "insertion_orientation": setting,
                "bodies": len(part),
                "flight_angle_median_deg": median,
                "flight_angle_median_low_deg": low,
                "flight_angle_median_high_deg": high,
                "sliding_pct": 100.0 * (part.flight_angle_deg < SLIDING_DEG).mean(),
                "spearman_face_flight": float(rho.statistic) if rho else float("nan"),
                "spearman_p": float(rho.pvalue) if rho else float("nan"),
            }
        )
    return pd.DataFrame(rows)


def by_face(table: pd.DataFrame) -> pd.DataFrame:
    """The random setting's bodies in bins of the face's angle to the deflector: bodies and
    the flight angle's median [95%] in each."""
    import pandas as pd

    part = table[table.insertion_orientation == "random"]
    rows = []
    for start, end in zip(FACE_BINS_DEG[:-1], FACE_BINS_DEG[1:], strict=True):
        face = part.face_to_deflector_deg
        rows_in = part[(face >= start) & ((face < end) | (end == FACE_BINS_DEG[-1]))]
        if not len(rows_in):
            continue
        median, low, high = _median_interval(rows_in.flight_angle_deg)
        rows.append(
            {
                "face_from_deg": start,
                "face_to_deg": end,
                "bodies": len(rows_in),
                "flight_angle_median_deg": median,
                "flight_angle_median_low_deg": low,
                "flight_angle_median_high_deg": high,
            }
        )
    return pd.DataFrame(rows)


def difference_p(table: pd.DataFrame) -> float:
    """Mann-Whitney's two-sided p of the flight angles, random against template."""
    from scipy.stats import mannwhitneyu

    angle = table.groupby("insertion_orientation").flight_angle_deg
    if not {"random", "template"} <= set(angle.groups):
        return float("nan")
    return float(mannwhitneyu(angle.get_group("random"), angle.get_group("template")).pvalue)


def summary(study, table: pd.DataFrame) -> str:
    """summary.md: per setting, and for random orientations per face angle."""
    lines = [
        *studies.summary_head(study),
        "Simulated by LIGGGHTS (iron ore, single drops at Table 10's pair, the flight angle below",
        "the horizontal where a body crosses the flight plane, `tube.flight_plane_mm`):",
        "",
        "| insertion orientation | bodies | flight angle median [95%] (deg) | slid along the "
        f"deflector (< {SLIDING_DEG:g} deg) | Spearman, face angle vs flight (p) |",
        "|---|---|---|---|---|",
    ]
    for _, r in by_setting(table).iterrows():
        rho = (
            f"{r.spearman_face_flight:.2f} ({r.spearman_p:.1g})"
            if r.spearman_face_flight == r.spearman_face_flight  # not NaN
            else "none (one face angle)"
        )
        lines.append(
            f"| {r.insertion_orientation} | {int(r.bodies)} | {r.flight_angle_median_deg:.1f} "
            f"[{r.flight_angle_median_low_deg:.1f}, {r.flight_angle_median_high_deg:.1f}] "
            f"| {r.sliding_pct:.1f}% | {rho} |"
        )
    lines += [
        "",
        f"Random against template, Mann-Whitney p = {difference_p(table):.2g}.",
        "",
        "Random orientations by the face's angle to the deflector (0 = flat on):",
        "",
        "| face angle (deg) | bodies | flight angle median [95%] (deg) |",
        "|---|---|---|",
    ]
    for _, r in by_face(table).iterrows():
        lines.append(
            f"| {r.face_from_deg:g}-{r.face_to_deg:g} | {int(r.bodies)} | "
            f"{r.flight_angle_median_deg:.1f} [{r.flight_angle_median_low_deg:.1f}, "
            f"{r.flight_angle_median_high_deg:.1f}] |"
        )
    return "\n".join(lines)


def _face_medians(ax, faces: pd.DataFrame) -> None:
    """The random setting's median flight angle per face-angle bin, with its 95% interval."""
    if not len(faces):
        return
    median = faces.flight_angle_median_deg
    ax.errorbar(
        (faces.face_from_deg + faces.face_to_deg) / 2,
        median,
        [median - faces.flight_angle_median_low_deg, faces.flight_angle_median_high_deg - median],
        color="black",
        marker="s",
        capsize=4,
        label="random: median per 30 deg [95%]",
    )


def figure(table: pd.DataFrame, path, dpi: int) -> None:
    """Left: each body's flight angle against its face's angle to the deflector (random
    orientations as dots, the template's as crosses), the random bins' medians. Right: the
    flight angles' distribution per setting."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    colours = {"random": "tab:blue", "template": "tab:red"}
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.3), constrained_layout=True)
    for setting, part in table.groupby("insertion_orientation", sort=False):
        left.scatter(
            part.face_to_deflector_deg,
            part.flight_angle_deg,
            s=8 if setting == "random" else 20,
            marker="o" if setting == "random" else "x",
            alpha=0.5,
            color=colours.get(setting, "grey"),
            label=f"{setting} ({len(part)} bodies)",
        )
        right.hist(
            part.flight_angle_deg,
            bins=np.arange(-10, 92.5, 2.5),
            histtype="step",
            linewidth=1.6,
            density=True,
            color=colours.get(setting, "grey"),
            label=setting,
        )
    _face_medians(left, by_face(table))
    left.set_xlabel("face's normal to the deflector's normal at impact (deg; 0 = flat on)")
    left.set_ylabel("flight angle below the horizontal (deg)")
    left.set_xlim(0, 90)
    left.grid(alpha=0.3)
    left.legend(fontsize=8, loc="upper left")
    right.axvline(SLIDING_DEG, color="grey", linestyle=":", label=f"< {SLIDING_DEG:g} deg: slid")
    right.set_xlabel("flight angle below the horizontal (deg)")
    right.set_ylabel("share of bodies per degree")
    right.grid(alpha=0.3)
    right.legend(fontsize=8)
    fig.suptitle(
        "Iron ore at the tube's 45 deg deflector: orientation at impact and flight angle "
        "(simulated by LIGGGHTS, single drops, Table 10's pair)",
        fontsize=10,
    )
    fig.savefig(path, dpi=dpi, format="png")
    plt.close(fig)
