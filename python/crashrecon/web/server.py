"""The HTTP side of the web workspace: the standard library's threading HTTP server.

Each connection is served by one of at most ``LIMITS["connections"]`` worker threads (a
connection beyond that is answered 503); a handler that fails for any reason answers a JSON
500 and the server carries on. What the server refuses before a handler sees the request:

- a ``Host`` other than the address it serves (DNS-rebinding guard; off when bound to a
  wildcard address such as ``0.0.0.0``), answered 421;
- a state-changing request whose ``Origin`` is another site (403), or whose body is not
  ``application/json`` where JSON is expected (415) — so a page elsewhere cannot make the
  browser send a "simple" cross-site request, and no ``Access-Control-*`` header is ever
  sent, so a cross-origin script can read nothing;
- a body without ``Content-Length`` (411) or above the limits of ``api.LIMITS`` (413).

Responses carry a strict Content-Security-Policy (scripts, styles and data from this server
only), ``nosniff`` and ``no-store`` for the API.
"""

from __future__ import annotations

import ipaddress
import json
import mimetypes
import queue
import re
import select
import socket
import sys
import threading
import time
import traceback
from contextlib import contextmanager
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any, Callable
from urllib.parse import parse_qs, unquote, urlsplit

from ..errors import Problem, format_path
from .api import LIMITS, Api, ApiError, ClientGone, Reply, shared_scripts, static_root
from .workspace import Workspace

__all__ = ["WebServer", "make_server"]

_PAGE_CSP = ("default-src 'self'; img-src 'self' data: blob:; style-src 'self'; script-src 'self'; "
             "connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'; form-action 'none'")
_STATIC_TYPES = {".js": "text/javascript; charset=utf-8", ".css": "text/css; charset=utf-8",
                 ".html": "text/html; charset=utf-8", ".svg": "image/svg+xml", ".png": "image/png",
                 ".json": "application/json"}


def _route_table(api: Api) -> list[tuple[str, re.Pattern[str], str, Callable[..., Reply]]]:
    """(method, path pattern, body kind, handler); body kind: none, json or bytes.

    A handler is called ``handler(match, query, body, watched)``; one that runs the engine
    calls ``watched(run)``, which calls ``run(token)`` with a cancel token that is cancelled
    when the client closes its connection (:class:`_DepartureWatch`)."""
    def job(fn):
        return lambda m, q, b, w: fn(m.group(1))

    def plain(fn):
        return lambda m, q, b, w: fn(q, b)

    def engine(fn):
        return lambda m, q, b, w: w(lambda token: fn(q, b, cancel=token))

    return [
        ("GET", re.compile(r"/api/info"), "none", plain(api.info)),
        ("GET", re.compile(r"/api/files"), "none", plain(api.files)),
        ("GET", re.compile(r"/api/vehicles"), "none", plain(api.vehicles)),
        ("GET", re.compile(r"/api/quantity"), "none", plain(api.quantity)),
        ("GET", re.compile(r"/api/case"), "none", plain(api.get_case)),
        ("GET", re.compile(r"/api/file"), "none", plain(api.get_file)),
        ("GET", re.compile(r"/api/report"), "none", plain(api.get_report)),
        ("POST", re.compile(r"/api/validate"), "json", plain(api.validate)),
        ("POST", re.compile(r"/api/simulate"), "json", engine(api.simulate)),
        ("POST", re.compile(r"/api/save"), "json", plain(api.save)),
        ("POST", re.compile(r"/api/report"), "json", engine(api.report)),
        ("POST", re.compile(r"/api/upload"), "bytes", plain(api.upload)),
        ("POST", re.compile(r"/api/reconstruct"), "json", plain(api.start_reconstruct)),
        ("POST", re.compile(r"/api/sensitivity"), "json", engine(api.start_sensitivity)),
        ("POST", re.compile(r"/api/uncertainty"), "json", engine(api.start_uncertainty)),
        ("GET", re.compile(r"/api/jobs/([^/]{1,64})"), "none", job(api.get_job)),
        ("POST", re.compile(r"/api/jobs/([^/]{1,64})/cancel"), "none", job(api.cancel_job)),
    ]


