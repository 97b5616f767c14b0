"""Bounded work in the web server: the file list never follows a link out of the workspace
nor waits on a FIFO; connections and worker threads are capped (503 beyond the cap); a
request that runs the engine has a time budget and is cancelled when its client leaves;
a reconstruction job stops within a second of its cancel.

Every connection here goes to 127.0.0.1, a handful at a time, each with a timeout.
"""

from __future__ import annotations

import os
import shutil
import socket
import time

import pytest

from case_helpers import EXAMPLES, requires_core
from web_helpers import Client, make_workspace, running_server

pytestmark = requires_core


# --------------------------------------------------------------------------------------
# the file list: only regular files inside the workspace
# --------------------------------------------------------------------------------------


@pytest.fixture
def linked_workspace(tmp_path):
    """A workspace with links out of it, a link inside it and a FIFO named like a case."""
    ws = make_workspace(tmp_path)
    outside = tmp_path / "outside"
    outside.mkdir()
    shutil.copy(EXAMPLES / "tbone-90deg-auto.yaml", outside / "elsewhere.yaml")
    os.symlink(tmp_path / "secret.yaml", ws / "cases" / "link-out.yaml")
    os.symlink(tmp_path / "secret.png", ws / "images" / "link-out.png")
    os.symlink(outside, ws / "linked-folder")
    os.symlink(ws / "cases" / "tbone-90deg-auto.yaml", ws / "cases" / "link-in.yaml")
    os.symlink(ws / "cases" / "gone.yaml", ws / "cases" / "dangling.yaml")
    os.mkfifo(ws / "cases" / "fifo.yaml")
    os.mkfifo(ws / "images" / "fifo.png")
    return ws


def test_files_lists_only_regular_files_inside_the_workspace_and_never_waits_on_a_fifo(linked_workspace):
    with running_server(linked_workspace) as (_, client):
        # the old listing opened the FIFO and never answered: a timeout here
        status, _, data = Client(client.host, client.port, timeout=10).get("/api/files")
        assert status == 200
        listed = data["cases"] + data["images"]
        assert "cases/tbone-90deg-auto.yaml" in data["cases"] and "images/scene.png" in data["images"]
        assert "cases/link-in.yaml" in data["cases"]  # a link that stays inside is a file of the workspace
        for name in ("cases/link-out.yaml", "images/link-out.png", "cases/fifo.yaml", "images/fifo.png",
                     "cases/dangling.yaml"):
            assert name not in listed, name
        assert not any(p.startswith("linked-folder") for p in listed)
        # and the FIFO cannot be opened either
        status, _, data = client.get("/api/case?path=cases/fifo.yaml")
        assert status == 400 and data["error"] == "not_a_file"


# --------------------------------------------------------------------------------------
# connections and worker threads are capped
# --------------------------------------------------------------------------------------


def _raw_request(port: int, request: bytes, timeout: float = 10.0) -> bytes:
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as sock:
        sock.sendall(request)
        chunks = []
        while True:
            data = sock.recv(65536)
            if not data:
                break
            chunks.append(data)
    return b"".join(chunks)


def _info_request(port: int) -> bytes:
    return f"GET /api/info HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n".encode()


def test_connections_beyond_the_cap_get_503_and_threads_stay_bounded(tmp_path):
    import threading

    from crashrecon.web import make_server, start_in_thread

    cap = 4
    server = make_server(make_workspace(tmp_path), host="127.0.0.1", port=0, max_connections=cap)
    start_in_thread(server)
    port = server.server_address[1]
    held: list[socket.socket] = []
    try:
        threads_before = threading.active_count()
        # `cap` clients that connect and send nothing hold every slot
        for _ in range(cap):
            held.append(socket.create_connection(("127.0.0.1", port), timeout=10))
        time.sleep(0.3)
        answers = [_raw_request(port, _info_request(port)) for _ in range(3)]
        for answer in answers:
            head, _, body = answer.partition(b"\r\n\r\n")
            assert head.startswith(b"HTTP/1.1 503 "), answer[:200]
            assert b"Retry-After: 1" in head and b"Content-Type: application/json" in head
            doc = __import__("json").loads(body)
            assert doc["error"] == "too_many_connections" and f"limit of {cap} connections" in doc["message"]
        # the pool never grows past the cap (one worker per held connection)
        assert threading.active_count() <= threads_before + cap
        assert len(server._workers) <= cap
        # a slot freed is served again
        held.pop().close()
        deadline = time.monotonic() + 10
        while True:
            answer = _raw_request(port, _info_request(port))
            if answer.startswith(b"HTTP/1.1 200 ") or time.monotonic() > deadline:
                break
            time.sleep(0.05)
        assert answer.startswith(b"HTTP/1.1 200 "), answer[:200]
        # the default cap is stated where clients read the limits
        assert b'"connections":32' in answer
    finally:
        for sock in held:
            sock.close()
        server.shutdown_all()


def _read_one_response(sock: socket.socket) -> bytes:
    """One HTTP/1.1 response (head and a Content-Length body) from a kept-alive socket."""
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = sock.recv(65536)
        if not chunk:
            return data
        data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    length = next(int(line.split(b":", 1)[1]) for line in head.split(b"\r\n") if line.lower().startswith(b"content-length:"))
    while len(body) < length:
        body += sock.recv(65536)
    return head + b"\r\n\r\n" + body


