"""The fast state codec (msgspec) says exactly what the checked one (json + field checks) says:
the same JSON document out, the same state or a FleetError in, on any input."""

from __future__ import annotations

import json
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.test_protocol import states
from utm.errors import FleetError
from utm.fleet.wire import protocol as proto

json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**60), 2**60)
    | st.floats(allow_nan=False)
    | st.text(max_size=8),
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner, max_size=3)
    ),
    max_leaves=6,
)
FIELDS = list(proto.State.__dataclass_fields__)


def _outcome(decode: Any, data: bytes) -> proto.State | str:
    try:
        return decode(data)  # type: ignore[no-any-return]
    except FleetError:
        return "FleetError"


@given(states)
def test_encode_writes_what_json_dumps_writes(state: proto.State) -> None:
    reference = json.dumps(state.to_dict(), separators=(",", ":"), allow_nan=False).encode()
    data = proto.encode(state)
    # The same document; a number may be spelled otherwise (1e-9 for 1e-09), never valued so.
    assert json.loads(data) == json.loads(reference) == state.to_dict()
    assert proto.State.decode(reference) == proto.State.decode(data) == state


@given(states, st.dictionaries(st.sampled_from(FIELDS), json_values, min_size=1, max_size=3),
       st.sets(st.sampled_from(FIELDS), max_size=2))  # fmt: skip
def test_fast_and_checked_decoders_agree(
    state: proto.State, changes: dict[str, Any], dropped: set[str]
) -> None:
    obj = {**state.to_dict(), **changes}
    for name in dropped:
        obj.pop(name, None)
    data = json.dumps(obj).encode()
    assert _outcome(proto.State.decode, data) == _outcome(proto.State.decode_checked, data)


@pytest.mark.parametrize(
    "text",
    ['{"t": 1e400}', '{"seq": 9007199254740992}', '{"leg": true}', '{"seq": 1.0}',
     '{"p": [1, 2, 3]}', '{"uav": 5}', '{"v": [NaN, 0]}', '{"xi": [1e999, 0]}'],
)  # fmt: skip
def test_what_json_refuses_the_fast_path_refuses(text: str) -> None:
    base = proto.encode(
        proto.State("u", 1, 0.0, 0.0, (0, 0), (0, 0), (0, 0), (0, 0), 5.0, 1.0, 0, "t", "tube")
    )
    data = json.dumps({**json.loads(base), **json.loads(text.replace("NaN", "0"))}).encode()
    if "NaN" in text:
        data = data.replace(b'"v": [0, 0]', b'"v": [NaN, 0]')
    with pytest.raises(FleetError, match="malformed state"):
        proto.State.decode(data)


def test_a_non_finite_state_is_not_encoded() -> None:
    state = proto.State("u", 1, float("nan"), 0.0, (0, 0), (0, 0), (0, 0), (0, 0), 5.0, 1.0, 0,
                        "t", "tube")  # fmt: skip
    with pytest.raises(FleetError, match="not finite"):
        proto.encode(state)


def test_numpy_numbers_are_written_as_numbers() -> None:
    import numpy as np

    state = proto.State("u", np.int64(3), np.float32(1.5), np.float64(2.0), (np.float64(1), 2.0),
                        (0, 0), (0, 0), (0, 0), 5, 1.0, np.int32(0), "t", "tube")  # fmt: skip
    assert json.loads(proto.encode(state))["seq"] == 3
    assert proto.State.decode(proto.encode(state)).t == 1.5
