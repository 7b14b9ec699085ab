"""What the rerun web viewer reports about itself, read through its page handle.

The viewer's page keeps its `WebHandle` as `window._handle`; `viewer_state()` answers the Viewer
Control API's `GetViewerStateResponse` and `viewer_control(bytes)` performs one operation, both
as protobuf bytes (rerun's `viewer_control.proto`). The few fields used here are decoded by
hand, by field number, so that no protobuf package is needed:

    GetViewerStateResponse: recordings = 3, views = 5, loading = 7
    ViewerRecording: store_id = 1, timelines = 2, current_time = 3
    ViewerTimeline: timeline = 1 (Timeline: name = 1), time_range = 3 (min = 1, max = 2)
    TimeCursor: timeline = 1, time = 3 (TimelineTime: time = 1)
    ViewerView: view_id = 1, class = 2, name = 3, origin = 4, visible = 5, reports = 6
    ViewerReport: severity = 1, summary = 2, details = 3
    ViewerControlRequest: set_time_cursor = 6, run_command = 11
    SetTimeCursorRequest: timeline = 2, time = 3, play = 4
    RunCommandRequest: id = 1

(A `play = false` does not stop a file that is playing in 0.41: `hold_time` toggles play/pause
when the cursor keeps moving.)

A view's reports are the viewer's own account of what it failed to show (the red panel a
person sees, such as "Can only show one text document at a time"), which is what the screenshot
test checks rather than guessing from pixels.
"""

from __future__ import annotations

import base64
from dataclasses import dataclass
from time import sleep
from typing import Any

Fields = dict[int, list[Any]]

_READ_STATE = """(() => {
  const bytes = window._handle.viewer_state();
  let text = '';
  for (let i = 0; i < bytes.length; i++) text += String.fromCharCode(bytes[i]);
  return btoa(text);
})()"""

_CONTROL = """(async () => {
  const request = Uint8Array.from(atob('%s'), c => c.charCodeAt(0));
  await window._handle.viewer_control(request);
  return true;
})()"""

STARTED = "typeof window._handle !== 'undefined' && !window._handle.has_panicked()"
"""True once the viewer's wasm has loaded and its app has started."""


@dataclass(frozen=True)
class ViewReport:
    severity: str
    summary: str
    details: str


@dataclass(frozen=True)
class ViewState:
    name: str
    view_class: str
    origin: str
    visible: bool
    reports: tuple[ViewReport, ...]


@dataclass(frozen=True)
class ViewerState:
    views: tuple[ViewState, ...]
    loading: int
    """How many sources the viewer is still loading."""
    timelines: dict[str, tuple[int, int]]
    """Each timeline's (first, last) time in the active recording."""
    cursor: int | None
    """Where the time cursor is on its timeline."""


def _varint(data: bytes, at: int) -> tuple[int, int]:
    value = shift = 0
    while True:
        byte = data[at]
        at += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if not byte & 0x80:
            return value, at


def fields(data: bytes) -> Fields:
    """A protobuf message's fields by number: varints as ints, length-delimited as bytes."""
    found: Fields = {}
    at = 0
    while at < len(data):
        key, at = _varint(data, at)
        number, wire = key >> 3, key & 7
        value: Any
        if wire == 0:
            value, at = _varint(data, at)
        elif wire == 2:
            length, at = _varint(data, at)
            value, at = data[at : at + length], at + length
        elif wire == 1:
            value, at = data[at : at + 8], at + 8
        elif wire == 5:
            value, at = data[at : at + 4], at + 4
        else:
            raise ValueError(f"protobuf wire type {wire} is not handled")
        found.setdefault(number, []).append(value)
    return found


def _text(message: Fields, number: int) -> str:
    return bytes(message.get(number, [b""])[0]).decode()


def _message(message: Fields, number: int) -> Fields:
    return fields(message[number][0]) if number in message else {}


def parse_state(data: bytes) -> ViewerState:
    state = fields(data)
    views = []
    for raw in state.get(5, []):
        view = fields(raw)
        reports = tuple(
            ViewReport(_text(r, 1), _text(r, 2), _text(r, 3)) for r in map(fields, view.get(6, []))
        )
        views.append(
            ViewState(_text(view, 3), _text(view, 2), _text(view, 4), bool(view.get(5)), reports)
        )
    timelines: dict[str, tuple[int, int]] = {}
    cursor = None
    recordings = [fields(r) for r in state.get(3, [])]
    for recording in recordings[:1]:
        for timeline in map(fields, recording.get(2, [])):
            span = _message(timeline, 3)
            timelines[_text(_message(timeline, 1), 1)] = (
                _signed(span.get(1, [0])[0]),
                _signed(span.get(2, [0])[0]),
            )
        time = _message(_message(recording, 3), 3)
        cursor = _signed(time[1][0]) if 1 in time else None
    return ViewerState(tuple(views), len(state.get(7, [])), timelines, cursor)


def _signed(value: int) -> int:
    return value - (1 << 64) if value >= 1 << 63 else value


def _encode_varint(value: int) -> bytes:
    value &= (1 << 64) - 1
    out = bytearray()
    while True:
        byte = value & 0x7F
        value >>= 7
        if value:
            out.append(byte | 0x80)
        else:
            out.append(byte)
            return bytes(out)


def _field(number: int, payload: bytes | int) -> bytes:
    if isinstance(payload, int):
        return _encode_varint(number << 3) + _encode_varint(payload)
    return _encode_varint(number << 3 | 2) + _encode_varint(len(payload)) + payload


def set_time_request(timeline: str, time: int) -> bytes:
    """A `ViewerControlRequest` that moves the cursor to `time` on `timeline`."""
    cursor = _field(2, _field(1, timeline.encode())) + _field(3, _field(1, time))
    return _field(6, cursor)


TOGGLE_PLAY = _field(11, _field(1, b"recording.toggle_play_pause"))


def read_state(page: Any) -> ViewerState:
    """The viewer's state, from a `bench.devtools.Browser` page showing it."""
    return parse_state(base64.b64decode(page.evaluate(_READ_STATE)))


def _control(page: Any, request: bytes) -> None:
    page.evaluate(_CONTROL % base64.b64encode(request).decode())


def hold_time(page: Any, timeline: str, time: int, *, tries: int = 5) -> bool:
    """Move the cursor to `time` and keep it there (pausing playback); whether it held: the
    cursor read at `time` twice, two seconds apart."""
    for _ in range(tries):
        _control(page, set_time_request(timeline, time))
        sleep(1.0)
        first = read_state(page).cursor
        sleep(2.0)
        second = read_state(page).cursor
        if first == second == time:
            return True
        if first != second:  # still playing on: pause it, then place the cursor again
            _control(page, TOGGLE_PLAY)
    return False
