"""One session's wiring: the percepts, the memory, the manager and the recording.

Every front end (chat, run, serve) opens the same `Session`, so they share one meaning of
`--percepts`, `--memory`, `--record` and the rest, and close things in the same order:
recording first (its last turn flushed), then the memory.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path

from scenechat import paths
from scenechat.dialogue import DialogueManager
from scenechat.errors import UsageError
from scenechat.grounding import (
    DEFAULT_DEMO_SCENE,
    DEFAULT_SYNONYMS,
    Frame,
    FrameStream,
    demo_frame,
    load_frame,
)
from scenechat.memory import SceneMemory
from scenechat.viz.recorder import Recorder, open_recorder


class Session:
    """The memory, the manager and the recorder of one command, closed in the right order."""

    def __init__(self, options: argparse.Namespace, percepts: Percepts) -> None:
        memory_path = options.memory or str(paths.default_memory())
        if options.memory is None:
            paths.default_memory().parent.mkdir(parents=True, exist_ok=True)
        self.memory = SceneMemory.open(
            memory_path, fuzziness=options.fuzziness, threshold=options.threshold
        )
        for note in self.memory.overridden():
            print(f"scenechat: {note}", file=sys.stderr)
        if self.memory.upgrade_backup is not None:
            print(
                f"scenechat: memory {memory_path} was upgraded for this version; the file as it"
                f" was is kept as {self.memory.upgrade_backup}",
                file=sys.stderr,
            )
        self.manager = DialogueManager(
            self.memory,
            frame=percepts.frame,
            feed=percepts.feed,
            synonyms={**DEFAULT_SYNONYMS, **_synonyms(options.synonyms)},
        )
        self.recorder = _recorder(options)
        if self.recorder is not None:
            self.manager.observe(self.recorder)

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *_: object) -> None:
        if self.recorder is not None:
            self.recorder.close()
        self.memory.close()


def _recorder(options: argparse.Namespace) -> Recorder | None:
    connect = getattr(options, "connect", None)
    if options.no_record and connect is None:
        return None
    path = None if options.no_record else Path(options.record or paths.default_recording())
    return open_recorder(
        path,
        connect_url=connect,
        arrows_above=options.arrows_above,
        degree_plots=options.degree_plots,
    )


STREAM_SUFFIXES = (".jsonl", ".ndjson")
FIRST_FRAME_WAIT_S = 2.0


class Percepts:
    """Where the percepts come from: the demo table, a frame file, or a stream of frames.

    `--percepts FILE.json` is one frame; `FILE.jsonl` (or `.ndjson`) is a JSON Lines stream,
    followed as it grows; `-` is a stream on standard input.
    """

    def __init__(self, option: str | None) -> None:
        self.stream: FrameStream | None = None
        if option is None:
            self.frame = demo_frame(DEFAULT_DEMO_SCENE)
            self.description = f"the demo table (the paper's scene {DEFAULT_DEMO_SCENE})"
            return
        if option == "-" or option.endswith(STREAM_SUFFIXES):
            self.stream = (
                FrameStream(sys.stdin, name="<stdin>", follow=False, report=report_percepts)
                if option == "-"
                else FrameStream.from_path(Path(option), report=report_percepts)
            )
            self.stream.wait_for_first(FIRST_FRAME_WAIT_S)
            self.frame = self.stream.latest() or Frame(objects=(), relations=None, source=option)
            where = "on standard input" if option == "-" else option
            self.description = f"the stream {where}"
            return
        self.frame = load_frame(Path(option))
        self.description = f"the frame in {option}"

    @property
    def feed(self) -> Callable[[], Frame | None] | None:
        return self.stream.latest if self.stream is not None else None

    def __enter__(self) -> Percepts:
        return self

    def __exit__(self, *_: object) -> None:
        if self.stream is not None:
            self.stream.close()


def _synonyms(option: str | None) -> dict[str, str]:
    """Words for types from a JSON file such as {"mug": "Cup", "tome": "Book"}."""
    if option is None:
        return {}
    path = Path(option)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise UsageError(f"synonyms {path}: cannot be read as JSON ({error})") from None
    if not isinstance(data, dict) or not all(
        isinstance(k, str) and isinstance(v, str) and v[:1].isupper() and v.isalnum()
        for k, v in data.items()
    ):
        raise UsageError(
            f'synonyms {path}: expected an object of words to type names, such as {{"mug": "Cup"}}'
        )
    return {k.casefold(): v for k, v in data.items()}


def report_percepts(message: str) -> None:
    print(f"scenechat: {message}", file=sys.stderr, flush=True)
