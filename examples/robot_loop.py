"""scenechat inside a robot program: percepts in, utterances in, turns out.

A perception pipeline produces a frame now and then (here: a cup sliding along a table next to
two books); the person says something; the robot answers from the newest frame. Everything the
command line does is available like this: `DialogueManager` takes one utterance and returns one
`Turn`, and observers (the recorder, or your own logging) see every turn.

    .venv/bin/python examples/robot_loop.py                        # prints the conversation
    .venv/bin/python examples/robot_loop.py --record loop.rrd      # and records it
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from scenechat.dialogue import DialogueManager, TurnEvent
from scenechat.grounding import Frame, parse_frame
from scenechat.memory import IN_MEMORY, SceneMemory


def perceived(cup_x_m: float) -> Frame:
    """What the robot's perception would hand over: boxes with fuzzy types, no relations."""
    return parse_frame(
        {
            "objects": [
                {"id": "book1", "types": {"Book": 0.95}, "position": [0.0, 0.4, 0.02]},
                {"id": "book2", "types": {"Book": 0.8}, "position": [0.3, 0.4, 0.02]},
                {"id": "cup", "types": {"Cup": 0.9, "Bowl": 0.2}, "position": [cup_x_m, 0.4, 0.05]},
            ]
        },
        source=f"camera (cup at x = {cup_x_m} m)",
    )


def main(record: Path | None) -> int:
    memory = SceneMemory.open(IN_MEMORY)  # a file path keeps what it learns across runs
    robot = DialogueManager(memory, frame=perceived(0.6))
    recorder = None
    if record is not None:
        from scenechat.viz.recorder import open_recorder  # noqa: PLC0415 - only when asked

        recorder = open_recorder(record)
        robot.observe(recorder)

    def say(utterance: str) -> None:
        print(f"you> {utterance}")
        print(f"robot: {robot.handle(utterance).reply}")

    robot.observe(_log_turn)
    say("this is a cup beside the books")
    robot.set_frame(perceived(-0.3))  # the cup moved to the other side of the books
    say("what is this?")
    say("why?")
    say("call this a cup on the left")
    robot.set_frame(perceived(0.6))  # and back
    say("what is this?")
    say("where is the cup?")
    say("what do you know?")
    if recorder is not None:
        recorder.close()
    return 0


def _log_turn(event: TurnEvent) -> None:
    """An observer of your own: it sees every turn before its reply is shown."""
    turn = event.turn
    print(f"  [turn {turn.number}: {turn.intent}, {turn.ms:.2f} ms]")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--record", metavar="PATH.rrd", type=Path, help="record the session")
    sys.exit(main(parser.parse_args().record))
