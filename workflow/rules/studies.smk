# Studies (config/studies/<name>.yaml, sievedem.studies): named variants of the study, each
# written beside the baseline in results/studies/<name>/ and compared with it cell by cell. A
# study's cases are named by their input, so those it shares with the baseline (or with
# another study) are the same folders, computed once.
if FROM_ARCHIVE:

    ruleorder: unpack_archive > study_cube
    ruleorder: unpack_archive > study_added_cost
    ruleorder: unpack_archive > optimise_proposals
    ruleorder: unpack_archive > optimise_results


rule study_cube:
    """results/studies/<study>/cubes/<stage>.nc: the study's cases, every sweep value."""
    localrule: True
    input:
        unpack(lambda wc: study_cube_inputs(wc.study, wc.stage)),
        study=lambda wc: STUDY_FILES[wc.study],
    output:
        "results/studies/{study}/cubes/{stage}.nc",
    log:
        "results/logs/studies/{study}/{stage}_cube.log",
    wildcard_constraints:
        stage="|".join(CUBE_RULES),
    params:
        action="study_cube",
        variants=lambda wc: [
            CUBE_RULES[wc.stage][1](v.config) for v in study_cube_variants(wc.study)
        ],
    script:
        "../scripts/study.py"


rule study_comparison:
    """A study against the baseline: comparison.csv, comparison.png and summary.md."""
    localrule: True
    input:
        study=lambda wc: STUDY_FILES[wc.study],
        cubes=lambda wc: [
            f"results/studies/{wc.study}/cubes/{s}.nc" for s in study_stages(wc.study)
        ],
        baselines=lambda wc: [f"results/cubes/{s}.nc" for s in study_stages(wc.study)],
    output:
        table=report(
            "results/studies/{study}/comparison.csv",
            caption="../report/study_comparison.rst",
            category="8 Studies",
            subcategory="{study}",
        ),
        figure=report(
            "results/studies/{study}/comparison.png",
            caption="../report/study_comparison.rst",
            category="8 Studies",
            subcategory="{study}",
        ),
        summary="results/studies/{study}/summary.md",
    log:
        "results/logs/studies/{study}/comparison.log",
    wildcard_constraints:
        study=studies_of_kind("compare"),
    params:
        action="study_comparison",
        stages=lambda wc: study_stages(wc.study),
        unchanged=lambda wc: study_unchanged(wc.study),
        dispersion=config["reproduction"]["seed_dispersion"],
        dpi=config["figures"]["dpi"],
        fidelity=FIDELITY,
    script:
        "../scripts/study.py"


rule study_screen:
    """A screen of several factors: sensitivity.csv, sensitivity.png and summary.md."""
    localrule: True
    input:
        study=lambda wc: STUDY_FILES[wc.study],
        cubes=lambda wc: [
            f"results/studies/{wc.study}/cubes/{s}.nc" for s in study_stages(wc.study)
        ],
    output:
        table=report(
            "results/studies/{study}/sensitivity.csv",
            caption="../report/study_screen.rst",
            category="8 Studies",
            subcategory="{study}",
        ),
        figure=report(
            "results/studies/{study}/sensitivity.png",
            caption="../report/study_screen.rst",
            category="8 Studies",
            subcategory="{study}",
        ),
        summary="results/studies/{study}/summary.md",
    log:
        "results/logs/studies/{study}/screen.log",
    wildcard_constraints:
        study=studies_of_kind("screen"),
    params:
        action="study_screen",
        stages=lambda wc: study_stages(wc.study),
        dpi=config["figures"]["dpi"],
        fidelity=FIDELITY,
    script:
        "../scripts/study.py"


checkpoint optimise_proposals:
    """A search's round of trials, proposed by its sampler after the earlier rounds' results."""
    localrule: True
    input:
        study=lambda wc: STUDY_FILES[wc.study],
        history=lambda wc: optimise_rounds(wc.study)[: int(wc.round)],
    output:
        "results/studies/{study}/rounds/proposals{round}.csv",
    log:
        "results/logs/studies/{study}/proposals{round}.log",
    wildcard_constraints:
        study=studies_of_kind("optimise"),
        round=r"\d+",
    params:
        action="optimise_proposals",
        round=lambda wc: int(wc.round),
        fidelity=FIDELITY,
    script:
        "../scripts/study.py"


checkpoint optimise_results:
    """A search's round read: each trial's objective and constraints from its cases."""
    localrule: True
    input:
        unpack(lambda wc: optimise_round_inputs(wc.study, int(wc.round))),
        study=lambda wc: STUDY_FILES[wc.study],
    output:
        "results/studies/{study}/rounds/results{round}.csv",
    log:
        "results/logs/studies/{study}/results{round}.log",
    wildcard_constraints:
        study=studies_of_kind("optimise"),
        round=r"\d+",
    params:
        action="optimise_results",
        stage=lambda wc: study_stages(wc.study)[0],
        trials=lambda wc: [
            CUBE_RULES[study_stages(wc.study)[0]][1](v.config)
            for v in optimise_trials(wc.study, int(wc.round))
        ],
        fidelity=FIDELITY,
    script:
        "../scripts/study.py"