def _is_wildcard(host: str) -> bool:
    try:
        return ipaddress.ip_address(host.strip("[]")).is_unspecified
    except ValueError:
        return False


class WebServer(ThreadingHTTPServer):
    """The workspace server: an :class:`Api`, its routes, the static page and the guards.

    Connections are served by a pool of at most ``max_connections`` worker threads (daemon
    threads, started as needed), one connection per worker for as long as it stays open; a
    connection beyond that is answered ``503`` with ``Retry-After`` and closed at once, by
    the accepting thread, so that neither threads nor sockets grow without bound.

    Every connection put on the queue is matched, under the pool lock, by one worker that
    will take it: an idle worker the accepting thread reserves (``_idle`` counts the idle
    workers not yet reserved), or a new one. A connection therefore never waits in the
    queue while every worker holds a kept-alive connection of its own.
    """

    daemon_threads = True
    allow_reuse_address = True
    request_queue_size = 64

    def __init__(self, address: tuple[str, int], api: Api, *, quiet: bool = True, max_connections: int | None = None):
        host = address[0]
        self.address_family = socket.AF_INET6 if ":" in host else socket.AF_INET
        super().__init__(address, _Handler)
        self.api = api
        self.quiet = quiet
        self.max_connections = int(max_connections if max_connections is not None else LIMITS["connections"])
        if self.max_connections < 1:
            raise ValueError(f"max_connections must be at least 1, got {self.max_connections}")
        self._slots = threading.BoundedSemaphore(self.max_connections)
        self._pending: queue.SimpleQueue[tuple[Any, Any] | None] = queue.SimpleQueue()
        self._workers: list[threading.Thread] = []
        self._idle = 0  # workers done with their connection and not yet reserved for another
        self._pool_lock = threading.Lock()
        self.departures = _DepartureWatch()
        self.routes = _route_table(api)
        self.static_dir = static_root()
        # a fixed set of page files, read at start: nothing else is served from disk here
        self.static_files = {p.name: p for p in self.static_dir.iterdir() if p.is_file() and not p.name.startswith(".")}
        # the 3D view's scripts, shared with animation.html (vendored three.js: no CDN)
        self.static_files.update(shared_scripts())
        self.openapi_text = (Path(__file__).with_name("openapi.json")).read_bytes()
        port = self.server_address[1]
        self.check_host = not _is_wildcard(host)
        names = {host, "localhost", "127.0.0.1", "[::1]", "::1"}
        if ":" in host and not host.startswith("["):
            names.add(f"[{host}]")
        self.allowed_hosts = {n.lower() for n in names} | {f"{n}:{port}".lower() for n in names}

    @property
    def url(self) -> str:
        """``http://host:port/`` of the running server."""
        host, port = self.server_address[:2]
        if _is_wildcard(host):
            host = "127.0.0.1"
        shown = f"[{host}]" if ":" in host else host
        return f"http://{shown}:{port}/"

    def shutdown_all(self) -> None:
        """Stop serving, cancel running jobs and close the socket."""
        self.api.jobs.cancel_all()
        self.shutdown()
        self.server_close()

    # ----------------------------------------------------------------------------------
    # the bounded pool of connection workers
    # ----------------------------------------------------------------------------------

    def process_request(self, request: Any, client_address: Any) -> None:
        """Hand the connection to a worker, or answer 503 when every slot is taken."""
        if not self._slots.acquire(blocking=False):
            self._refuse_busy(request)
            return
        with self._pool_lock:
            if self._idle > 0:
                self._idle -= 1  # that idle worker takes this connection
            else:
                # every worker is serving a connection, and each holds a slot: the slot
                # just taken bounds the pool at max_connections
                worker = threading.Thread(target=self._work, name=f"crashrecon-web-{len(self._workers) + 1}", daemon=True)
                self._workers.append(worker)
                worker.start()
        self._pending.put((request, client_address))

    def _work(self) -> None:
        while True:
            item = self._pending.get()
            if item is None:
                return
            request, client_address = item
            try:
                self.finish_request(request, client_address)
            except Exception:  # noqa: BLE001 - one connection's failure never ends the worker
                self.handle_error(request, client_address)
            finally:
                self.shutdown_request(request)
                with self._pool_lock:
                    self._idle += 1
                self._slots.release()

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A client that vanished mid-request (reset, broken pipe, timeout) is no error of
        the server's: nothing is printed for it."""
        if isinstance(sys.exc_info()[1], (ConnectionError, TimeoutError)):
            return
        super().handle_error(request, client_address)

    def _refuse_busy(self, request: Any) -> None:
        body = json.dumps({"error": "too_many_connections",
                           "message": f"the server is serving its limit of {self.max_connections} connections at once; "
                                      "try again in a moment (crashrecon serve --max-connections sets the limit)",
                           "problems": []}).encode("ascii")
        head = ("HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\n"
                f"Content-Length: {len(body)}\r\nRetry-After: 1\r\nConnection: close\r\n"
                "X-Content-Type-Options: nosniff\r\nCache-Control: no-store\r\n\r\n").encode("ascii")
        try:
            # read what the client sent already (a close with unread data resets the
            # connection before the client reads the answer), answer, and let it go
            request.settimeout(0.05)
            try:
                request.recv(65536)
            except (TimeoutError, BlockingIOError):
                pass
            request.settimeout(0.5)
            request.sendall(head + body)
            request.shutdown(socket.SHUT_WR)
            request.settimeout(0.2)
            while request.recv(65536):
                pass
        except OSError:
            pass
        finally:
            request.close()

    def server_close(self) -> None:
        super().server_close()
        with self._pool_lock:
            workers = len(self._workers)
        for _ in range(workers):
            self._pending.put(None)


