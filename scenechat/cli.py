"""The `scenechat` command line (docs/interfaces.md, "Command line").

    scenechat [chat] [options]       talk to the robot (the embedded demo table by default)
    scenechat run SCRIPT... [opts]   play dialogue scripts; exit 0 only if every expectation held
    scenechat review FILE.rrd        summarise a recorded session
    scenechat export --fuzzydl PATH  write the learned scenes as a fuzzyDL knowledge base
    scenechat serve [options]        answer utterances from ROS 2 topics (robot side, no terminal)
    scenechat memory copy FROM TO    copy a memory between SQLite and PostgreSQL, verified

Exit status: 0 success, 1 an expectation failed, 2 a usage or input error (with one message).
"""

from __future__ import annotations

import argparse
import importlib.metadata
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TextIO, TypeVar

from scenechat import paths
from scenechat.chat import chat
from scenechat.dialogue import ScriptResult, Turn, play
from scenechat.errors import UsageError
from scenechat.grounding import DEFAULT_ENDPOINT, require_ros
from scenechat.memory import (
    IN_MEMORY,
    SceneMemory,
    copy_memory,
    is_server,
    masked,
    write_knowledge_base,
)
from scenechat.reasoner import ScenechatError
from scenechat.robot_link import ZENOH, check_ros_names, open_link
from scenechat.session import LiveLink, LiveOptions, Percepts, Session

N = TypeVar("N", int, float)
USAGE_ERROR = 2
EXPECTATION_FAILED = 1
COMMANDS = ("chat", "run", "review", "export", "serve", "memory")


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or (args[0] not in COMMANDS and args[0] not in ("-h", "--help", "--version")):
        args.insert(0, "chat")
    parser = _parser()
    options = parser.parse_args(args)
    try:
        status: int = options.handler(options)
    except ScenechatError as error:
        print(f"scenechat: {error}", file=sys.stderr)
        return USAGE_ERROR
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # the reader (e.g. `| head`) has gone: not an error of ours
        sys.stderr.close()
        return 0
    except Exception as error:  # one line for a person; details with SCENECHAT_DEBUG=1
        if os.environ.get("SCENECHAT_DEBUG") == "1":
            raise
        print(
            f"scenechat: internal error ({type(error).__name__}: {error}); what was learned is "
            "safe. Run again with SCENECHAT_DEBUG=1 for the details, and please report it.",
            file=sys.stderr,
        )
        return 70
    return status


# -- commands ------------------------------------------------------------------------------
def _chat(options: argparse.Namespace) -> int:
    check_ros_names(options)
    speech = _terminal() if options.percepts == "-" else None
    with (
        open_link(options) as link,
        _percepts(options, link) as percepts,
        Session(options, percepts) as session,
    ):
        return chat(
            session.manager,
            percepts=percepts.description,
            as_json=options.json,
            stdin=speech,
            history=paths.history(),
            on_prompt=session.ready,
        )


def _run(options: argparse.Namespace) -> int:
    check_ros_names(options)
    failed = 0
    with (
        open_link(options) as link,
        _percepts(options, link) as percepts,
        Session(options, percepts) as session,
    ):
        session.ready()
        for script in options.scripts:
            result = play(
                session.manager,
                Path(script),
                on_turn=lambda turn: _print_turn(turn, as_json=options.json),
            )
            failed += _report(result)
            if session.manager.finished:
                break
    return EXPECTATION_FAILED if failed else 0


def _serve(options: argparse.Namespace) -> int:
    from scenechat.serve import report_serve, serve  # noqa: PLC0415 - only this command serves
    from scenechat.voices import Voices  # noqa: PLC0415

    check_ros_names(options)
    with (
        open_link(options, serving=True) as link,
        _percepts(options, link) as percepts,
        Session(options, percepts) as session,
    ):
        assert link is not None
        session.ready()
        voices = None
        if options.hri:
            voices = Voices(
                session.manager,
                conversation=session.conversation,
                min_confidence=options.min_speech_confidence,
                report=report_serve,
            )
        return serve(
            session.manager,
            link=link,
            voices=voices,
            on_turn=lambda turn: _print_turn(turn, as_json=options.json),
            report=report_serve,
        )


ROS_OPTIONS = ("zenoh_connect", "ros_domain_id", "percepts_wait", "topic")


def _percepts(options: argparse.Namespace, link: LiveLink | None) -> Percepts:
    """The percepts of --percepts; over Zenoh, the ROS options need the `ros` extra."""
    if options.middleware == ZENOH and (
        any(getattr(options, name, None) is not None for name in ROS_OPTIONS)
        or (options.percepts or "").startswith("ros2:")
    ):
        require_ros()
    return Percepts(options.percepts, LiveOptions.from_options(options), link=link)


def _review(options: argparse.Namespace) -> int:
    from scenechat.viz import review  # noqa: PLC0415 - only this command reads recordings

    return review(Path(options.recording), web=options.web, port=options.port)


