"""The LIGGGHTS runner: templates, real runs, and every way a run can fail."""

import math
import time
from pathlib import Path

import pytest

from conftest import ONE_MATERIAL
from sievedem.run import dumps, liggghts
from sievedem.run.liggghts import LiggghtsError

pytestmark = pytest.mark.liggghts

# A tiny real case: spheres in a closed box, gravity off; `{{speed}}` sets how they move.
BOX = (
    """
atom_style sphere
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block 0 0.02 0 0.02 0 0.02 units box
create_box 1 domain
neighbor 0.001 bin
neigh_modify delay 0
"""
    + "\n".join(ONE_MATERIAL)
    + """
timestep 1e-5
create_atoms 1 single 0.005 0.01 0.01 units box
create_atoms 1 single 0.015 0.01 0.01 units box
set group all diameter 0.002 density 2500
velocity all set {{speed}} 0 0
fix integrate all nve/sphere
{{extra}}
thermo_style custom step atoms ke
thermo 100
thermo_modify lost ignore norm no
run {{steps}}
write_dump all custom final.dump id x y z
"""
)


def params(**kw):
    return {"speed": 0.0, "extra": "", "steps": 500} | kw


def test_render_fills_placeholders():
    text = liggghts.render("a {{x}} b {{ y }} c {{x}}", {"x": 1.5, "y": [1, 2]})
    assert text == "a 1.5 b 1 2 c 1.5"


def test_render_names_missing_and_unused_parameters():
    with pytest.raises(LiggghtsError, match=r"case c1: .*missing \['y'\].*unused \['z'\]"):
        liggghts.render("{{x}} {{y}}", {"x": 1, "z": 2}, case="c1")


def test_parse_thermo_reads_every_block():
    text = "junk\nStep Atoms KinEng\n0 2 0\n100 2 1.5\nLoop time of 1\nStep Atoms KinEng\n200 1 1\n"
    rows = liggghts.parse_thermo(text)
    assert [r["Atoms"] for r in rows] == [2, 2, 1]


def test_a_good_run_moves_its_outputs_into_place(tmp_path):
    case_dir = tmp_path / "case"
    script = liggghts.render(BOX, params(), "good")
    result = liggghts.run_case(
        "good",
        case_dir,
        script,
        outputs=["final.dump"],
        stdout_log=tmp_path / "run.log",
        expected_bodies=2,
    )
    assert (case_dir / "final.dump").is_file()
    assert (case_dir / "in.liggghts").read_text() == script
    assert not (case_dir / ".work").exists()
    assert result.steps == 500 and result.atoms_final == 2
    assert result.liggghts_version.startswith("LIGGGHTS-PUBLIC 3.8")
    assert result.steps_per_s > 0
    # LIGGGHTS's own CPU, from the OS: some, and no more than its wall time (one serial process)
    assert 0 < result.cpu_time_s <= result.wall_time_s + 0.05
    assert "Loop time" in (tmp_path / "run.log").read_text()


def test_an_input_error_is_quoted_and_leaves_no_output(tmp_path):
    case_dir = tmp_path / "case"
    script = liggghts.render(BOX, params(extra="fix oops all no_such_style"), "bad-input")
    with pytest.raises(LiggghtsError) as err:
        liggghts.run_case("bad-input", case_dir, script, outputs=["final.dump"])
    message = str(err.value)
    assert message.startswith("case bad-input: LIGGGHTS exited with status 1")
    assert "ERROR" in message and "no_such_style" in message
    assert not (case_dir / "final.dump").exists()


def test_a_missing_file_error_reaches_us_from_stdout(tmp_path):
    # "ERROR on proc 0" errors appear on stdout only, log.liggghts stays empty
    script = liggghts.render(
        BOX, params(extra="fix wall all mesh/surface file none.stl type 1"), "no-mesh"
    )
    with pytest.raises(LiggghtsError, match=r"case no-mesh: .*ERROR"):
        liggghts.run_case("no-mesh", tmp_path / "case", script)


def test_lost_particles_fail_the_case(tmp_path):
    # 10 m/s out of a 20 mm box with fixed boundaries: LIGGGHTS drops them silently
    case_dir = tmp_path / "case"
    script = liggghts.render(BOX, params(speed=10.0), "leaky")
    with pytest.raises(LiggghtsError, match=r"case leaky: 2 particle\(s\) lost from the domain"):
        liggghts.run_case("leaky", case_dir, script, outputs=["final.dump"])
    assert not (case_dir / "final.dump").exists()