class _DepartureWatch:
    """Cancels the engine run of a request whose client has closed its connection.

    One thread (started on first use) polls the sockets of the requests that are running
    the engine, every 0.1 s: a socket that turns readable and reads as closed (a zero-byte
    peek) had its client leave, and the request's token is cancelled, which stops the
    engine within a few hundred steps. A client that sends more bytes meanwhile (a
    pipelined request) is not watched further: its connection is still open.
    """

    POLL_S = 0.1

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._watched: dict[int, tuple[socket.socket, Any]] = {}
        self._wake = threading.Event()
        self._thread: threading.Thread | None = None

    @contextmanager
    def watching(self, sock: socket.socket, token: Any):
        key = id(sock)
        with self._lock:
            self._watched[key] = (sock, token)
            if self._thread is None:
                self._thread = threading.Thread(target=self._run, name="crashrecon-web-departures", daemon=True)
                self._thread.start()
        self._wake.set()
        try:
            yield
        finally:
            with self._lock:
                self._watched.pop(key, None)

    def _run(self) -> None:
        while True:
            with self._lock:
                watched = dict(self._watched)
            if not watched:
                self._wake.wait()
                self._wake.clear()
                continue
            socks = {sock.fileno(): (key, sock, token) for key, (sock, token) in watched.items() if sock.fileno() >= 0}
            try:
                readable, _, _ = select.select(list(socks), [], [], self.POLL_S)
            except (OSError, ValueError):  # a socket closed meanwhile: look again
                time.sleep(self.POLL_S)
                continue
            for fd in readable:
                key, sock, token = socks[fd]
                try:
                    gone = sock.recv(1, socket.MSG_PEEK | socket.MSG_DONTWAIT) == b""
                except (BlockingIOError, InterruptedError):
                    continue
                except OSError:
                    gone = True  # reset by the peer
                if gone:
                    token.cancel()
                with self._lock:
                    self._watched.pop(key, None)