def test_a_connection_is_served_while_every_other_worker_holds_a_kept_alive_connection(tmp_path):
    """A browser keeps its connections open. A connection accepted while the one idle worker
    is between taking its own connection off the queue and starting to serve it must still
    get a worker (in a CI run the page's scripts waited 30 s on such a connection and the
    page never loaded). The worker's pause is made long here so the race is certain."""
    import queue

    from crashrecon.web import make_server, start_in_thread

    class _SlowHandOff(queue.Queue):
        def get(self, *args, **kwargs):
            item = super().get(*args, **kwargs)
            time.sleep(0.4)  # the worker is descheduled right after taking a connection
            return item

    server = make_server(make_workspace(tmp_path), host="127.0.0.1", port=0, max_connections=8)
    server._pending = _SlowHandOff()
    start_in_thread(server)
    port = server.server_address[1]
    keep_alive = f"GET /api/info HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode()
    try:
        # one connection served and closed: the pool has one idle worker
        assert _raw_request(port, _info_request(port)).startswith(b"HTTP/1.1 200 ")
        time.sleep(0.6)
        with socket.create_connection(("127.0.0.1", port), timeout=10) as a, \
                socket.create_connection(("127.0.0.1", port), timeout=3) as b:
            a.sendall(keep_alive)
            time.sleep(0.1)  # b arrives while the idle worker is taking a
            b.sendall(keep_alive)
            t0 = time.monotonic()
            answer_b = _read_one_response(b)  # times out (3 s) if b sits in the queue
            waited_s = time.monotonic() - t0
            assert answer_b.startswith(b"HTTP/1.1 200 "), answer_b[:200]
            assert waited_s < 2.0
            assert _read_one_response(a).startswith(b"HTTP/1.1 200 ")
        assert len(server._workers) <= 8
    finally:
        server.shutdown_all()


def test_serve_states_and_passes_the_connection_cap(tmp_path):
    from typer.testing import CliRunner

    from crashrecon import cli

    result = CliRunner().invoke(cli.app, ["serve", "--help"])
    assert "--max-connections" in result.output
    result = CliRunner().invoke(cli.app, ["serve", str(make_workspace(tmp_path)), "--max-connections", "0"])
    assert result.exit_code == 2


# --------------------------------------------------------------------------------------
# a request that runs the engine has a time budget and stops when its client leaves
# --------------------------------------------------------------------------------------


def _slow_case() -> dict:
    """A valid case whose simulation runs for many seconds: 10 million steps (the most a
    case may ask for) of a car circling on ice (μ 0.01), over 20 s on one core."""
    import yaml

    raw = yaml.safe_load((EXAMPLES / "single-vehicle-brake-steer.yaml").read_text())
    raw["road"] = {"mu": 0.01}
    raw["vehicles"][0]["inputs"] = {"over": "time", "steer": {"at": ["0 s"], "value": ["3 deg"]}}
    raw["simulation"] = {"dt": "0.06 ms", "t_max": "600 s", "record_interval": "1 ms"}
    raw.pop("evidence")
    return raw


def _post_json_raw(port: int, path: str, doc) -> bytes:
    body = __import__("json").dumps(doc).encode()
    return (f"POST {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json\r\n"
            f"Content-Length: {len(body)}\r\n\r\n").encode() + body


def test_a_simulation_past_the_request_time_budget_is_stopped_with_a_503(tmp_path):
    from crashrecon.web import make_server, start_in_thread

    server = make_server(make_workspace(tmp_path), host="127.0.0.1", port=0)
    server.api.request_seconds = 0.5
    start_in_thread(server)
    try:
        client = Client("127.0.0.1", server.server_address[1], timeout=30)
        for endpoint in ("/api/simulate", "/api/report", "/api/sensitivity", "/api/uncertainty"):
            t0 = time.monotonic()
            status, _, data = client.post(endpoint, {"case": _slow_case(), "path": "slow-report.html"})
            assert time.monotonic() - t0 < 15  # the whole run takes over 20 s
            assert (status, data["error"]) == (503, "time_budget"), data
            assert "stopped after 0.5 s" in data["message"] and "simulation.t_max" in data["message"]
            assert data["problems"][0]["path"] == "simulation"
        assert not (tmp_path / "workspace" / "slow-report.html").exists()  # nothing half-written
        assert client.get("/api/info")[2]["limits"]["request_seconds"] == 30
    finally:
        server.shutdown_all()