def test_losses_within_the_allowance_count_and_beyond_it_fail(tmp_path):
    script = liggghts.render(BOX, params(speed=10.0), "leaky")
    result = liggghts.run_case("leaky", tmp_path / "a", script, expected_bodies=2, max_lost=2)
    assert result.atoms_lost == 2 and result.atoms_final == 0
    with pytest.raises(LiggghtsError, match=r"2 particle\(s\) lost .*at most 1 may be"):
        liggghts.run_case("leaky", tmp_path / "b", script, expected_bodies=2, max_lost=1)


def test_a_missing_expected_output_fails_the_case(tmp_path):
    script = liggghts.render(BOX, params(), "no-output")
    with pytest.raises(LiggghtsError, match="case no-output: LIGGGHTS wrote no result.txt"):
        liggghts.run_case("no-output", tmp_path / "case", script, outputs=["result.txt"])


def test_a_wrong_atom_count_fails_the_case(tmp_path):
    script = liggghts.render(BOX, params(), "short")
    with pytest.raises(LiggghtsError, match="case short: 2 of 3 particles were inserted"):
        liggghts.run_case("short", tmp_path / "case", script, expected_bodies=3)


def test_a_failed_rerun_keeps_nothing_stale(tmp_path):
    """After a good run, a failing rerun of the same case must not leave the old output."""
    case_dir = tmp_path / "case"
    liggghts.run_case("c", case_dir, liggghts.render(BOX, params(), "c"), outputs=["final.dump"])
    (case_dir / "final.dump").unlink()  # Snakemake removes outputs before rerunning a job
    with pytest.raises(LiggghtsError):
        liggghts.run_case(
            "c", case_dir, liggghts.render(BOX, params(speed=10.0), "c"), outputs=["final.dump"]
        )
    assert not (case_dir / "final.dump").exists()


def checked(script: str) -> str:
    """`script` with LIGGGHTS's time-step check printed in its thermo output."""
    return script.replace(
        "thermo_style custom step atoms ke",
        "fix dt_check all check/timestep/gran 100 0.5 0.5\n"
        "thermo_style custom step atoms ke f_dt_check[1]",
    )


def test_a_time_step_above_the_rayleigh_limit_fails_the_case(tmp_path):
    # LIGGGHTS's own check: 1e-5 s is about 8% of these 2 mm spheres' Rayleigh time
    script = checked(liggghts.render(BOX, params(), "coarse"))
    with pytest.raises(LiggghtsError, match=r"case coarse: the time step is 8% of the Rayleigh"):
        liggghts.run_case("coarse", tmp_path / "case", script, rayleigh_limit=0.05)
    liggghts.run_case("fine", tmp_path / "ok", script, rayleigh_limit=0.55)


def test_the_rayleigh_check_needs_its_thermo_column(tmp_path):
    script = liggghts.render(BOX, params(), "unchecked")
    with pytest.raises(LiggghtsError, match="no dt_check column"):
        liggghts.run_case("unchecked", tmp_path / "case", script, rayleigh_limit=0.55)


def test_a_run_with_no_thermo_rows_fails(tmp_path):
    script = liggghts.render(BOX, params(), "idle").replace("run 500", "")
    with pytest.raises(LiggghtsError, match="case idle: LIGGGHTS wrote no thermo rows"):
        liggghts.run_case("idle", tmp_path / "case", script)


def test_a_hanging_run_is_killed_at_its_time_limit(tmp_path):
    script = liggghts.render(BOX, params(steps=100_000_000), "hangs")
    with pytest.raises(LiggghtsError, match=r"case hangs: LIGGGHTS killed after 2 s of CPU, its"):
        liggghts.run_case("hangs", tmp_path / "case", script, timeout_s=2)
    assert not (tmp_path / "case" / "log.liggghts").exists()


def test_the_time_limit_counts_cpu_and_a_run_that_uses_none_is_stopped_as_stuck(tmp_path):
    """A case waiting for a core is not killed at its limit in wall time (a busy machine), but
    a process that uses no CPU is stopped after WALL_BACKSTOP times the limit, and says so."""
    fake = tmp_path / "liggghts"
    fake.write_text("#!/bin/sh\necho 'LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)'\nexec sleep 60\n")
    fake.chmod(0o755)
    start = time.perf_counter()
    stuck = r"case idle: LIGGGHTS killed after 2 s of wall time \(10x its CPU time limit\)"
    with pytest.raises(LiggghtsError, match=stuck + " without reaching that limit: stuck"):
        liggghts.run_case("idle", tmp_path / "case", "run 1", executable=str(fake), timeout_s=0.2)
    assert 2 <= time.perf_counter() - start < 10  # not at 0.2 s of wall time