class _Handler(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"
    server_version = "crashrecon"
    sys_version = ""
    timeout = 60  # a client that sends nothing for a minute is dropped
    disable_nagle_algorithm = True  # headers and body go out at once (no delayed-ACK stall)
    server: WebServer

    # ----------------------------------------------------------------------------------
    # plumbing
    # ----------------------------------------------------------------------------------

    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 - stdlib signature
        if not self.server.quiet:
            sys.stderr.write(f"{self.address_string()} {format % args}\n")

    def _send(self, status: int, body: bytes, content_type: str, headers: dict[str, str] | None = None) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("X-Content-Type-Options", "nosniff")
        self.send_header("Referrer-Policy", "no-referrer")
        self.send_header("Cross-Origin-Resource-Policy", "same-origin")
        self.send_header("X-Frame-Options", "DENY")
        extra = dict(headers or {})
        extra.setdefault("Content-Security-Policy", _PAGE_CSP if content_type.startswith("text/html") else "default-src 'none'")
        extra.setdefault("Cache-Control", "no-store")
        for key, value in extra.items():
            self.send_header(key, value)
        if self.close_connection:
            self.send_header("Connection", "close")
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _json(self, status: int, data: Any, headers: dict[str, str] | None = None) -> None:
        try:
            body = json.dumps(data, ensure_ascii=False, allow_nan=False, separators=(",", ":")).encode("utf-8")
        except UnicodeEncodeError:
            # text that is not Unicode (a lone surrogate read from a file) is written as a
            # JSON escape rather than failing the answer
            body = json.dumps(data, ensure_ascii=True, allow_nan=False, separators=(",", ":")).encode("ascii")
        self._send(status, body, "application/json", headers)

    def _error(self, err: ApiError, headers: dict[str, str] | None = None) -> None:
        self._json(err.status, err.body(), headers)

    def _read_body(self, kind: str) -> Any:
        if self.headers.get("Transfer-Encoding"):
            self.close_connection = True
            raise ApiError(411, "length_required", "chunked bodies are not accepted; send Content-Length")
        length_text = self.headers.get("Content-Length")
        if length_text is None:
            if kind == "none":
                return None
            self.close_connection = True
            raise ApiError(411, "length_required", "a request body needs a Content-Length header")
        try:
            length = int(length_text)
            if length < 0:
                raise ValueError
        except ValueError:
            self.close_connection = True
            raise ApiError(400, "bad_request", "Content-Length must be a non-negative whole number") from None
        limit = LIMITS["upload_bytes"] if kind == "bytes" else LIMITS["json_body_bytes"]
        if length > limit:
            self.close_connection = True
            raise ApiError(413, "too_large", f"the request body is {length} bytes; at most {limit} are accepted")
        data = self.rfile.read(length) if length else b""
        self._consumed = True
        if len(data) != length:
            self.close_connection = True
            raise ApiError(400, "bad_request", "the request body ended early")
        if kind == "none":
            return None
        if kind == "bytes":
            return data
        if not data:
            raise ApiError(400, "bad_request", "the request body must be a JSON object")
        return decode_json_body(data)

    def _check_request(self, method: str, kind: str) -> None:
        host = (self.headers.get("Host") or "").strip().lower()
        if self.server.check_host and host not in self.server.allowed_hosts:
            raise ApiError(421, "wrong_host", "this server answers only requests for its own address")
        if method in ("GET", "HEAD"):
            return
        origin = self.headers.get("Origin")
        if origin is not None and origin != "null":
            parts = urlsplit(origin)
            if parts.scheme not in ("http", "https") or parts.netloc.lower() != host:
                raise ApiError(403, "cross_origin", "requests from other sites are not accepted")
        elif origin == "null":
            raise ApiError(403, "cross_origin", "requests from opaque origins are not accepted")
        ctype = (self.headers.get("Content-Type") or "").split(";")[0].strip().lower()
        if kind == "json" and ctype != "application/json":
            raise ApiError(415, "unsupported_media_type", "send the body as application/json")
        if kind == "bytes" and ctype not in ("image/png", "image/jpeg"):
            raise ApiError(415, "unsupported_media_type", "upload images as image/png or image/jpeg")

    # ----------------------------------------------------------------------------------
    # dispatch
    # ----------------------------------------------------------------------------------

    def _dispatch(self, method: str) -> None:
        self._consumed = False
        try:
            self._dispatch_inner(method)
        except ApiError as err:
            if not self._consumed and self.headers.get("Content-Length", "0").strip() not in ("", "0"):
                self.close_connection = True  # an unread body would be taken for the next request
            self._error(err)
        except (BrokenPipeError, ConnectionResetError, ClientGone):
            self.close_connection = True  # nobody is left to answer
        except Exception as exc:  # noqa: BLE001 - the server must answer and keep running
            self.close_connection = True
            if not self.server.quiet:
                traceback.print_exc()
            try:
                self._json(500, {"error": "internal_error", "message": f"{type(exc).__name__}: {exc}"[:500], "problems": []})
            except OSError:
                pass

    def _dispatch_inner(self, method: str) -> None:
        split = urlsplit(self.path)
        path = unquote(split.path)
        try:
            query = {k: v[-1] for k, v in parse_qs(split.query, keep_blank_values=True, max_num_fields=20).items()}
        except ValueError:
            raise ApiError(400, "bad_request", "too many query parameters") from None
        if path.startswith("/api/"):
            self._api(method, path, query)
            return
        if method not in ("GET", "HEAD"):
            raise ApiError(405, "method_not_allowed", f"{method} is not allowed here")
        self._check_request(method, "none")
        self._read_body("none")
        if path in ("/", "/index.html"):
            self._static("index.html")
        elif path == "/openapi.json":
            self._send(200, self.server.openapi_text, "application/json", {"Cache-Control": "no-cache"})
        elif path.startswith("/static/"):
            self._static(path[len("/static/"):])
        elif path == "/favicon.ico":
            self._send(204, b"", "image/x-icon")
        else:
            raise ApiError(404, "not_found", f"no page {path[:80]!r}")

    def _static(self, name: str) -> None:
        if name not in self.server.static_files:
            raise ApiError(404, "not_found", f"no file {name[:80]!r}")
        target = self.server.static_files[name]
        ctype = _STATIC_TYPES.get(target.suffix.lower()) or mimetypes.guess_type(name)[0] or "application/octet-stream"
        self._send(200, target.read_bytes(), ctype, {"Cache-Control": "no-cache"})

    def _api(self, method: str, path: str, query: dict[str, str]) -> None:
        allowed = []
        for route_method, pattern, kind, handler in self.server.routes:
            match = pattern.fullmatch(path)
            if match is None:
                continue
            allowed.append(route_method)
            if route_method != method and not (method == "HEAD" and route_method == "GET"):
                continue
            self._check_request(method, kind)
            body = self._read_body(kind)
            reply = handler(match, query, body, self._watched)
            if reply.raw is not None:
                self._send(reply.status, reply.raw, reply.content_type, reply.headers)
            else:
                self._json(reply.status, reply.body, reply.headers)
            return
        # no route: drain what was sent so the connection stays usable, then refuse
        try:
            self._read_body("none")
        except ApiError:
            pass
        if allowed:
            raise ApiError(405, "method_not_allowed", f"{method} is not allowed on {path[:80]}",
                           extra={"allowed": sorted(set(allowed))})
        raise ApiError(404, "not_found", f"no endpoint {path[:80]!r}")

    def _watched(self, run: Callable[[Any], Reply]) -> Reply:
        """``run(token)`` with ``token`` cancelled if the client leaves meanwhile."""
        try:
            from ..engine import CancelToken
        except ImportError:  # no engine: the handler answers 503 engine_unavailable
            return run(None)
        token = CancelToken()
        with self.server.departures.watching(self.connection, token):
            return run(token)

    def do_GET(self) -> None:  # noqa: N802 - stdlib names
        self._dispatch("GET")

    def do_HEAD(self) -> None:  # noqa: N802
        self._dispatch("HEAD")

    def do_POST(self) -> None:  # noqa: N802
        self._dispatch("POST")

    def do_PUT(self) -> None:  # noqa: N802
        self._dispatch("PUT")

    def do_DELETE(self) -> None:  # noqa: N802
        self._dispatch("DELETE")

    def do_PATCH(self) -> None:  # noqa: N802
        self._dispatch("PATCH")

    def do_OPTIONS(self) -> None:  # noqa: N802 - preflights get no CORS headers, so they fail
        self._dispatch("OPTIONS")


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")


class _Pairs(list):
    """The members of one JSON object in the order written (duplicates still there)."""


def decode_json_body(data: bytes) -> Any:
    """The JSON value of a request body, or :class:`ApiError` 400 saying what is wrong.

    Refused: bytes that are not UTF-8, text that is not JSON (``NaN``/``Infinity``
    included), an object that names a key twice (``duplicate_key``: which value was meant
    is not knowable) and a string holding a lone UTF-16 surrogate such as ``"\\ud800"``
    (``bad_encoding``: no Unicode text holds one, and it could not be written back as
    UTF-8). The last two name the place in the body (``case.vehicles[0].name``).
    """
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ApiError(400, "bad_encoding", f"the request body is not UTF-8 text: byte {exc.start} "
                       f"(0x{data[exc.start]:02x}) cannot start or continue a UTF-8 character") from None
    try:
        raw = json.loads(text, parse_constant=_reject_constant, object_pairs_hook=_Pairs)
    except (ValueError, RecursionError) as exc:
        message = exc.msg if isinstance(exc, json.JSONDecodeError) else str(exc) or type(exc).__name__
        raise ApiError(400, "bad_json", f"the request body is not valid JSON: {message}"[:300]) from None
    try:
        return _checked_json(raw, ())
    except RecursionError:
        raise ApiError(400, "bad_json", "the request body is not valid JSON: nested too deeply") from None


def _checked_json(value: Any, where: tuple[str | int, ...]) -> Any:
    """``value`` with its objects as dicts, after the key and string checks of
    :func:`decode_json_body`."""
    if isinstance(value, str):
        _check_text(value, where)
        return value
    if isinstance(value, _Pairs):
        out: dict[str, Any] = {}
        for key, item in value:
            _check_text(key, where + (key,), is_key=True)
            if key in out:
                place = format_path(where + (key,))
                raise ApiError(400, "duplicate_key", f"the request body names the key {key[:60]!r} twice in one object "
                               f"(at `{place[:120]}`); give each key once",
                               [Problem(place, f"duplicate key {key[:60]!r}")])
            out[key] = _checked_json(item, where + (key,))
        return out
    if isinstance(value, list):
        return [_checked_json(item, where + (i,)) for i, item in enumerate(value)]
    return value


def _check_text(text: str, where: tuple[str | int, ...], *, is_key: bool = False) -> None:
    match = _SURROGATE.search(text)
    if match is None:
        return
    # the place is written with the surrogate escaped, so that the message itself is UTF-8
    place = format_path(where).encode("utf-8", "backslashreplace").decode("ascii", "replace") or "(the body)"
    what = "key" if is_key else "string"
    code = f"\\u{ord(match.group()):04x}"
    message = (f"the {what} at `{place[:120]}` holds a lone UTF-16 surrogate ({code}, position {match.start()}): "
               "not a Unicode character; send the character itself, or both halves of a surrogate pair as one escape pair")
    raise ApiError(400, "bad_encoding", message, [Problem(place[:200], message)])


_SURROGATE = re.compile("[\ud800-\udfff]")


def make_server(workspace: str | Path, case: str | None = None, host: str = "127.0.0.1", port: int = 0,
                *, quiet: bool = True, max_connections: int | None = None) -> WebServer:
    """A server for ``workspace`` on ``host:port`` (0: a free port), not yet serving.

    ``case``: workspace-relative path of the case the page opens first.
    ``max_connections``: connections served at once (default ``LIMITS["connections"]``);
    one more is answered 503. Call ``serve_forever()`` (or :func:`start_in_thread`) and
    ``shutdown_all()``.
    """
    api = Api(Workspace(workspace), initial_case=case, max_running_jobs=LIMITS["running_jobs"])
    return WebServer((host, port), api, quiet=quiet, max_connections=max_connections)


def start_in_thread(server: WebServer) -> threading.Thread:
    """Serve in a daemon thread (tests, notebooks); stop with ``server.shutdown_all()``."""
    thread = threading.Thread(target=server.serve_forever, name="crashrecon-web", daemon=True)
    thread.start()
    return thread

