"""Progress lines: done / total over the run, and the time left (sievedem.run.progress)."""

from sievedem.run import progress


def test_each_finished_case_says_how_far_the_run_is_and_a_checkpoints_case_counts(tmp_path):
    cases = ["results/sims/space/a_h1/case.csv", "results/sims/space/b_h2/case.csv"]
    first = progress.start(tmp_path, cases, {cases[0]: 60.0, cases[1]: 180.0}, cores=2)
    assert first == "[0/2] case jobs to run, about 2 min predicted on 2 cores"
    line = progress.finished(tmp_path, cases[0])
    assert line.startswith("[1/2] space/a_h1 done; ") and "min left" in line
    added = progress.finished(tmp_path, "results/sims/tube/c_h3/case.csv")  # a checkpoint's
    assert added.startswith("[2/3] tube/c_h3 done")
    assert progress.finished(tmp_path, cases[1]).endswith("the last case")
    assert progress.finished(tmp_path / "elsewhere", cases[1]) is None  # no run recorded
    # a run whose cases all wait on checkpoints still counts them as they finish
    assert progress.start(tmp_path, [], {}, cores=2).startswith("[0/0] case jobs known yet")
    assert progress.finished(tmp_path, cases[0]).startswith("[1/1] space/a_h1 done")


def test_the_runs_own_process_prints_the_lines_the_jobs_record(tmp_path, capsys):
    cases = ["results/sims/space/a_h1/case.csv", "results/sims/space/b_h2/case.csv"]
    progress.start(tmp_path, cases, {}, cores=2)
    follower = progress.Follower(tmp_path, poll_s=60)  # no timed poll: printed on stop
    progress.record(tmp_path, cases[0])  # a job's line, written where the run's process reads
    assert capsys.readouterr().err == ""  # a job prints nothing itself (SLURM: not seen)
    follower.print_new()
    progress.record(tmp_path, cases[1])
    follower.stop()
    said = capsys.readouterr().err.splitlines()
    assert [line.split(" done")[0] for line in said] == [
        "sievedem: [1/2] space/a_h1",
        "sievedem: [2/2] space/b_h2",
    ]


def test_cases_a_checkpoint_adds_count_in_the_total_once_they_are_known(tmp_path):
    cases = ["results/sims/space/a_h1/case.csv"]
    progress.start(tmp_path, cases, {cases[0]: 60.0}, cores=1)
    later = {"results/sims/space/b_h2/case.csv": 60.0, "results/sims/space/c_h3/case.csv": 60.0}
    progress.add(tmp_path, later)
    progress.add(tmp_path, later)  # known twice: counted once
    assert progress.finished(tmp_path, cases[0]).startswith("[1/3] space/a_h1 done")
    line = progress.finished(tmp_path, "results/sims/space/b_h2/case.csv")
    assert line.startswith("[2/3] space/b_h2 done") and "min left" in line
    progress.add(tmp_path, {"results/sims/space/b_h2/case.csv": 60.0})  # done: not again
    assert progress.finished(tmp_path, "results/sims/space/c_h3/case.csv").startswith("[3/3]")
