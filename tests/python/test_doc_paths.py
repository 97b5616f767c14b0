"""Docs cite only what exists: every repository path a doc names is there, and every
`methods.md §N.M` citation in the code and the docs names a section of docs/methods.md.

The methods were once cited from research notes outside the repository (`methods.md`
beside the checkout), so a reader of the docs or the code could not follow the citation."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

#: Top-level places a cited path may start from (``../shared/`` is the reference material
#: CI keeps beside the checkout).
ROOTS = ("docs/", "python/", "crates/", "tests/", "examples/", "benchmarks/", "scripts/", "fuzz/", "../shared/", ".ci/")
#: Folders a path in a doc may be relative to: the doc's own, the repository, and the core
#: crate (ARCHITECTURE.md lists the crate's `tests/` and `examples/`).
BASES = (REPO, REPO / "crates" / "crashrecon-core")
#: The reference material beside the checkout, where CI keeps it; a clone elsewhere has none.
SHARED = REPO.parent / "shared"

_CODE = re.compile(r"`([^`\s]+)`")
_LINK = re.compile(r"\]\(([^)\s#]+)(?:#[^)]*)?\)")


def _docs() -> list[Path]:
    return sorted((REPO / "docs").rglob("*.md")) + [REPO / "README.md", REPO / "ARCHITECTURE.md"]


def _cited_paths(text: str) -> set[str]:
    out = set()
    for token in set(_CODE.findall(text)) | set(_LINK.findall(text)):
        token = token.rstrip(".,;:").split(":")[0]
        if token.startswith(("http://", "https://", "mailto:")) or any(ch in token for ch in "*{}<>$|"):
            continue
        if token.startswith(ROOTS) or (token.endswith(".md") and "/" not in token and len(token) > 3):
            out.add(token)
    return out


def _ignored_by_git(path: str) -> bool:
    """An output location a command writes (`fuzz/artifacts/`, `out/`): git ignores it."""
    try:
        return subprocess.run(["git", "check-ignore", "-q", path], cwd=REPO, capture_output=True).returncode == 0
    except OSError:
        return False


def test_every_path_a_doc_cites_exists():
    missing = []
    for doc in _docs():
        for path in _cited_paths(doc.read_text(encoding="utf-8")):
            if path.startswith("../shared/") and not SHARED.is_dir():
                continue  # the reference material is not beside this checkout: nothing to check against
            if not any((base / path).exists() for base in (doc.parent, *BASES)) and not _ignored_by_git(path):
                missing.append(f"{doc.relative_to(REPO)}: `{path}`")
    assert not missing, "docs cite paths that do not exist:\n" + "\n".join(sorted(missing))


def _methods_sections() -> set[str]:
    text = (REPO / "docs" / "methods.md").read_text(encoding="utf-8")
    return set(re.findall(r"^##+ (\d+(?:\.\d+)?)[. ]", text, re.M))


#: `methods.md` followed (across a line break and a comment marker) by §N.M or §N.M–N.K
_CITATION = re.compile(r"methods\.md`{0,2}\s*(?:(?://[!/]?|#)\s*)?(?:\(|,)?\s*§(\d+(?:\.\d+)?)(?:[–-](\d+(?:\.\d+)?))?")


def test_every_methods_citation_names_a_section_of_docs_methods():
    sections = _methods_sections()
    assert {"1.2", "1.3", "2.5", "4.2"} <= sections
    files = [*REPO.glob("python/crashrecon/**/*.py"), *REPO.glob("crates/crashrecon-core/src/**/*.rs"),
             *REPO.glob("tests/python/*.py"), *_docs()]
    bad, seen = [], 0
    for path in files:
        text = path.read_text(encoding="utf-8")
        for m in _CITATION.finditer(text):
            seen += 1
            for number in filter(None, m.groups()):
                if number not in sections:
                    bad.append(f"{path.relative_to(REPO)}: §{number}")
        # a bare `methods.md` outside docs/ must say where it is
        if path.parent != REPO / "docs" and path.name not in ("schema_doc.py", Path(__file__).name):
            for m in re.finditer(r"(?<![/\w.])methods\.md", text):
                bad.append(f"{path.relative_to(REPO)}: `methods.md` without its folder (docs/methods.md)")
    assert seen >= 20, f"only {seen} citations found: the pattern no longer matches the code"
    assert not bad, "\n".join(sorted(set(bad)))
