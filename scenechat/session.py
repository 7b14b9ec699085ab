"""One session's wiring: the percepts, the memory, the manager and the recording.

Every front end (chat, run, serve) opens the same `Session`, so they share one meaning of
`--percepts`, `--memory`, `--record` and the rest, and close things in the same order:
recording first (its last turn flushed), then the memory.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

from scenechat import paths
from scenechat.dialogue import DialogueManager
from scenechat.errors import UsageError
from scenechat.grounding import (
    DEFAULT_DEMO_SCENE,
    DEFAULT_ENDPOINT,
    DEFAULT_SYNONYMS,
    BagReplay,
    Frame,
    FrameStream,
    LiveFrameSource,
    NoPerceptsYetError,
    Reporter,
    ZenohFrameSource,
    demo_frame,
    domain_id_from_env,
    is_bag,
    load_frame,
)
from scenechat.language import default_reader
from scenechat.memory import SceneMemory
from scenechat.viz import Recorder, open_recorder


class Session:
    """The memory, the manager and the recorder of one command, closed in the right order."""

    def __init__(self, options: argparse.Namespace, percepts: Percepts) -> None:
        memory_path = options.memory or str(paths.default_memory())
        if options.memory is None:
            paths.default_memory().parent.mkdir(parents=True, exist_ok=True)
        self.memory = SceneMemory.open(
            memory_path,
            fuzziness=options.fuzziness,
            threshold=options.threshold,
            robot=getattr(options, "robot", None),
        )
        for note in self.memory.overridden():
            print(f"scenechat: {note}", file=sys.stderr)
        if self.memory.upgrade_backup is not None:
            print(
                f"scenechat: memory {self.memory.location} was upgraded for this version; the"
                f" file as it was is kept as {self.memory.upgrade_backup}",
                file=sys.stderr,
            )
        self.manager = DialogueManager(
            self.memory,
            frame=percepts.frame,
            feed=percepts.feed,
            synonyms={**DEFAULT_SYNONYMS, **_synonyms(options.synonyms)},
            first_frame=percepts.first_frame,
        )
        self._ready = False
        self.recorder = _recorder(options)
        if self.recorder is not None:
            if isinstance(percepts.stream, LiveFrameSource | BagReplay):
                self.recorder.frames_dropped = percepts.frames_dropped
            self.manager.observe(self.recorder)
        self._percepts = percepts

    def conversation(self, voice: str) -> DialogueManager:
        """Another conversation over this session's memory, percepts and recording (a voice's)."""
        manager = DialogueManager(
            self.memory,
            frame=self.manager.world.frame,
            feed=self._percepts.feed,
            synonyms=self.manager.synonyms,
            first_frame=self._percepts.first_frame,
            voice=voice,
        )
        if self.recorder is not None:
            manager.observe(self.recorder)
        return manager

    def ready(self) -> None:
        """Start the slow background work: the language model and the recording's rerun.

        The chat on a terminal calls this once its prompt shows (started earlier, the threads
        hold the interpreter while prompt_toolkit sets up, and the prompt comes a second late);
        the other front ends at once. Until it is called, nothing is recorded."""
        if not self._ready:
            self._ready = True
            default_reader().warm_up()
            if self.recorder is not None:
                self.recorder.begin()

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
        deferred=True,
    )


STREAM_SUFFIXES = (".jsonl", ".ndjson")
FIRST_FRAME_WAIT_S = 2.0
ROS_PREFIX = "ros2:"
STALE_AFTER_S = 2.0
"""A live frame older than this is named with its age at the turn that uses it."""


@dataclass(frozen=True, slots=True)
class LiveOptions:
    """How to reach live ROS 2 percepts (the command line's ROS options)."""

    synonyms: Mapping[str, str] = field(default_factory=lambda: dict(DEFAULT_SYNONYMS))
    zenoh_connect: str = DEFAULT_ENDPOINT
    ros_domain_id: int | None = None
    percepts_wait_s: float = 5.0
    topic: str | None = None

    @classmethod
    def from_options(cls, options: argparse.Namespace) -> LiveOptions:
        return cls(
            synonyms={**DEFAULT_SYNONYMS, **_synonyms(options.synonyms)},
            zenoh_connect=getattr(options, "zenoh_connect", None) or DEFAULT_ENDPOINT,
            ros_domain_id=getattr(options, "ros_domain_id", None),
            percepts_wait_s=_or(getattr(options, "percepts_wait", None), 5.0),
            topic=getattr(options, "topic", None),
        )


Source = FrameStream | LiveFrameSource | BagReplay


class LiveLink(Protocol):
    """A transport that can subscribe to detections (ZenohLink, RclpyNode)."""

    description: str

    def detections(
        self, topic: str, *, synonyms: Mapping[str, str], report: Reporter
    ) -> LiveFrameSource: ...


class Percepts:
    """Where the percepts come from: the demo table, a frame file, or a stream of frames.

    `--percepts FILE.json` is one frame; `FILE.jsonl` (or `.ndjson`) is a JSON Lines stream,
    followed as it grows; `-` is a stream on standard input; `ros2:TOPIC` is live ROS 2
    detections over Zenoh; a rosbag2 bag (folder, `.mcap` or `.db3`) is replayed at its pace.
    """

    def __init__(
        self, option: str | None, live: LiveOptions | None = None, *, link: LiveLink | None = None
    ) -> None:
        """`link`, for `ros2:TOPIC`, is the transport to subscribe through (else a Zenoh
        session of the percepts' own)."""
        self.stream: Source | None = None
        self.first_frame: Callable[[], Frame] | None = None
        self._live = live or LiveOptions()
        self._link = link
        self._newest: Frame | None = None
        """The newest frame any conversation's feed took (they share the percepts)."""
        self._first: Frame | None = None
        """The first live frame, as a conversation that waited for it took it."""
        if option is None:
            self.frame = demo_frame(DEFAULT_DEMO_SCENE)
            self.description = f"the demo table (the paper's scene {DEFAULT_DEMO_SCENE})"
            return
        if option.startswith(ROS_PREFIX):
            self._open_ros(option[len(ROS_PREFIX) :])
            return
        if is_bag(Path(option)):
            self.stream = BagReplay(
                Path(option),
                topic=self._live.topic,
                synonyms=self._live.synonyms,
                report=report_percepts,
            )
            self.stream.wait_for_first(FIRST_FRAME_WAIT_S)
            self.frame = self.stream.latest() or Frame(objects=(), relations=None, source=option)
            self.description = f"the bag {option}, replayed at its recorded pace"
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

    def _open_ros(self, topic: str) -> None:
        live = self._live
        if not topic.strip("/"):
            raise UsageError("--percepts ros2:TOPIC needs a topic, such as ros2:/detections")
        domain = live.ros_domain_id if live.ros_domain_id is not None else domain_id_from_env()
        source: LiveFrameSource
        if self._link is not None:
            source = self._link.detections(topic, synonyms=live.synonyms, report=report_percepts)
            where = f"{source.topic} at {source.endpoint}"
            self.description = f"ROS 2 detections on {where}"
        else:
            source = ZenohFrameSource(
                topic,
                endpoint=live.zenoh_connect,
                domain_id=domain,
                synonyms=live.synonyms,
                report=report_percepts,
            )
            where = f"{source.topic} at {live.zenoh_connect}"
            self.description = f"ROS 2 detections on {where} (domain {domain})"
        self.stream = source
        self.frame = Frame(objects=(), relations=None, source=source.name)
        wait_s = live.percepts_wait_s

        def first_frame() -> Frame:
            known = self._first or self._newest  # another conversation took it first
            if known is not None:
                return known
            if source.wait_for_first(wait_s) and (frame := source.latest()) is not None:
                self._first = frame
                return frame
            raise NoPerceptsYetError(
                f"no percepts have come from {where} in {wait_s:g} s; is the detector"
                " publishing vision_msgs/msg/Detection3DArray there?"
            )

        self.first_frame = first_frame

    @property
    def feed(self) -> Callable[[], Frame | None] | None:
        """For one conversation: the newest frame when it has not had it yet, else None.
        Each conversation asks for its own feed, so that several share the percepts."""
        if self.stream is None:
            return None
        had: list[Frame | None] = [self._newest]  # a new conversation starts with the table

        def newer() -> Frame | None:
            frame = self._take()
            if frame is not None:
                self._newest = frame
            if self._newest is None or self._newest is had[0]:
                return None
            had[0] = self._newest
            return self._newest

        return newer

    @property
    def frames_dropped(self) -> Callable[[], int] | None:
        """The live source's count of frames a newer one replaced before a turn took them."""
        stream = self.stream
        return (lambda: stream.slot.dropped) if stream is not None else None

    def _take(self) -> Frame | None:
        stream = self.stream
        assert stream is not None
        frame = stream.latest()
        age = stream.slot.age_s()
        if isinstance(stream, LiveFrameSource) and age is not None and age > STALE_AFTER_S:
            report_percepts(
                f"the percepts are {age:.1f} s old: nothing new has come from {stream.topic} at"
                f" {stream.endpoint}; going on with the last frame it sent"
            )
        return frame

    def __enter__(self) -> Percepts:
        return self

    def __exit__(self, *_: object) -> None:
        if self.stream is not None:
            self.stream.close()
            skipped = getattr(self.stream, "skipped", 0)
            if skipped:
                report_percepts(
                    f"{skipped} message{'s' if skipped != 1 else ''} from {self.stream.name}"
                    f" {'were' if skipped != 1 else 'was'} skipped in all (each kind of problem"
                    " was described once, above)"
                )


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


def _or(value: float | None, default: float) -> float:
    return default if value is None else value