def test_a_run_killed_by_a_signal_says_so(tmp_path):
    fake = tmp_path / "liggghts"
    fake.write_text("#!/bin/sh\necho 'LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)'\nkill -9 $$\n")
    fake.chmod(0o755)
    with pytest.raises(LiggghtsError, match=r"case sig: LIGGGHTS killed by signal 9 after \d+ s"):
        liggghts.run_case("sig", tmp_path / "case", "run 1", executable=str(fake))


# a stream inserting 10 bodies at a time while one leaves: the atom count never falls
STREAM_LOG = """LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)
Step Atoms KinEng
0 0 0
INFO: Particle insertion feed: inserted 10 particle templates (mass 1e-3) at step 1
 - a total of 10 particle templates (mass 1e-3) inserted so far.
100 10 1
INFO: Particle insertion feed: inserted 10 particle templates (mass 1e-3) at step 101
 - a total of 20 particle templates (mass 2e-3) inserted so far.
200 19 1
Loop time of 1 on 1 procs for 200 steps with 19 atoms
"""


def test_a_body_lost_while_the_stream_still_inserts_is_seen(tmp_path):
    fake = tmp_path / "liggghts"
    fake.write_text(f"#!/bin/sh\ncat <<'EOF'\n{STREAM_LOG}EOF\n")
    fake.chmod(0o755)
    run = dict(script="run 200", executable=str(fake), expected_bodies=20)
    with pytest.raises(LiggghtsError, match=r"case s: 1 particle\(s\) lost from the domain"):
        liggghts.run_case("s", tmp_path / "a", **run)
    assert liggghts.run_case("s", tmp_path / "b", max_lost=1, **run).atoms_lost == 1
    with pytest.raises(LiggghtsError, match="case s: 20 of 30 particles were inserted"):
        liggghts.run_case("s", tmp_path / "c", **{**run, "expected_bodies": 30})
    clumps = liggghts.run_case("s", tmp_path / "d", spheres_per_body=None, max_lost=None, **run)
    assert clumps.bodies_inserted == 20 and clumps.atoms_lost == 0  # mixed clumps: falls only


def mesh(tmp_path):
    """A real mesh with the record the geometry stage keeps beside it."""
    import trimesh

    from sievedem.geometry import plates

    path = tmp_path / "plate.stl"
    plates.save_stl(trimesh.creation.box((0.01, 0.01, 0.001)), path, "plate")
    return path


def test_a_truncated_mesh_is_refused_before_liggghts_runs(tmp_path):
    path = mesh(tmp_path)
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[: int(len(lines) * 0.45)]))
    script = liggghts.render(BOX, params(), "cut")
    with pytest.raises(
        LiggghtsError,
        match=r"case cut: mesh sieve.stl .* damaged or edited: \d+ "
        r"facets where the geometry stage wrote 12",
    ):
        liggghts.run_case("cut", tmp_path / "case", script, extra_files={"sieve.stl": path})
    assert not (tmp_path / "case").exists()


def test_an_edited_or_unrecorded_mesh_is_refused(tmp_path):
    path = mesh(tmp_path)
    text = path.read_text()
    at = text.index("vertex")
    path.write_text(text[:at] + "vertex 0.5" + text[text.index(" ", at + 7) :])  # one vertex moved
    script = liggghts.render(BOX, params(), "edited")
    with pytest.raises(LiggghtsError, match="checksum differs"):
        liggghts.run_case("edited", tmp_path / "case", script, extra_files={"sieve.stl": path})
    path.with_name("plate.stl.json").unlink()
    with pytest.raises(LiggghtsError, match="has no record of what the geometry stage wrote"):
        liggghts.run_case("edited", tmp_path / "case", script, extra_files={"sieve.stl": path})


def test_the_input_checksum_covers_every_file_the_script_reads(tmp_path):
    path = mesh(tmp_path)
    script = liggghts.render(BOX, params(), "sha")
    first = liggghts.run_case("sha", tmp_path / "a", script, extra_files={"sieve.stl": path})
    assert first.input_sha256 == liggghts.inputs_sha256(script, {"sieve.stl": path})
    import trimesh

    from sievedem.geometry import plates

    plates.save_stl(trimesh.creation.box((0.02, 0.01, 0.001)), path, "plate")
    second = liggghts.run_case("sha", tmp_path / "b", script, extra_files={"sieve.stl": path})
    assert second.input_sha256 != first.input_sha256


