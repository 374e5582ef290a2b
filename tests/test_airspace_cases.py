"""The corpus of broken airspace files: each one says, in its ``# expect:`` lines, exactly
which problems a user must be shown (place, line, message), and no other may appear."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from utm.airspace import load_airspace
from utm.errors import AirspaceError

CASES = Path(__file__).parent / "airspace_cases"
EXPECT = re.compile(r"^# expect: (?P<place>[^:]*):(?P<line>\d+): (?P<message>.+)$")


def _expected(path: Path) -> list[tuple[str, int, str]]:
    found = []
    for text in path.read_text(encoding="utf-8").splitlines():
        m = EXPECT.match(text)
        if m:
            found.append((m["place"], int(m["line"]), m["message"]))
    return found


def test_corpus_is_there() -> None:
    assert len(list(CASES.glob("*.yaml"))) >= 15


@pytest.mark.parametrize("path", sorted(CASES.glob("*.yaml")), ids=lambda p: p.stem)
def test_broken_file_reports_exactly_its_problems(path: Path) -> None:
    expected = _expected(path)
    assert expected, f"{path.name} has no '# expect:' lines"
    with pytest.raises(AirspaceError) as info:
        load_airspace(path)
    problems = info.value.problems
    assert len(problems) == len(expected), "\n".join(map(str, problems))
    for problem, (place, line, message) in zip(problems, expected, strict=True):
        assert problem.file == str(path)
        assert (problem.place, problem.line) == (place, line), str(problem)
        assert message in problem.message, str(problem)
        # What the user reads: file:line:column: place: message
        assert str(problem).startswith(f"{path}:{line}:")
        if place:
            assert f" {place}: " in str(problem)
