"""Readers of what LIGGGHTS writes: massflow records, one-frame and multi-frame dumps, and body
centres of multisphere clumps (pandas imported where used: case jobs import this module)."""

from __future__ import annotations

from pathlib import Path


def read_massflow(path):
    """A `fix massflow/mesh ... file F writeTime` record: one row per crossing (a DataFrame of
    id, time, diameter, position, velocity; one row per sphere for multisphere clumps)."""
    import pandas as pd

    rows = []
    for line in Path(path).read_text().splitlines():
        words = line.split()
        if not words or not words[0].lstrip("-").replace(".", "", 1).isdigit():
            continue
        rows.append([float(w) for w in words])
    columns = ["id", "time_s", "diameter_m", "x", "y", "z", "vx", "vy", "vz"]
    if not rows:
        return pd.DataFrame(columns=columns)
    return pd.DataFrame(rows).iloc[:, : len(columns)].set_axis(columns, axis=1)


def read_dump(path):
    """A LIGGGHTS `dump custom` / `write_dump` snapshot as a DataFrame."""
    import numpy as np
    import pandas as pd

    lines = Path(path).read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    columns = lines[start].split()[2:]
    data = np.loadtxt(lines[start + 1 :], ndmin=2) if len(lines) > start + 1 else np.zeros((0, 0))
    return pd.DataFrame(data.reshape(-1, len(columns)), columns=columns)


def read_dump_frames(path):
    """Every frame of a `dump custom` file as one DataFrame, with the frame's `step` column."""
    import io

    import numpy as np
    import pandas as pd

    chunks, steps, columns = [], [], []
    for frame in Path(path).read_bytes().split(b"ITEM: TIMESTEP\n")[1:]:
        # step, "ITEM: NUMBER OF ATOMS", n, the box bounds (4 lines), "ITEM: ATOMS id ...", rows
        head = frame.split(b"\n", 8)
        columns = head[7].decode().split()[2:]
        n = int(head[2])
        if n:
            chunks.append(head[8] if head[8].endswith(b"\n") else head[8] + b"\n")
            steps.append(np.full(n, int(head[0])))
    if not chunks:
        return pd.DataFrame(columns=[*columns, "step"])
    rows = b"".join(chunks)
    # every row "v1 v2 ... vn \n", as LIGGGHTS writes it: n spaces a row, so a short or a long
    # row shows in the count, which pandas's C reader (a fifth of numpy's fromstring time on an
    # iron-ore track; the same doubles) would fill or refuse without saying which
    step = np.concatenate(steps)
    if rows.count(b" ") != step.size * len(columns) or rows.count(b"\n") != step.size:
        raise ValueError(f"{path}: a row of the dump is not {len(columns)} numbers")
    data = pd.read_csv(
        io.BytesIO(rows), sep=" ", header=None, usecols=range(len(columns)), dtype=float
    ).set_axis(columns, axis=1)
    return data.assign(step=step)


def read_bodies(path):
    """Body centres (x, y, z) from a one-frame dump: a clump's spheres (same `mol`) averaged."""
    table = read_dump(path)
    key = "mol" if "mol" in table else "id"
    return table.groupby(key, as_index=False)[["x", "y", "z"]].mean()


def read_body_frames(path, columns):
    """Body tracks from a multi-frame dump: step, body and the mean of `columns` over each
    body's spheres (a clump's `mol`, a sphere's `id`)."""
    return body_tracks(read_dump_frames(path), columns)


def body_tracks(frames, columns):
    """`read_body_frames` of frames already read (each sphere gets its `body` column)."""
    frames["body"] = frames["mol"] if "mol" in frames else frames["id"]
    return frames.groupby(["step", "body"], as_index=False)[list(columns)].mean()
