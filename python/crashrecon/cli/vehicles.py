"""``crashrecon vehicles list|show|import|search``: the vehicle database.

    crashrecon vehicles list
    crashrecon vehicles show ricsac-chevelle-1974
    crashrecon vehicles import sheet.csv [-o DIR] [--force]
    crashrecon vehicles search "ford fusion" [--year 2009]

``import`` turns a specification-sheet table into vehicle data files (``vehicle_import``,
columns in docs/vehicles.md); ``search`` finds records by make, model and year in the
database and the user folders (``$CRASHRECON_USER_VEHICLES``). Registered by :func:`register`
on the ``vehicles`` sub-app.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

import typer

from ..errors import CrashreconError
from . import _common

__all__ = ["register"]

_USER_ENV = "CRASHRECON_USER_VEHICLES"


@_common.guarded
def vehicles_list() -> None:
    """List the vehicles in the database."""
    from ..vehicles import load_database

    db = load_database()
    problems = db.problems()
    if problems:
        raise CrashreconError("the vehicle database has problems:\n" + "\n".join(f"  {p}" for p in problems))
    from rich.table import Table

    table = Table(title=f"vehicle database ({db.directory})", title_justify="left")
    for col in ("id", "name", "class", "mass (kg)", "wheelbase (m)", "length (m)"):
        table.add_column(col, justify="right" if "(" in col else "left", no_wrap=col == "id")
    for record in db.records():
        table.add_row(record.id, record.name, record.vehicle_class, _common.fmt(record.si("mass"), 0),
                      _common.fmt(record.si("wheelbase")), _common.fmt(record.si("length")))
    _common.stdout_console().print(table)


@_common.guarded
def vehicles_show(vehicle_id: str = typer.Argument(..., metavar="ID", help="Vehicle id.")) -> None:
    """Show one vehicle's values with their sources."""
    from ..vehicles import load_database

    record = load_database().get(vehicle_id)
    out = _common.stdout_console()
    out.print(f"{record.id}: {record.name} ({record.vehicle_class})")
    if record.notes:
        out.print(record.notes)
    from rich.table import Table

    table = Table(show_lines=True)
    table.add_column("value")
    table.add_column("as written")
    table.add_column("SI", justify="right")
    table.add_column("source / estimate")
    for name, value in record.values.items():
        si = value.si if isinstance(value.si, str) else f"{value.si:.6g}"
        table.add_row(name, str(value.raw), si, value.provenance)
    out.print(table)


def _default_outdir() -> Path:
    """The first user folder (``$CRASHRECON_USER_VEHICLES``), else ``./vehicles``."""
    from ..vehicles import user_directories

    users = user_directories()
    return users[0] if users else Path("vehicles")


def _import(sheet: Path, outdir: Optional[Path], force: bool) -> None:
    from ..vehicle_import import read_sheet, write_records
    from ..vehicles import load_database

    db = load_database()
    target = outdir if outdir is not None else _default_outdir()
    # ids already in the database are taken, unless they are the files being replaced
    taken = set(db.ids())
    if force:
        taken -= {p.stem for p in target.glob("*.yaml")} if target.is_dir() else set()
    vehicles = read_sheet(sheet, existing_ids=taken)
    paths = write_records(vehicles, target, force=force)
    out = _common.stdout_console()
    for v, path in zip(vehicles, paths):
        extra = []
        if v.estimated:
            extra.append("estimated: " + ", ".join(v.estimated))
        if v.defaulted:
            extra.append("not on the sheet, case default applies: " + ", ".join(v.defaulted))
        out.print(f"written: {path} ({v.data['name']}" + ("; " + "; ".join(extra) if extra else "") + ")")
    users = [str(p.resolve()) for p in map(Path, os.environ.get(_USER_ENV, "").split(os.pathsep)) if str(p).strip()]
    if str(target.resolve()) not in users:
        out.print(f"to use them in cases: export {_USER_ENV}={target}  (then `model: <id>`)")


def _folder(path: str, database: object) -> str:
    """``database`` for a bundled record, else the user folder that holds it."""
    parent = str(Path(path).parent)
    return "database" if parent == str(database) else parent


def _search(text: str, year: Optional[int]) -> None:
    from rich.table import Table

    from ..vehicles import load_database

    db = load_database()
    found = db.search(text, year)
    out = _common.stdout_console()
    what = repr(text) + (f" for model year {year}" if year is not None else "")
    if not found:
        out.print(f"no vehicle matches {what} ({len(db.ids())} records searched"
                  + ("; records without model years are left out when --year is given" if year is not None else "")
                  + ")")
        return
    table = Table(title=f"vehicles matching {what}", title_justify="left")
    for col in ("id", "name", "years", "mass (kg)", "wheelbase (m)", "length (m)", "folder"):
        table.add_column(col, justify="right" if "(" in col else "left", no_wrap=col == "id")
    for r in found:
        years = "" if r.years is None else (str(r.years[0]) if r.years[0] == r.years[1] else f"{r.years[0]}-{r.years[1]}")
        table.add_row(r.id, r.name, years, _common.fmt(r.si("mass"), 0), _common.fmt(r.si("wheelbase")),
                      _common.fmt(r.si("length")), _folder(r.path, db.directory))
    out.print(table)


def register(vehicles_app: typer.Typer) -> None:
    """Add ``list``, ``show``, ``import`` and ``search`` to the ``vehicles`` sub-app."""
    vehicles_app.command("list")(vehicles_list)
    vehicles_app.command("show")(vehicles_show)

    @vehicles_app.command("import")
    def vehicles_import(
        sheet: Path = typer.Argument(..., metavar="FILE.csv", help="Specification-sheet table (columns: docs/vehicles.md)."),
        outdir: Optional[Path] = typer.Option(None, "-o", "--output", help=f"Folder for the records (default: ${_USER_ENV}'s first folder, else ./vehicles)."),
        force: bool = typer.Option(False, "--force", help="Replace records of the same id in the output folder."),
    ) -> None:
        """Import vehicles from a specification sheet (CSV, units in the header)."""
        _common.guarded(_import)(sheet, outdir, force)

    @vehicles_app.command("search")
    def vehicles_search(
        text: str = typer.Argument("", metavar="TEXT", help="Words that must all occur in the id, name, make, model or class."),
        year: Optional[int] = typer.Option(None, "--year", help="Model year the record must cover."),
    ) -> None:
        """Find vehicles by make, model and year (database and user folders)."""
        _common.guarded(_search)(text, year)
