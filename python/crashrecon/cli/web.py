"""``crashrecon serve``: the web workspace on a local port (see ``docs/web.md``)."""

from __future__ import annotations

import sys
import webbrowser
from pathlib import Path
from typing import Optional

import typer

from . import _common

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    """Add the ``serve`` command to the ``crashrecon`` app."""
    from ..errors import CrashreconError

    @app.command()
    @_common.guarded
    def serve(
        case_path: Optional[Path] = typer.Argument(
            None, metavar="CASE|FOLDER",
            help="Case file to open first (inside the workspace), or a folder: its cases are listed and the first opens "
                 "(the folder is the workspace unless --workspace is given)."),
        host: str = typer.Option("127.0.0.1", "--host", help="Address to listen on (127.0.0.1: this machine only)."),
        port: int = typer.Option(8765, "--port", min=0, max=65535, help="Port (0: any free port)."),
        workspace: Optional[Path] = typer.Option(None, "--workspace", help="Folder the page may read and write (default: the current folder)."),
        open_browser: bool = typer.Option(False, "--open", help="Open the page in the default browser."),
        verbose: bool = typer.Option(False, "--verbose", help="Log every request on stderr."),
        max_connections: Optional[int] = typer.Option(
            None, "--max-connections", min=1, max=1024,
            help="Connections (and worker threads) served at once (default 32, LIMITS['connections']); one more is answered 503."),
    ) -> None:
        """Serve the web workspace: edit a case on a scaled scene and see it re-simulate live."""
        from ..web import make_server
        from ..web.workspace import Workspace, WorkspaceError

        folder = case_path if case_path is not None and case_path.is_dir() else None
        if folder is not None and workspace is None:
            workspace = folder  # `crashrecon serve examples/`: the folder is the workspace
        root = (workspace or Path.cwd()).resolve()
        if not root.is_dir():
            raise CrashreconError(f"workspace folder not found: {root}")
        rel = None
        note = ""
        if folder is not None:
            real = folder.resolve()
            ws = Workspace(root)
            try:
                under = ws.relative(real)
            except ValueError:
                raise CrashreconError(
                    f"{case_path} is outside the workspace folder {root}; start `crashrecon serve` in its "
                    "folder or pass --workspace") from None
            prefix = "" if under == "." else under + "/"
            cases = [c for c in ws.list_files()["cases"] if c.startswith(prefix)]
            rel = cases[0] if cases else None
            note = (f"; {len(cases)} case file(s), opening {rel} (pick another in the page)" if cases
                    else f"; no case files (.yaml/.yml/.json naming crashrecon/1) in {case_path}")
        elif case_path is not None:
            real = case_path.resolve()
            if not real.is_file():
                raise CrashreconError(f"case file not found: {case_path}")
            try:
                rel = Workspace(root).relative(real)
            except ValueError:
                raise CrashreconError(
                    f"{case_path} is outside the workspace folder {root}; start `crashrecon serve` in its "
                    "folder or pass --workspace") from None
        try:
            server = make_server(root, rel, host=host, port=port, quiet=not verbose, max_connections=max_connections)
        except WorkspaceError as exc:
            raise CrashreconError(exc.message) from None
        except OSError as exc:
            raise CrashreconError(f"cannot listen on {host}:{port}: {exc.strerror or exc}") from None
        url = server.url + (f"?case={rel}" if rel else "")
        sys.stdout.write(f"crashrecon workspace: {url}\n  folder {root} (the page reads and writes only here){note}; "
                         "Ctrl-C stops\n")
        sys.stdout.flush()
        if open_browser:
            webbrowser.open(url)
        try:
            server.serve_forever()
        except KeyboardInterrupt:
            sys.stdout.write("stopped\n")
        finally:
            # serve_forever ran in this thread: close directly (shutdown() would wait on itself)
            server.api.jobs.cancel_all()
            server.server_close()