def _export(options: argparse.Namespace) -> int:
    memory_path = options.memory or str(paths.default_memory())
    if not is_server(memory_path) and memory_path != IN_MEMORY and not Path(memory_path).is_file():
        raise UsageError(f"memory {memory_path}: no such file; nothing to export")
    memory = SceneMemory.open(memory_path, robot=options.robot)
    try:
        count = write_knowledge_base(memory, Path(options.fuzzydl))
    finally:
        memory.close()
    print(f"wrote {count} scene{'s' if count != 1 else ''} to {options.fuzzydl}", file=sys.stderr)
    return 0


def _memory_copy(options: argparse.Namespace) -> int:
    report = copy_memory(options.source, options.target)
    scenes = report.counts["scenes"]
    print(
        f"copied {scenes} scene{'s' if scenes != 1 else ''} ({report.counts['examples']} "
        f"examples, {report.counts['acts']} acts) from {masked(options.source)} to "
        f"{masked(options.target)}; verified: every table's count and the classes' and "
        f"hierarchy's checksum {report.checksum[:16]} match",
        file=sys.stderr,
    )
    return 0


def _terminal() -> TextIO:
    """What the person types, when standard input carries the percepts."""
    try:
        return open("/dev/tty", encoding="utf-8", errors="surrogateescape")
    except OSError:
        raise UsageError(
            "with --percepts -, standard input carries the frames and what you say is read "
            "from the terminal, but there is none; use a .jsonl file for the frames instead"
        ) from None


def _print_turn(turn: Turn, *, as_json: bool) -> None:
    if as_json:
        print(turn.json_line(), flush=True)
    else:
        print(f"you> {turn.user}\nrobot: {turn.reply}", flush=True)


def _report(result: ScriptResult) -> int:
    for failure in result.failures:
        print(f"FAILED {failure.message()}", file=sys.stderr)
    held = result.expectations - sum(not f.internal for f in result.failures)
    print(
        f"{result.script}: {len(result.turns)} turns, {held} of {result.expectations} "
        "expectations held",
        file=sys.stderr,
    )
    return len(result.failures)


def _option_value(
    parse: Callable[[str], N], accept: Callable[[N], bool], expected: str
) -> Callable[[str], N]:
    """An argparse type: `parse`, then `accept`, else "expected ..., got ..."."""

    def checked(text: str) -> N:
        try:
            value = parse(text)
        except ValueError:
            value = None
        if value is None or not accept(value):
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}")
        return value

    return checked


_unit_interval = _option_value(float, lambda v: 0.0 < v <= 1.0, "a number in (0, 1]")
_degree = _option_value(float, lambda v: 0.0 <= v <= 1.0, "a degree in [0, 1]")
_count = _option_value(int, lambda v: v >= 0, "a whole number >= 0")


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds >= 0, got {text!r}") from None
    if not 0.0 <= value < 86_400.0:
        raise argparse.ArgumentTypeError(f"expected seconds >= 0 (under a day), got {text!r}")
    return value


def _endpoint(text: str) -> str:
    protocol, _, address = text.partition("/")
    if protocol not in ("tcp", "udp", "tls", "quic", "ws", "unixsock-stream") or not address:
        raise argparse.ArgumentTypeError(
            f"expected a Zenoh endpoint such as {DEFAULT_ENDPOINT}, got {text!r}"
        )
    return text


