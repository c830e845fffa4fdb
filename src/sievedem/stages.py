"""Each simulation stage's case, declared once: where its case folders, logs and benchmarks
live and how a case is named from its wildcards. The rules, the modules and `sievedem rerun`
take every case path from here."""

from __future__ import annotations

import string
from dataclasses import dataclass


@dataclass(frozen=True)
class Stage:
    name: str  # results/sims/<name>/, results/logs/<name>/, results/benchmarks/<name>/
    label: str  # a case folder's name, its wildcards in braces in order
    table: str = "case.csv"  # the case's one-row table in its folder

    @property
    def wildcards(self) -> tuple[str, ...]:
        return tuple(f for _, f, _, _ in string.Formatter().parse(self.label) if f)

    def case_name(self, **wildcards) -> str:
        return self.label.format(**{k: wildcards[k] for k in self.wildcards})

    @property
    def case_dir(self) -> str:
        return f"results/sims/{self.name}/{self.label}"

    def case_file(self, file: str | None = None) -> str:
        return f"{self.case_dir}/{file or self.table}"

    @property
    def log(self) -> str:
        return f"results/logs/{self.name}/{self.label}.log"

    @property
    def benchmark(self) -> str:
        return f"results/benchmarks/{self.name}/{self.label}.tsv"


DROP_TEST = Stage("drop_test", "{particle_type}", table="rebound.csv")
PRELIMINARY = Stage(
    "preliminary", "{shape}_{sieve_config}_n{n_particles}_a{stroke_angle_deg}_r{replicate}"
)
PRELIMINARY_INSERTION = Stage(
    "preliminary_insertion",
    "{shape}_{sieve_config}_n{n_particles}_a{stroke_angle_deg}_v{insertion_speed_m_s}_r{replicate}",
)
TUBE = Stage("tube", "{particle_type}_{sieve}_{release}_e{restitution}_mu{friction}_r{replicate}")
SPACE = Stage("space", "{particle_type}_{sieve}_e{restitution}_mu{friction}_r{replicate}")
STAGES = {s.name: s for s in (DROP_TEST, PRELIMINARY, PRELIMINARY_INSERTION, TUBE, SPACE)}
