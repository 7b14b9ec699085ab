"""scenechat: teach a robot tabletop scenes by example and ask it what it sees.

The layers, each a subpackage with its own public surface, importing only those before it:
`scenechat.reasoner` (the exact fuzzy learner and recogniser) <- `scenechat.grounding`
(percepts) and `scenechat.memory` (what was learned) <- `scenechat.dialogue` (the
conversation) <- `scenechat.viz` (the recording) <- this package's own modules, which wire
them into the command line, the chat, `serve` and the pytest plugin.

Importing `scenechat` itself loads nothing else, so any layer can be used alone.
"""