def _version() -> str:
    """The installed distribution's version: pyproject.toml is the one place it is written."""
    try:
        return importlib.metadata.version("scenechat")
    except importlib.metadata.PackageNotFoundError:
        return "(not installed)"


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="scenechat",
        description="Teach a robot tabletop scenes by example and ask it what it sees.",
    )
    parser.add_argument("--version", action="version", version=f"scenechat {_version()}")
    commands = parser.add_subparsers(dest="command", required=True)
    shared = argparse.ArgumentParser(add_help=False)
    shared.add_argument(
        "--percepts",
        metavar="PATH",
        help="a JSON frame file (.json), a JSON Lines stream of frames (.jsonl, followed as it"
        " grows), or - for a stream on standard input (default: the demo table)",
    )
    shared.add_argument(
        "--memory",
        metavar="PATH",
        help=f"learned scenes: an SQLite file (default {paths.default_memory()}; {IN_MEMORY}"
        " keeps nothing) or a PostgreSQL server several robots share, postgresql://...",
    )
    shared.add_argument(
        "--robot",
        metavar="NAME",
        help="who this robot is to a shared memory: each scene records who taught it, and"
        " undo takes back this robot's own changes (default: the host name)",
    )
    shared.add_argument("--record", metavar="PATH.rrd", help="write the session's recording here")
    shared.add_argument("--no-record", action="store_true", help="write no recording")
    shared.add_argument("--fuzziness", type=_unit_interval, metavar="PHI", help="phi, default 0.5")
    shared.add_argument(
        "--threshold", type=_unit_interval, metavar="THETA", help="theta, default 0.97"
    )
    shared.add_argument("--json", action="store_true", help="print one JSON object per turn")
    shared.add_argument(
        "--synonyms", metavar="PATH", help='words for types, as JSON: {"mug": "Cup"}'
    )
    shared.add_argument(
        "--arrows-above",
        type=_degree,
        default=0.1,
        metavar="DEGREE",
        help="draw relations above this degree as arrows in the recording (default 0.1)",
    )
    shared.add_argument(
        "--degree-plots",
        type=_count,
        default=100,
        metavar="N",
        help="plot the degrees of at most N learned scenes per turn, the best-matching"
        " (default 100; each costs the recording about 1 KB a turn)",
    )
    ros = shared.add_argument_group(
        "ROS 2 percepts (the 'ros' extra: pip install 'scenechat[ros]')"
    )
    ros.add_argument(
        "--zenoh-connect",
        type=_endpoint,
        metavar="ENDPOINT",
        help=f"the Zenoh router to connect to (default {DEFAULT_ENDPOINT}); never listens",
    )
    ros.add_argument(
        "--ros-domain-id",
        type=_count,
        metavar="N",
        help="the ROS 2 domain of rmw_zenoh's keys (default $ROS_DOMAIN_ID, else 0)",
    )
    ros.add_argument(
        "--percepts-wait",
        type=_seconds,
        metavar="S",
        help="how long an utterance waits for the first live frame (default 5)",
    )
    ros.add_argument(
        "--topic", metavar="TOPIC", help="the detections topic of a bag that has several"
    )
    ros.add_argument(
        "--middleware",
        choices=(ZENOH, "rclpy"),
        default=ZENOH,
        help="reach ROS 2 over Zenoh (default; no ROS installation needed) or as a node of the"
        " environment's rclpy, over whatever RMW it uses",
    )
    ros.add_argument(
        "--node-name", default="scenechat", metavar="NAME", help="the ROS 2 node's name"
    )
    ros.add_argument(
        "--ros-namespace", default="/", metavar="NS", help="the ROS 2 node's namespace"
    )
    chat_parser = commands.add_parser("chat", parents=[shared], help="talk to the robot")
    chat_parser.add_argument("--connect", metavar="URL", help="stream to a running rerun viewer")
    chat_parser.set_defaults(handler=_chat)
    run_parser = commands.add_parser("run", parents=[shared], help="play dialogue scripts")
    run_parser.add_argument("scripts", nargs="+", metavar="SCRIPT")
    run_parser.set_defaults(handler=_run)
    serve_parser = commands.add_parser(
        "serve", parents=[shared], help="answer utterances from ROS 2 topics (robot side)"
    )
    serve_parser.add_argument(
        "--ros-bridge",
        choices=("rmw_zenoh", "ros2dds"),
        default="rmw_zenoh",
        help="publish answers in rmw_zenoh's key form (default) or zenoh-bridge-ros2dds's",
    )
    serve_parser.add_argument(
        "--hri",
        action="store_true",
        help="also hear speech as ROS4HRI sends it (hri_msgs/LiveSpeech per voice)",
    )
    serve_parser.add_argument(
        "--min-speech-confidence",
        type=_degree,
        default=0.5,
        metavar="C",
        help="below this, ask to hear the speech again (default 0.5)",
    )
    serve_parser.set_defaults(handler=_serve)
    review_parser = commands.add_parser("review", help="summarise a recorded session")
    review_parser.add_argument("recording", metavar="FILE.rrd")
    review_parser.add_argument(
        "--web", action="store_true", help="serve the web viewer for it on 127.0.0.1 instead"
    )
    review_parser.add_argument(
        "--port", type=int, default=9090, help="web viewer port (default 9090; gRPC on port+1)"
    )
    review_parser.set_defaults(handler=_review)
    export_parser = commands.add_parser("export", help="write the memory for another reasoner")
    export_parser.add_argument(
        "--fuzzydl", metavar="PATH", required=True, help="write a fuzzyDL knowledge base here"
    )
    export_parser.add_argument(
        "--memory", metavar="PATH", help="the memory to export (a file or postgresql://...)"
    )
    export_parser.add_argument("--robot", metavar="NAME", help=argparse.SUPPRESS)
    export_parser.set_defaults(handler=_export)
    memory_parser = commands.add_parser("memory", help="manage memories")
    memory_commands = memory_parser.add_subparsers(dest="memory_command", required=True)
    copy_parser = memory_commands.add_parser(
        "copy", help="copy a memory between SQLite and PostgreSQL (either way), verified"
    )
    copy_parser.add_argument("source", metavar="FROM", help="an SQLite file or postgresql://...")
    copy_parser.add_argument("target", metavar="TO", help="a new SQLite file or an empty database")
    copy_parser.set_defaults(handler=_memory_copy)
    return parser


if __name__ == "__main__":
    sys.exit(main())
