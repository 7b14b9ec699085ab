"""Everything rerun: the recording of a session and reading it back.

viz observes finished turns: the composition root opens a `Recorder` and hands it each turn
the dialogue manager finishes; a failing recording never breaks a conversation. Nothing
outside this package imports rerun.
"""

from scenechat.viz.recorder import Recorder, open_recorder
from scenechat.viz.review import review

__all__ = [
    "Recorder",
    "open_recorder",
    "review",
]
