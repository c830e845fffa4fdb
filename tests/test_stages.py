"""Each stage's case declared once (sievedem.stages)."""

from types import SimpleNamespace

from snakemake.iocontainers import Namedlist

from sievedem import stages


def test_every_case_path_comes_from_the_declaration():
    s = stages.TUBE
    wc = dict(
        particle_type="iron_ore", sieve="oval", release="batch", restitution="0.2",
        friction="0.7", replicate="1",
    )  # fmt: skip
    assert s.wildcards == tuple(wc)
    assert s.case_dir.format(**wc) == "results/sims/tube/iron_ore_oval_batch_e0.2_mu0.7_r1"
    assert s.log.format(**wc) == "results/logs/tube/iron_ore_oval_batch_e0.2_mu0.7_r1.log"
    assert s.benchmark.startswith("results/benchmarks/tube/")
    assert set(s.kept) <= set(s.outputs) and s.template_path == "workflow/templates/tube.liggghts"


def test_a_case_job_hands_its_rule_to_the_stage_run():
    inputs = Namedlist(fromdict={"template": "t.liggghts", "box": "b.stl", "sieve": "s.stl",
                                 "counting_plane": "c.stl"})  # fmt: skip
    job = SimpleNamespace(
        input=inputs,
        wildcards=Namedlist(fromdict={"shape": "oval"}),
        params=SimpleNamespace(
            case={"n_particles": 3}, case_dir="results/sims/x", fidelity="smoke"
        ),
        output=["results/sims/x/case.csv"],
        log=["results/logs/x.log"],
        resources=SimpleNamespace(runtime=2),
    )
    seen = stages.job_case(
        job, stages.PRELIMINARY_INSERTION, lambda **kw: kw, stage=stages.PRELIMINARY_INSERTION
    )
    assert seen["files"] == {
        "box.stl": "b.stl",
        "sieve.stl": "s.stl",
        "counting_plane.stl": "c.stl",
    }
    assert seen["stage"] is stages.PRELIMINARY_INSERTION and seen["timeout_s"] == 120
    assert seen["table"] == "results/sims/x/case.csv" and seen["planes"] is None