rule study_optimise:
    """A search read: trials.csv, best.csv (best against baseline design), convergence, summary."""
    localrule: True
    input:
        study=lambda wc: STUDY_FILES[wc.study],
        rounds=lambda wc: optimise_rounds(wc.study),
        cubes=lambda wc: [
            f"results/studies/{wc.study}/cubes/{s}.nc" for s in study_stages(wc.study)
        ],
    output:
        trials=report(
            "results/studies/{study}/trials.csv",
            caption="../report/study_optimise.rst",
            category="8 Studies",
            subcategory="{study}",
        ),
        best=report(
            "results/studies/{study}/best.csv",
            caption="../report/study_optimise.rst",
            category="8 Studies",
            subcategory="{study}",
        ),
        figure=report(
            "results/studies/{study}/convergence.png",
            caption="../report/study_optimise.rst",
            category="8 Studies",
            subcategory="{study}",
        ),
        summary="results/studies/{study}/summary.md",
    log:
        "results/logs/studies/{study}/optimise.log",
    wildcard_constraints:
        study=studies_of_kind("optimise"),
    params:
        action="study_optimise",
        stage=lambda wc: study_stages(wc.study)[0],
        baseline_design=lambda wc: studies.baseline_design(study_of(wc.study), config),
        dpi=config["figures"]["dpi"],
        fidelity=FIDELITY,
    script:
        "../scripts/study.py"


rule study_added_cost:
    """results/studies/<study>/study_cost.csv: the cases it added, predicted beside measured."""
    localrule: True
    input:
        study=lambda wc: STUDY_FILES[wc.study],
        cubes=lambda wc: [
            f"results/studies/{wc.study}/cubes/{s}.nc" for s in study_stages(wc.study)
        ],
        model=in_workflow("resources/cost_model.csv"),
        table10=thesis_data("table10_best_parameters"),
    output:
        "results/studies/{study}/study_cost.csv",
    log:
        "results/logs/studies/{study}/cost.log",
    params:
        action="study_cost",
        variants=lambda wc: [v.config for v in study_variants(wc.study)[1]],
        baseline=plan_config(),
        stages=lambda wc: study_stages(wc.study),
        root=ROOT,
        fidelity=FIDELITY,
    script:
        "../scripts/study.py"


rule studies:
    """Every study in config/studies/ (or those --config studies=a,b names)."""
    localrule: True
    input:
        lambda wc: [f for n in study_selected() for f in study_outputs(n)],


checkpoint study_round:
    """One round of a study run in rounds (its module's ROUNDS): a table the next round reads."""
    localrule: True
    input:
        unpack(
            lambda wc: study_module(wc.study).round_inputs(
                StudyContext(wc.study), wc.part, int(wc.round)
            )
        ),
        study=lambda wc: STUDY_FILES[wc.study],
        # the round before, whose table chose this round's cases: a rerun of it reruns this one
        previous=lambda wc: previous_round(wc.study, wc.part, int(wc.round)),
        # the baseline's checkpoints the module's inputs read, each its own input, so that
        # Snakemake finds every checkpoint these inputs wait on in one pass (with them only
        # inside round_inputs, one at a time, a round once ran with its inputs unresolved)
        answers=lambda wc: round_answers(wc.study),
    output:
        "results/studies/{study}/rounds/{part}_round{round}.csv",
    log:
        "results/logs/studies/{study}/{part}_round{round}.log",
    params:
        action="study_round",
        settings=lambda wc: study_module(wc.study).round_params(
            StudyContext(wc.study), wc.part, int(wc.round)
        ),
        fidelity=FIDELITY,
    script:
        "../scripts/study.py"


# a study's own rule, one per study with a module (the same pattern for each): its module's
# inputs and params under the study's configs, and its outputs; with from_archive, the files
# the archive holds
for _name in [n for n in own_rule_studies() if archived_study(n)]:

    rule:
        """A study's own files (its module's outputs) from the archive named by from_archive."""
        name:
            f"unpack_study_{_name}"
        localrule: True
        input:
            FROM_ARCHIVE,
        output:
            [study_file(_name, f) for f in study_of(_name).module.OUTPUTS.values()],
        log:
            f"results/logs/studies/{_name}/unpack.log",
        params:
            action="unpack",
        script:
            "../scripts/report.py"


for _name in [n for n in own_rule_studies() if not archived_study(n)]:
    _module = study_of(_name).module

    rule:
        """A study's own outputs, made by its module (sievedem.studies.<name>.make)."""
        name:
            f"study_{_name}"
        localrule: True
        input:
            unpack(lambda wc, n=_name: study_module(n).inputs(StudyContext(n))),
            study=STUDY_FILES[_name],
        output:
            **{
                key: (
                    reported(study_file(_name, f), *_module.REPORTED[key])
                    if key in getattr(_module, "REPORTED", {})
                    else study_file(_name, f)
                )
                for key, f in _module.OUTPUTS.items()
            },
        log:
            f"results/logs/studies/{_name}/own.log",
        benchmark:
            f"results/benchmarks/studies/{_name}.tsv"
        params:
            action="own_outputs",
            settings=lambda wc, n=_name: study_module(n).params(StudyContext(n)),
            dpi=config["figures"]["dpi"],
            fidelity=FIDELITY,
        script:
            "../scripts/study.py"
