"""Entity paths of the recording, in one place (INTERFACES.md, "Recording")."""

from __future__ import annotations

TIMELINE = "turn"
DIALOGUE = "/dialogue"
OBJECTS = "/world/objects"
RELATIONS = "/world/relations"
SCENE = "/world/scene"
HIERARCHY = "/hierarchy"
RECOGNITION = "/recognition"
CLASSES = "/classes"
TIMING = "/timing/ms"
APPLICATION_ID = "scenechat"
