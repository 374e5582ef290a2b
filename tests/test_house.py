"""The house rules of issue 11 that a grep can hold: every reference to the specification
points into the repository (docs/specification.md, by a section it has), and OS error numbers
are compared by name."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FOLDERS = ("utm", "agents", "tests", "benchmarks", "docs", "scenarios", "airspaces", ".ci")
SUFFIXES = {".py", ".md", ".yaml", ".yml", ".toml", ".sh", ""}


def _texts() -> list[tuple[str, str]]:
    files = [ROOT / "README.md", ROOT / "pyproject.toml"]
    for folder in FOLDERS:
        files += [p for p in (ROOT / folder).rglob("*") if p.is_file() and p.suffix in SUFFIXES]
    out = []
    for path in files:
        try:
            out.append((str(path.relative_to(ROOT)), path.read_text()))
        except UnicodeDecodeError:
            continue  # a binary file
    return out


def test_the_specification_is_the_one_in_docs_and_every_section_cited_exists() -> None:
    spec = (ROOT / "docs" / "specification.md").read_text()
    sections = set(re.findall(r"^## §(\d+)", spec, flags=re.M))
    assert sections == {str(n) for n in range(1, 8)}
    outside: list[str] = []
    missing: list[str] = []
    here = str(Path(__file__).relative_to(ROOT))
    for name, text in _texts():
        if name == here:
            continue
        # "SPEC section N" pointed at a document that was never in the repository.
        outside += [f"{name}: {m.group(0)}" for m in re.finditer(r"\bSPEC\b.{0,20}", text)]
        for m in re.finditer(r"specification(?:\.md)? §(\d+)(?:-§(\d+))?", text):
            missing += [f"{name}: {m.group(0)}" for n in m.groups() if n and n not in sections]
    assert outside == []
    assert missing == []


def test_os_errors_are_told_by_name_not_number() -> None:
    numbered = [
        f"{name}: {m.group(0)}"
        for name, text in _texts()
        if name.endswith(".py")
        for m in re.finditer(r"errno\s*[!=]=\s*\d+", text)
    ]
    assert numbered == []


def test_every_test_marked_slow_by_name_still_exists() -> None:
    # conftest.SLOW_TESTS marks tests by node id prefix: a renamed test would silently fall
    # back into the unit tests' minute (-m "not fleet and not slow").
    from tests.conftest import SLOW_TESTS

    stale = []
    for prefix in SLOW_TESTS:
        path, _, name = prefix.partition("::")
        source = ROOT / path
        tests = (
            re.findall(r"^def (test\w*)", source.read_text(), flags=re.M) if source.exists() else []
        )
        if not any(t.startswith(name) for t in tests):
            stale.append(prefix)
    assert stale == []