def test_a_case_runs_as_an_isolated_mpi_singleton(tmp_path, monkeypatch):
    """OpenMPI's default singleton start spawns an `orted` daemon beside every case (0.3 s of
    its start); the runner's environment starts none, and a user's own OMPI_MCA_* still win.
    Every run keeps OpenMPI's session folder in a temporary folder of its own, removed after
    it: every singleton uses the same jf.0/1 under the shared /tmp/ompi.<host>.<uid>, where one
    ending removed it while another was starting in it."""
    import contextlib
    import threading
    import time

    import psutil

    monkeypatch.setenv("OMPI_MCA_mtl", "^ofi")
    assert liggghts._serial_env()["OMPI_MCA_mtl"] == "^ofi"
    seen = set()
    script = liggghts.render(BOX, params(extra="shell sleep 1"), "isolated")
    run = threading.Thread(
        target=liggghts.run_case,
        args=("isolated", tmp_path / "case", script),
        kwargs=dict(outputs=["final.dump"], stdout_log=tmp_path / "run.log", expected_bodies=2),
    )
    run.start()
    sessions = set()
    while run.is_alive():
        for child in psutil.Process().children(recursive=True):
            with contextlib.suppress(psutil.NoSuchProcess, psutil.AccessDenied):
                seen.add(child.name())  # it may end while we look
                if child.name() == "liggghts":
                    sessions.add(child.environ().get("OMPI_MCA_orte_tmpdir_base"))
        time.sleep(0.05)
    assert "liggghts" in seen and "orted" not in seen
    (session,) = sessions
    assert session and "sievedem-mpi-" in session and not Path(session).exists()


def dump_frame(step, rows):
    head = (
        f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(rows)}\nITEM: BOX BOUNDS ff ff ff\n"
    )
    return head + "0 1\n0 1\n0 1\nITEM: ATOMS id x vz \n" + "".join(r + " \n" for r in rows)


def test_dump_frames_read_every_frame_and_refuse_a_broken_row(tmp_path):
    path = tmp_path / "track.dump"
    path.write_text(dump_frame(0, []) + dump_frame(50, ["1 0.5 -6.26", "2 -1e-3 0"]))
    frames = dumps.read_dump_frames(path)
    assert frames.to_dict("list") == {
        "id": [1.0, 2.0],
        "x": [0.5, -0.001],
        "vz": [-6.26, 0.0],
        "step": [50, 50],
    }
    for broken in (["1 0.5 -6.26", "2 -1e-3"], ["1 0.5 -6.26 7", "2 -1e-3 0"]):
        path.write_text(dump_frame(50, broken))
        with pytest.raises(ValueError, match="not 3 numbers"):
            dumps.read_dump_frames(path)


def test_a_non_finite_value_in_a_dump_is_named_by_column_and_step(tmp_path):
    frame = "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n"
    frame += "0 1\n0 1\n0 1\nITEM: ATOMS id x y z\n1 0.1 0.2 0.3\n2 0.1 {y2} 0.3\n"
    dump = tmp_path / "final.dump"
    dump.write_text(frame.format(step=0, y2="0.2") + frame.format(step=500, y2="-nan"))
    assert liggghts.non_finite_in(dump) == "final.dump: y = -nan at step 500 (line 22)"
    other = tmp_path / "passed.txt"
    other.write_text("# t n\n0.1 3\n0.2 inf\n")
    assert liggghts.non_finite_in(other) == "passed.txt line 3: inf"
    other.write_text("# information: 0.1 3\n")  # words that contain nan or inf are not numbers
    assert liggghts.non_finite_in(other) is None
    with pytest.raises(liggghts.LiggghtsError, match="case c: non-finite state: thermo KinEng"):
        liggghts.check_finite("c", [{"Step": 10.0, "KinEng": math.nan}], [])


def test_liggghts_that_cannot_start_is_one_line_saying_to_run_setup(tmp_path):
    assert liggghts.start_problem() is None  # the real one answers
    assert liggghts.start_problem(str(tmp_path / "none")) == (
        f"LIGGGHTS ({tmp_path / 'none'}) is not on PATH: run ./setup.sh"
    )
    fake = tmp_path / "liggghts"
    fake.write_text("#!/bin/sh\nexit 3\n")
    fake.chmod(0o755)
    assert liggghts.start_problem(str(fake)) == (
        f"{fake} does not answer as LIGGGHTS (exit 3): run ./setup.sh"
    )


def test_bodies_inserted_by_several_fixes_are_summed_each_at_its_last_total():
    log = (
        "INFO: Particle insertion feed0: inserted 6 particle templates (mass 1e-3) at step 1\n"
        " - a total of 6 particle templates (mass 1e-3) inserted so far.\n"
        "INFO: Particle insertion feed1: inserted 5 particle templates (mass 1e-3) at step 9\n"
        " - a total of 5 particle templates (mass 1e-3) inserted so far.\n"
        "INFO: Particle insertion feed1: inserted 4 particle templates (mass 1e-3) at step 10\n"
        " - a total of 9 particle templates (mass 1e-3) inserted so far.\n"
    )
    assert liggghts.inserted_bodies(log, [0, 15], None) == 15
