"""The default layout a recording opens with: world, hierarchy, dialogue and degrees."""

from __future__ import annotations

from typing import Any

from scenechat.viz import paths


def default_blueprint() -> Any:
    import rerun.blueprint as rrb  # noqa: PLC0415 - rerun is imported only once recording starts

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="Table", origin=paths.WORLD),
            rrb.Vertical(
                rrb.Tabs(
                    rrb.GraphView(name="Scene hierarchy", origin=paths.REDUCED_HIERARCHY),
                    rrb.GraphView(name="Every subsumption", origin=paths.FULL_HIERARCHY),
                ),
                rrb.TimeSeriesView(name="Recognition degrees", origin=paths.RECOGNITION),
            ),
            rrb.Vertical(
                rrb.TextLogView(name="Dialogue", origin=paths.DIALOGUE),
                rrb.TextDocumentView(name="Classes", origin=paths.CLASSES),
                row_shares=[3, 1],
            ),
            column_shares=[2, 2, 1.5],
        ),
        collapse_panels=True,
    )
