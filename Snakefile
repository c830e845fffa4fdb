# sievedem: the zero-gravity sieving DEM study, end to end. See README.md.
import sys

from snakemake.utils import min_version

from sievedem.config import ConfigError, validate_config

min_version("9.0")


configfile: "config/config.yaml"


try:
    validate_config(config, workflow.source_path("workflow/schemas/config.schema.yaml"))
except ConfigError as error:
    sys.exit(str(error))


include: "workflow/rules/common.smk"
include: "workflow/rules/theory.smk"
include: "workflow/rules/geometry.smk"
include: "workflow/rules/preliminary.smk"
include: "workflow/rules/tube.smk"
include: "workflow/rules/space.smk"
include: "workflow/rules/drop_test.smk"


rule all:
    default_target: True
    input:
        THEORY_TABLES,
        GEOMETRY_OUTPUTS,
        PRELIMINARY_OUTPUTS,
        TUBE_OUTPUTS,
        SPACE_OUTPUTS,
        DROP_TEST_TABLE,
