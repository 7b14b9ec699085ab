"""`python -m scenechat.language build | train | evaluate | table`: the language's maintenance.

- build: put sources/forms.toml and sources/batches/*.toml together into language.toml;
- train: build the reader's trained files (the weights and the neighbours' vectors) into the
  package's trained/ folder, which ships with it, so no user's machine trains at run time;
- evaluate: score the held-out sets and leave each batch out in turn (`--help` there);
- table: print the README's table of what scenechat understands.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m scenechat.language", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("build", help="write language.toml from the sources")
    commands.add_parser("train", help="build the shipped trained files")
    commands.add_parser("table", help="print the README's table")
    evaluate = commands.add_parser("evaluate", help="held-out and leave-one-batch-out figures")
    evaluate.add_argument("--corpus", action="append", default=None, help="a held-out set")
    evaluate.add_argument("--folds", action="store_true", help="leave each batch out in turn")
    evaluate.add_argument("--out", default=None, help="write the figures as JSON here")
    args = parser.parse_args(argv)
    if args.command == "build":
        from scenechat.language.sources import build  # noqa: PLC0415

        print(f"wrote {build()}")
        return 0
    if args.command == "table":
        from scenechat.language.description import Description  # noqa: PLC0415

        print(Description.shipped().readme_table())
        return 0
    if args.command == "train":
        from scenechat.language.training import train  # noqa: PLC0415

        for path in train():
            print(f"wrote {path}")
        return 0
    from scenechat.language.evaluation import evaluate as run_evaluation  # noqa: PLC0415

    return run_evaluation(corpora=args.corpus, folds=args.folds, out=args.out)


if __name__ == "__main__":
    sys.exit(main())
