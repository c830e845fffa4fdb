"""`sievedem archive verify PATH`, `sievedem archive diff A B` and
`sievedem rerun ARCHIVE STAGE/CASE`."""

from __future__ import annotations

import argparse
import sys

from sievedem import archive


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="sievedem", description="sievedem result archives")
    sub = parser.add_subparsers(dest="command", required=True)
    arch = sub.add_parser("archive", help="check or compare result archives")
    actions = arch.add_subparsers(dest="action", required=True)
    verify = actions.add_parser("verify", help="check every checksum and that every cube opens")
    verify.add_argument("path")
    compare = actions.add_parser("diff", help="compare two archives' cubes variable by variable")
    compare.add_argument("a")
    compare.add_argument("b")
    again = sub.add_parser(
        "rerun", help="rerun one archived case with today's code; compare its counts"
    )
    again.add_argument("archive")
    again.add_argument("case", help="STAGE/CASE, e.g. preliminary/square_flat_n200_a45_r0")
    again.add_argument("--workdir", help="run in this folder, kept (default: a temporary one)")
    again.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = parser.parse_args(argv)
    try:
        if args.command == "rerun":
            from sievedem import rerun

            identical, report = rerun.rerun(args.archive, args.case, args.workdir, args.keep)
            print(report)
            return 0 if identical else 1
        return _run(args)
    except (archive.ArchiveError, ValueError, RuntimeError) as error:
        print(error, file=sys.stderr)
        return 1


def _run(args) -> int:
    if args.action == "verify":
        problems = archive.verify(args.path)
        for line in problems:
            print(f"FAILED {line}", file=sys.stderr)
        if not problems:
            print(f"{args.path}: every checksum matches and every cube opens")
        return 1 if problems else 0
    lines = archive.diff(args.a, args.b)
    for line in lines:
        print(line)
    if not lines:
        print("the archives are identical: config, cubes, coordinates and values")
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main())
