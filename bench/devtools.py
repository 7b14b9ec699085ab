"""Headless Chromium driven through its DevTools protocol, with the standard library only.

The rerun web viewer is a canvas app: there is no DOM to read. Chromium is started with
`--remote-debugging-port=0` on a private profile; it writes the port it chose into the profile
(`DevToolsActivePort`), and a small WebSocket client (RFC 6455: masked client frames, no
extensions) speaks the protocol's JSON messages over 127.0.0.1. One page session is attached
with `flatten`, so every command names it by its session id.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import socket
import struct
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

LOOPBACK = "127.0.0.1"
CHROMIUM_FLAGS = (
    "--headless=new",
    "--no-sandbox",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--ignore-gpu-blocklist",
    "--no-first-run",
    "--no-default-browser-check",
    "--disable-extensions",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--metrics-recording-only",
    f"--remote-debugging-address={LOOPBACK}",
    "--remote-debugging-port=0",
)


class DevToolsError(RuntimeError):
    """Chromium could not be started, or it answered a command with an error."""


def find_chromium() -> str | None:
    """Debian's `chromium`, or another Chromium/Chrome on the PATH (`$CHROMIUM` first)."""
    for name in (os.environ.get("CHROMIUM", ""), "chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name) if name else None
        if found:
            return found
    return None


class WebSocket:
    """A client WebSocket on loopback: text frames out, whole messages in."""

    def __init__(self, port: int, path: str, *, timeout_s: float = 120.0) -> None:
        self._sock = socket.create_connection((LOOPBACK, port), timeout=timeout_s)
        key = base64.b64encode(os.urandom(16)).decode()
        request = (
            f"GET {path} HTTP/1.1\r\nHost: {LOOPBACK}:{port}\r\nUpgrade: websocket\r\n"
            f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n"
        )
        self._sock.sendall(request.encode())
        header = b""
        while b"\r\n\r\n" not in header:
            piece = self._sock.recv(4096)
            if not piece:
                raise DevToolsError("the DevTools endpoint closed during the WebSocket handshake")
            header += piece
        head, self._buffer = header.split(b"\r\n\r\n", 1)
        if b" 101 " not in head.split(b"\r\n", 1)[0]:
            raise DevToolsError(f"DevTools refused the WebSocket: {head[:200]!r}")

    def send(self, text: str) -> None:
        payload = text.encode()
        length = len(payload)
        if length < 126:
            header = struct.pack("!BB", 0x81, 0x80 | length)
        elif length < 1 << 16:
            header = struct.pack("!BBH", 0x81, 0x80 | 126, length)
        else:
            header = struct.pack("!BBQ", 0x81, 0x80 | 127, length)
        mask = os.urandom(4)
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
        self._sock.sendall(header + mask + masked)

    def receive(self) -> str:
        """The next whole text message (continuation frames joined, pings answered)."""
        message = b""
        while True:
            first, second = self._read(2)
            opcode, length = first & 0x0F, second & 0x7F
            if length == 126:
                (length,) = struct.unpack("!H", self._read(2))
            elif length == 127:
                (length,) = struct.unpack("!Q", self._read(8))
            payload = self._read(length)
            if opcode == 0x8:
                raise DevToolsError("Chromium closed the DevTools connection")
            if opcode == 0x9:  # ping: pong back, unmasked payload masked with zeros
                self._sock.sendall(struct.pack("!BB", 0x8A, 0x80 | length) + b"\0" * 4 + payload)
                continue
            message += payload
            if first & 0x80:
                return message.decode()

    def _read(self, count: int) -> bytes:
        while len(self._buffer) < count:
            piece = self._sock.recv(max(65536, count - len(self._buffer)))
            if not piece:
                raise DevToolsError("Chromium closed the DevTools connection")
            self._buffer += piece
        data, self._buffer = self._buffer[:count], self._buffer[count:]
        return data

    def close(self) -> None:
        self._sock.close()


class Browser:
    """One headless Chromium with one page; `with Browser(...) as page:` cleans up after."""

    def __init__(self, *, width: int = 1600, height: int = 1000, chromium: str | None = None):
        self.width, self.height = width, height
        self._chromium = chromium or find_chromium()
        if self._chromium is None:
            raise DevToolsError("no Chromium found: install Debian's `chromium` package")
        self._profile = tempfile.TemporaryDirectory(
            prefix="scenechat-chromium-", ignore_cleanup_errors=True
        )
        self._process: subprocess.Popen[bytes] | None = None
        self._socket: WebSocket | None = None
        self._session = ""
        self._next_id = 0

    def __enter__(self) -> Browser:
        profile = Path(self._profile.name)
        assert self._chromium is not None
        self._process = subprocess.Popen(
            [
                self._chromium,
                *CHROMIUM_FLAGS,
                f"--user-data-dir={profile}",
                f"--window-size={self.width},{self.height}",
                "about:blank",
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        port, path = self._endpoint(profile / "DevToolsActivePort")
        self._socket = WebSocket(port, path)
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        self._session = self.call("Target.attachToTarget", targetId=target, flatten=True)[
            "sessionId"
        ]
        self.call("Page.enable")
        self.call(
            "Emulation.setDeviceMetricsOverride",
            width=self.width,
            height=self.height,
            deviceScaleFactor=1,
            mobile=False,
        )
        return self

    def __exit__(self, *_: object) -> None:
        if self._socket is not None:
            self._socket.close()
        if self._process is not None:
            self._process.terminate()
            try:
                self._process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        # Chromium's helpers may still be writing the profile as the browser exits: once more
        # after a moment, and whatever then remains is left to the system's temporary files
        self._profile.cleanup()
        if Path(self._profile.name).exists():
            time.sleep(1.0)
            shutil.rmtree(self._profile.name, ignore_errors=True)

    def _endpoint(self, active_port: Path, timeout_s: float = 30.0) -> tuple[int, str]:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self._process is not None and self._process.poll() is not None:
                raise DevToolsError(f"Chromium exited at start (status {self._process.returncode})")
            lines = active_port.read_text().split() if active_port.exists() else []
            if len(lines) == 2:
                return int(lines[0]), lines[1]
            time.sleep(0.1)
        raise DevToolsError(f"Chromium did not open its DevTools port within {timeout_s:.0f} s")

    def call(self, method: str, **params: Any) -> dict[str, Any]:
        """Send one command and wait for its answer (events meanwhile are dropped)."""
        assert self._socket is not None
        self._next_id += 1
        message: dict[str, Any] = {"id": self._next_id, "method": method, "params": params}
        if self._session and not method.startswith("Target."):
            message["sessionId"] = self._session
        self._socket.send(json.dumps(message))
        while True:
            answer = json.loads(self._socket.receive())
            if answer.get("id") == self._next_id:
                if "error" in answer:
                    raise DevToolsError(f"{method}: {answer['error'].get('message')}")
                result: dict[str, Any] = answer.get("result", {})
                return result

    def navigate(self, url: str) -> None:
        self.call("Page.navigate", url=url)

    def evaluate(self, expression: str) -> Any:
        """The value of a JavaScript expression in the page (promises awaited)."""
        result = self.call(
            "Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True
        )
        if "exceptionDetails" in result:
            raise DevToolsError(f"in the page: {result['exceptionDetails'].get('text')}")
        return result.get("result", {}).get("value")

    def screenshot_png(self) -> bytes:
        data = self.call("Page.captureScreenshot", format="png")["data"]
        return base64.b64decode(data)