def test_a_simulation_is_cancelled_when_its_client_leaves(tmp_path):
    from crashrecon.web import make_server, start_in_thread

    # one connection at a time: the slot is free again only once the engine has stopped
    server = make_server(make_workspace(tmp_path), host="127.0.0.1", port=0, max_connections=1)
    start_in_thread(server)
    port = server.server_address[1]
    try:
        def slot_freed() -> None:
            # a request's worker frees the one slot only once it has seen its client close
            # (each Client request is a connection of its own): wait for that, or the next
            # request is the one refused (a race under load)
            deadline = time.monotonic() + 10
            while server._slots._value < 1 and time.monotonic() < deadline:
                time.sleep(0.01)

        # first requests import the case and analysis modules: done before the clock starts
        warm = Client("127.0.0.1", port, timeout=30)
        assert warm.get("/api/info")[0] == 200
        slot_freed()
        assert warm.post("/api/validate", {"case": _slow_case()})[2]["valid"] is True
        slot_freed()
        sock = socket.create_connection(("127.0.0.1", port), timeout=10)
        sock.sendall(_post_json_raw(port, "/api/simulate", {"case": _slow_case()}))
        time.sleep(1.0)  # parsed, compiled, simulating
        assert _raw_request(port, _info_request(port)).startswith(b"HTTP/1.1 503 ")  # busy simulating
        sock.close()
        t_left = time.monotonic()
        while True:
            answer = _raw_request(port, _info_request(port))
            if answer.startswith(b"HTTP/1.1 200 ") or time.monotonic() - t_left > 10:
                break
            time.sleep(0.05)
        # freed well before the run would have ended (over 20 s) or its 30 s budget
        assert answer.startswith(b"HTTP/1.1 200 "), answer[:200]
    finally:
        server.shutdown_all()


# --------------------------------------------------------------------------------------
# a reconstruction job stops within a second of its cancel
# --------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def job_server(tmp_path_factory):
    ws = make_workspace(tmp_path_factory.mktemp("webjobs"))
    with running_server(ws) as (server, client):
        server.api._warm.wait(60)
        assert client.get("/api/info")[0] == 200  # its imports wait for the warm-up's
        import cma  # noqa: F401 - imported by the warm-up too: this waits until it is done

        yield server, client, ws


def _cancel_and_time(client, job_id) -> tuple[float, dict]:
    t0 = time.monotonic()
    status, _, _ = client.post(f"/api/jobs/{job_id}/cancel")
    assert status == 202
    while True:
        job = client.get(f"/api/jobs/{job_id}")[2]["job"]
        if job["state"] != "running" or time.monotonic() - t0 > 30:
            return time.monotonic() - t0, job
        time.sleep(0.02)


@pytest.mark.parametrize("case_name", ["tbone-90deg-auto.yaml", "ricsac-style-60deg.yaml"])
def test_a_reconstruction_cancelled_during_its_momentum_seed_stops_within_a_second(job_server, case_name):
    import yaml

    _, client, ws = job_server
    raw = yaml.safe_load((ws / "cases" / case_name).read_text())
    # a time step of 20 µs (100 x finer): COLM's post-impact fits, a fraction of a second at
    # the case's own step, take seconds, so the cancel lands inside them
    raw.setdefault("simulation", {})["dt"] = "0.02 ms"
    status, _, data = client.post("/api/reconstruct", {"case": raw, "options": {"max_evals": 20000, "colm": True}})
    assert status == 202, data
    job_id = data["job"]["id"]
    time.sleep(0.5)
    job = client.get(f"/api/jobs/{job_id}")[2]["job"]
    assert job["state"] == "running" and job["phase"] == "momentum (COLM) seed", job  # seconds of COLM fits
    took, job = _cancel_and_time(client, job_id)
    assert job["state"] == "cancelled", job
    assert took < 1.0, f"stopped {took:.2f} s after the cancel"  # 2-11 s before (checked between phases only)


def test_a_reconstruction_cancelled_during_its_search_stops_within_a_second(job_server):
    import yaml

    _, client, ws = job_server
    raw = yaml.safe_load((ws / "cases" / "tbone-90deg-auto.yaml").read_text())
    status, _, data = client.post("/api/reconstruct", {"case": raw, "options": {"max_evals": 20000, "colm": False}})
    assert status == 202, data
    job_id = data["job"]["id"]
    deadline = time.monotonic() + 30
    while client.get(f"/api/jobs/{job_id}")[2]["job"]["evaluations"] < 50 and time.monotonic() < deadline:
        time.sleep(0.05)
    took, job = _cancel_and_time(client, job_id)
    assert job["state"] == "cancelled" and 50 <= job["evaluations"] < 20000, job
    assert took < 1.0, f"stopped {took:.2f} s after the cancel"


def test_a_reconstruction_given_a_token_that_is_never_cancelled_is_bit_identical():
    import numpy as np

    from crashrecon.case import load_case
    from crashrecon.engine import CancelToken
    from crashrecon.reconstruct import reconstruct

    case = load_case(EXAMPLES / "tbone-90deg-auto.yaml")
    options = dict(seed=3, max_evals=60, restarts=1, polish_evals=30, polish="nelder-mead", use_colm=False, extend=1.0)
    plain = reconstruct(case, **options)
    token = CancelToken()
    watched = reconstruct(case, cancel=token, **options)
    assert not token.cancelled
    assert np.array_equal(plain.x, watched.x) and plain.objective == watched.objective
    assert np.array_equal(plain.optimizer.samples_f, watched.optimizer.samples_f)
    assert plain.simulations == watched.simulations and plain.delta_T == watched.delta_T
