"""Shared material for the web-workspace tests: a workspace folder, a running server on an
ephemeral port of 127.0.0.1, and a small HTTP client that sends exactly what it is told."""

from __future__ import annotations

import http.client
import json
import shutil
import struct
import zlib
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

from case_helpers import EXAMPLES

from crashrecon.web import make_server, start_in_thread

#: Example cases copied into every test workspace (relative to examples/).
WORKSPACE_CASES = ("tbone-90deg-auto.yaml", "ricsac-style-60deg.yaml", "single-vehicle-brake-steer.yaml",
                   "imperial-units.yaml")


def tiny_png(width: int = 4, height: int = 3, *, pattern: bool = False) -> bytes:
    """A valid RGB PNG of the given size: white, or (``pattern``) a drawing-like picture of
    grey road edges, a dashed centre line and a dark frame, so that it shows as an underlay."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    def pixel(x: int, y: int) -> bytes:
        if not pattern:
            return b"\xff\xff\xff"
        if x < 2 or y < 2 or x >= width - 2 or y >= height - 2:
            return b"\x33\x33\x33"
        mid = height // 2
        if abs(y - mid + height // 4) < 2 or abs(y - mid - height // 4) < 2:
            return b"\x55\x55\x55"
        if abs(y - mid) < 1 and (x // 8) % 2 == 0:
            return b"\xd9\x77\x06"
        if abs(x - width // 2) < 2:
            return b"\x99\x99\xbb"
        return b"\xee\xf2\xe6"

    rows = b"".join(b"\x00" + b"".join(pixel(x, y) for x in range(width)) for y in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


def make_workspace(root: Path) -> Path:
    """A workspace folder with example cases under ``cases/``, an image and a secret outside."""
    ws = root / "workspace"
    (ws / "cases").mkdir(parents=True)
    for name in WORKSPACE_CASES:
        shutil.copy(EXAMPLES / name, ws / "cases" / name)
    (ws / "images").mkdir()
    (ws / "images" / "scene.png").write_bytes(tiny_png(40, 20))
    (ws / ".hidden").mkdir()
    (ws / ".hidden" / "case.yaml").write_text((EXAMPLES / WORKSPACE_CASES[0]).read_text())
    (root / "secret.yaml").write_text("schema: crashrecon/1\nname: outside the workspace\n")
    (root / "secret.png").write_bytes(tiny_png())
    return ws


class Client:
    """HTTP/1.1 requests to the test server; ``json`` bodies are encoded, ``raw`` sent as is."""

    def __init__(self, host: str, port: int, timeout: float = 60.0):
        self.host = host
        self.port = port
        self.timeout = timeout

    def request(self, method: str, path: str, json_body: Any = None, *, raw: bytes | None = None,
                headers: dict[str, str] | None = None) -> tuple[int, dict[str, str], Any]:
        conn = http.client.HTTPConnection(self.host, self.port, timeout=self.timeout)
        try:
            hdrs = dict(headers or {})
            body = raw
            if json_body is not None:
                body = json.dumps(json_body).encode("utf-8")
                hdrs.setdefault("Content-Type", "application/json")
            conn.request(method, path, body=body, headers=hdrs)
            res = conn.getresponse()
            data = res.read()
            response_headers = {k.lower(): v for k, v in res.getheaders()}
            ctype = response_headers.get("content-type", "")
            value: Any = data
            if ctype.startswith("application/json") and data:
                value = json.loads(data.decode("utf-8"))
            return res.status, response_headers, value
        finally:
            conn.close()

    def get(self, path: str, **kw) -> tuple[int, dict[str, str], Any]:
        return self.request("GET", path, **kw)

    def post(self, path: str, body: Any = None, **kw) -> tuple[int, dict[str, str], Any]:
        return self.request("POST", path, body, **kw)


@contextmanager
def running_server(workspace: Path, case: str | None = None) -> Iterator[tuple[Any, Client]]:
    """A server for ``workspace`` on 127.0.0.1 (ephemeral port), stopped afterwards."""
    server = make_server(workspace, case, host="127.0.0.1", port=0)
    start_in_thread(server)
    try:
        yield server, Client("127.0.0.1", server.server_address[1])
    finally:
        server.shutdown_all()


def raw_case(workspace: Path, name: str) -> dict[str, Any]:
    """The raw data of a case in the test workspace (as the page holds it)."""
    import yaml

    return yaml.safe_load((workspace / "cases" / name).read_text())


@contextmanager
def serve_process(workspace: Path, case: str) -> Iterator[str]:
    """`crashrecon serve CASE --port 0` in its own process (as a user runs it, so that a
    browser driver in this interpreter does not share the server's interpreter lock); yields
    the workspace URL and stops the server with Ctrl-C."""
    import signal
    import subprocess
    import sys

    proc = subprocess.Popen([sys.executable, "-m", "crashrecon.cli", "serve", case, "--port", "0"],
                            cwd=workspace, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline() if proc.stdout else ""
        if not line.startswith("crashrecon workspace: "):
            raise RuntimeError(f"crashrecon serve did not start: {line}{proc.stderr.read() if proc.stderr else ''}")
        yield line.split()[-1].split("?")[0]
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
