"""One live Snakemake run per workflow folder (sievedem.run.claim)."""

import os
import subprocess

from sievedem.run import claim


def test_a_live_run_holds_its_folder_and_a_dead_ones_claim_is_taken_over(tmp_path):
    assert claim.claim(tmp_path, os.getpid(), "snakemake -j2") is None  # this process: alive
    refused = claim.claim(tmp_path, 999999, "snakemake -j1")
    assert f"another Snakemake run is alive in this folder (pid {os.getpid()}: snakemake -j2)" in (
        refused
    )
    claim.release(tmp_path, 999999)  # not its claim: it stays
    assert (tmp_path / claim.CLAIM).is_file()
    dead = subprocess.Popen(["true"])
    dead.wait()
    claim.release(tmp_path, os.getpid())
    assert claim.claim(tmp_path, dead.pid, "snakemake -j2") is None  # recorded, then it died
    assert claim.claim(tmp_path, os.getpid(), "snakemake -j2") is None  # a dead run's: taken
