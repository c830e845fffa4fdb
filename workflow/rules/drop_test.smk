# Virtual drop test (Section 2.4.1.1, Eq. 8): one real LIGGGHTS run per pellet type.

DROP_TEST_TABLE = "results/tables/virtual_drop_test.csv"


rule drop_test_case:
    input:
        template="workflow/templates/drop_test.liggghts",
    output:
        "results/sims/drop_test/{particle_type}/rebound.csv",
    params:
        case=lambda wc: drop_test_params(wc.particle_type),
        fidelity=FIDELITY,
    log:
        "results/logs/drop_test/{particle_type}.log",
    benchmark:
        "results/benchmarks/drop_test/{particle_type}.tsv"
    wildcard_constraints:
        particle_type="|".join(config["drop_test"]["particle_types"]),
    run:
        from sievedem import drop_test

        drop_test.run(wildcards.particle_type, params.case, input.template,
                      case_dir=f"results/sims/drop_test/{wildcards.particle_type}",
                      out_csv=output[0], stdout_log=log[0], fidelity=params.fidelity)


rule drop_test_table:
    input:
        expand("results/sims/drop_test/{particle_type}/rebound.csv",
               particle_type=config["drop_test"]["particle_types"]),
    output:
        DROP_TEST_TABLE,
    params:
        fidelity=FIDELITY,
    log:
        "results/logs/drop_test/table.log",
    run:
        from sievedem import drop_test

        drop_test.collect(list(input), output[0], params.fidelity)


def drop_test_params(particle_type):
    from sievedem import drop_test

    return drop_test.case_params(
        config["particle_types"][particle_type], config["drop_test"], config["materials"]
    )
