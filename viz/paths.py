"""Entity paths of the recording, in one place (INTERFACES.md, "Recording")."""

from __future__ import annotations

TIMELINE = "turn"
DIALOGUE = "/dialogue"
WORLD = "/world"
OBJECTS = "/world/objects"
RELATIONS = "/world/relations"
SCENE = "/world/scene"
HIERARCHY = "/hierarchy"
"""The full hierarchy: scene names as nodes, every pair with degree > 0 as a directed edge."""
REDUCED_HIERARCHY = "/hierarchy/reduced"
"""The readable view: edges a two-step chain explains are hidden; degrees label the edges."""
RECOGNITION = "/recognition"
CLASSES = "/classes"
TIMING = "/timing/ms"
APPLICATION_ID = "scenechat"
