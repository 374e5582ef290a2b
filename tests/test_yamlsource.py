"""The line-aware YAML reader: places, lines, collected problems, and no stray exceptions."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from utm import yamlsource
from utm.errors import AirspaceError, Problem

TEXT = """\
name: demo
tubes:
  - id: t1
    half_width: 5
  - id: t2
    half_widht: 3
    half_width: -1
"""


def _check(text: str) -> list[Problem]:
    doc = yamlsource.parse(text, "f.yaml")
    top = doc.mapping(required={"tubes"}, optional={"name"})
    if top is not None:
        if "name" in top:
            top["name"].as_str()
        for item in top["tubes"].as_list() or [] if "tubes" in top else []:
            tube = item.as_mapping(required={"id", "half_width"})
            if tube is not None and "half_width" in tube:
                tube["half_width"].as_float(positive=True)
    return doc.problems


def test_every_problem_has_place_and_line() -> None:
    problems = _check(TEXT)
    assert [(p.place, p.line, p.column) for p in problems] == [
        ("tubes[1].half_widht", 6, 5),
        ("tubes[1].half_width", 7, 17),
    ]
    assert "did you mean 'half_width'?" in problems[0].message
    assert problems[1].message == "must be greater than 0, got -1"
    assert str(problems[1]) == "f.yaml:7:17: tubes[1].half_width: must be greater than 0, got -1"


def test_raise_if_problems_raises_the_given_class_in_file_order() -> None:
    doc = yamlsource.parse("a: 1\n", "f.yaml")
    doc.add("z", "late", 9)
    doc.add("a", "early", 1)
    with pytest.raises(AirspaceError) as info:
        doc.raise_if_problems(AirspaceError)
    assert [p.message for p in info.value.problems] == ["early", "late"]


def test_syntax_error_has_line_and_column() -> None:
    doc = yamlsource.parse("a: 1\nb: [1, 2\nc: 3\n", "f.yaml")
    assert len(doc.problems) == 1
    problem = doc.problems[0]
    assert problem.message.startswith("YAML syntax error")
    assert problem.line == 3


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "the file is empty"),
        ("- 1\n- 2\n", "must be a mapping of keys, got a list"),
        ("tubes: 1\ntubes: 2\n", "duplicate key 'tubes' (first given on line 1)"),
        ("tubes: []\n? [1]\n: 2\n", "keys must be plain names, got a list"),
        ("tubes: []\nname: !!python/object:os.system x\n", "unsupported YAML tag"),
        ("tubes: [{id: a, half_width: .nan}]\n", "must be a finite number, got .nan"),
        ("tubes: [{id: a, half_width: 1.0e999}]\n", "must be a finite number"),
        ("tubes: [{id: a, half_width: 1" + "0" * 400 + "}]\n", "must be a finite number"),
        ("tubes: [{id: a, half_width: '5'}]\n", "must be a number, got a string"),
        ("tubes: [{id: a}]\n", "missing required key 'half_width'"),
        ("tubes: 'a\x07'\n", "character U+0007 is not allowed"),
        ("a: 1\n--- 2\n", "expected a single document"),
        ("[" * 3000, "YAML syntax error"),
    ],
)
def test_bad_text_becomes_a_problem(text: str, message: str) -> None:
    problems = _check(text)
    assert any(message in p.message for p in problems), problems


def test_unquoted_exponent_is_a_number() -> None:
    # PyYAML (YAML 1.1) reads 1e3 as a string; users mean a number.
    doc = yamlsource.parse("w: 1e3\nq: '1e3'\n", "f.yaml")
    top = doc.mapping()
    assert top is not None
    assert top["w"].as_float() == 1000.0
    assert top["q"].as_float() is None
    assert doc.problems[0].place == "q"


def test_recursive_anchor_is_harmless() -> None:
    assert any("must be a mapping" in p.message for p in _check("&a [*a]\n"))


def test_undecodable_bytes() -> None:
    doc = yamlsource.parse(b"\xff\xfe\x00", "f.yaml")
    assert "not a UTF-8 text file" in doc.problems[0].message


def test_read_missing_file(tmp_path: Path) -> None:
    doc = yamlsource.read(tmp_path / "nope.yaml")
    assert doc.root is None
    assert "cannot read the file" in doc.problems[0].message


@settings(max_examples=150, deadline=None)
@given(st.one_of(st.text(max_size=200), st.binary(max_size=200)))
def test_arbitrary_text_never_raises(text: str | bytes) -> None:
    doc = yamlsource.parse(text, "f.yaml")
    top = doc.mapping(required={"tubes"}, optional={"name"})
    if top is not None and "tubes" in top:
        for item in top["tubes"].as_list() or []:
            item.scalar()
            item.as_float()
            item.as_str()


def test_yaml11_booleans_are_text_where_text_is_expected() -> None:
    # The "Norway problem": PyYAML reads a plain NO, ON, yes as booleans.
    doc = yamlsource.parse("on: NO\nflag: yes\nok: true\nid: 'yes'\n", "f.yaml")
    top = doc.mapping(optional={"on", "flag", "ok", "id"})
    assert top is not None and set(top) == {"on", "flag", "ok", "id"}
    assert top["on"].as_str() == "NO"
    assert top["id"].as_str() == "yes"
    assert top["ok"].as_bool() is True
    assert top["flag"].as_bool() is None
    assert [p.message for p in doc.problems] == ["must be true or false, got 'yes'"]
    assert top["ok"].as_str() is None  # true is a boolean in YAML 1.2 too


@pytest.mark.parametrize("depth", [yamlsource.MAX_DEPTH + 1, 10_000, 200_000])
def test_nesting_past_the_limit_is_a_problem_with_its_line(depth: int) -> None:
    # Without a limit PyYAML's recursive composer hits RecursionError, which has no line.
    text = "name: deep\ntubes: " + "[" * depth + "]" * depth + "\n"
    doc = yamlsource.parse(text, "f.yaml")
    assert doc.root is None
    [problem] = doc.problems
    assert problem.line == 2
    assert f"nested more than {yamlsource.MAX_DEPTH} levels deep" in problem.message


def test_nesting_up_to_the_limit_is_read() -> None:
    inner = yamlsource.MAX_DEPTH - 2  # the top mapping and the value of 'tubes' are levels too
    doc = yamlsource.parse("tubes: " + "[" * inner + "]" * inner + "\n", "f.yaml")
    assert not doc.problems and doc.root is not None
