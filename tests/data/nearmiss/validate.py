#!/usr/bin/env python3
"""Validate nearmiss.jsonl: keys, kinds, counts, duplicates.

Usage: python3 validate.py [path/to/nearmiss.jsonl]
Exits 0 when clean, 1 on any error (all errors are printed).
"""
import json
import os
import sys
from collections import Counter

KINDS = (
    "question_with_this_is",
    "chat_about_names",
    "forget_rename_near",
    "edit_near",
    "requests_elsewhere",
    "boring_meta",
    "garbled",
    "ambiguous_reference",
)
MIN_PER_KIND = 40
MIN_TOTAL = 500
KEYS = {"text", "kind"}


def normalise(text):
    """Case-folded, whitespace-collapsed form used for duplicate detection."""
    return " ".join(text.casefold().split())


def main(argv):
    path = argv[1] if len(argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "nearmiss.jsonl")
    errors = []
    counts = Counter()
    seen = {}  # normalised text -> first line number
    total = 0

    try:
        with open(path, encoding="utf-8") as fh:
            lines = fh.read().split("\n")
    except (OSError, UnicodeDecodeError) as exc:
        print("ERROR: cannot read %s: %s" % (path, exc))
        return 1

    if lines and lines[-1] == "":
        lines.pop()  # trailing newline at end of file

    for no, raw in enumerate(lines, 1):
        if not raw.strip():
            errors.append("line %d: blank line" % no)
            continue
        try:
            obj = json.loads(raw)
        except json.JSONDecodeError as exc:
            errors.append("line %d: invalid JSON (%s)" % (no, exc))
            continue
        if not isinstance(obj, dict):
            errors.append("line %d: not a JSON object" % no)
            continue
        if set(obj) != KEYS:
            errors.append("line %d: keys must be exactly %s, got %s"
                          % (no, sorted(KEYS), sorted(obj)))
            continue
        text, kind = obj["text"], obj["kind"]
        if not isinstance(text, str) or not text.strip():
            errors.append("line %d: text must be a non-empty string" % no)
            continue
        if text != text.strip():
            errors.append("line %d: text has leading/trailing whitespace" % no)
        if not isinstance(kind, str) or kind not in KINDS:
            errors.append("line %d: unknown kind %r" % (no, kind))
            continue
        key = normalise(text)
        if key in seen:
            errors.append("line %d: duplicate of line %d: %r"
                          % (no, seen[key], text))
            continue
        seen[key] = no
        counts[kind] += 1
        total += 1

    for kind in KINDS:
        if counts[kind] < MIN_PER_KIND:
            errors.append("kind %s: %d lines, need at least %d"
                          % (kind, counts[kind], MIN_PER_KIND))
    if total < MIN_TOTAL:
        errors.append("total: %d valid lines, need at least %d"
                      % (total, MIN_TOTAL))

    for kind in KINDS:
        print("%-24s %4d" % (kind, counts[kind]))
    print("%-24s %4d" % ("total", total))

    if errors:
        for err in errors:
            print("ERROR: " + err)
        print("%d error(s)" % len(errors))
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
