"""Rebuild `fuzzysit-recognition.json.gz` from the shared fixture (run by hand, never by tests).

Keeps what the recognition cross-check needs (features, degrees, exceptions, a_of_b) and drops
the objects and relations, so the copy stays small. Usage:
    python tests/data/make_fuzzysit_fixture.py ../shared/fixtures/fuzzysit-recognition.json
"""

from __future__ import annotations

import gzip
import json
import sys
from pathlib import Path

KEPT_SCENE_KEYS = ("index", "features", "recognised_before", "recognised_after")


def main(source: str) -> None:
    data = json.loads(Path(source).read_text(encoding="utf-8"))
    slim = {
        "source": data["source"],
        "fuzziness": data["fuzziness"],
        "a_of_b": data["a_of_b"],
        "known_exceptions": data["known_exceptions"],
        "runs": [
            {
                "run": run["run"],
                "scenes": [{k: scene[k] for k in KEPT_SCENE_KEYS} for scene in run["scenes"]],
            }
            for run in data["runs"]
        ],
    }
    target = Path(__file__).with_name("fuzzysit-recognition.json.gz")
    with gzip.open(target, "wt", encoding="utf-8", compresslevel=9) as file:
        json.dump(slim, file, separators=(",", ":"))
    print(f"wrote {target} ({target.stat().st_size} bytes)")


if __name__ == "__main__":
    main(sys.argv[1])
