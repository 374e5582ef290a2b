"""The wire protocol: payload round trips, key expressions, the spatial cell scheme."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from utm.errors import FleetError
from utm.fleet.wire import protocol as proto

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)
positive = st.floats(min_value=1e-3, max_value=1e3, allow_nan=False)
vec2 = st.tuples(finite, finite)
names = st.from_regex(r"[A-Za-z0-9_.\-]{1,20}", fullmatch=True)

states = st.builds(
    proto.State,
    uav=names,
    seq=st.integers(0, 2**40),
    t=finite,
    wall=finite,
    p=vec2,
    v=vec2,
    xi=vec2,
    v_c=vec2,
    l=positive,
    v_max=positive,
    leg=st.integers(0, 1000),
    tube=names,
    area=st.sampled_from(["tube", "extension", "left_standby", "right_ready"]),
)

tube_specs = st.builds(
    proto.TubeSpec,
    id=names,
    from_node=names,
    to_node=names,
    start=st.just((0.0, 0.0)),
    end=st.tuples(st.floats(1.0, 1e4), finite),
    half_width=positive,
    max_speed=st.none() | positive,
)

events = st.builds(
    proto.Event,
    uav=names,
    kind=st.sampled_from(proto.EVENT_KINDS),
    t=finite,
    wall=finite,
    leg=st.integers(-1, 100),
    tube=st.none() | names,
    p=vec2,
    info=st.dictionaries(names, st.integers() | st.text(max_size=10) | finite, max_size=4),
)


@given(states)
def test_state_round_trips(state: proto.State) -> None:
    assert proto.State.decode(proto.encode(state)) == state


@given(events)
def test_event_round_trips(event: proto.Event) -> None:
    assert proto.Event.decode(proto.encode(event)) == event


@given(st.lists(tube_specs, min_size=1, max_size=5))
def test_route_reply_round_trips(tubes: list[proto.TubeSpec]) -> None:
    reply = proto.RouteReply(tuple(tubes))
    back = proto.RouteReply.decode(proto.encode(reply))
    assert back == reply
    assert json.loads(proto.encode(reply))["length_m"] == pytest.approx(reply.length)


@given(
    st.one_of(
        st.builds(lambda a, b: proto.RouteRequest(origin=a, destination=b), names, names),
        st.builds(lambda ts: proto.RouteRequest(tubes=tuple(ts)), st.lists(names, min_size=1)),
    )
)
def test_route_request_round_trips(request: proto.RouteRequest) -> None:
    assert proto.RouteRequest.decode(proto.encode(request)) == request


@given(st.builds(proto.FleetStatus, finite, finite, *[st.integers(0, 10**6)] * 9))
def test_status_round_trips(status: proto.FleetStatus) -> None:
    assert proto.FleetStatus.decode(proto.encode(status)) == status


def test_error_reply_round_trips() -> None:
    err = proto.ErrorReply("NoRouteError", "no route from node 'A' to node 'Z'")
    assert proto.ErrorReply.decode(proto.encode(err)) == err


def _state_dict() -> dict[str, object]:
    return proto.State(
        "u1", 0, 1.0, 2.0, (0, 0), (0, 0), (0, 0), (0, 0), 5.0, 1.0, 0, "t", "tube"
    ).to_dict()


def test_unknown_fields_are_ignored() -> None:
    doc = _state_dict() | {"battery": 0.8}
    assert proto.State.decode(json.dumps(doc)).uav == "u1"


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"xi": [1.0]}, "'xi' must be a pair of finite numbers"),
        ({"t": "now"}, "'t' must be a finite number"),
        ({"seq": 1.5}, "'seq' must be an integer"),
        ({"uav": None}, "'uav' must be a string"),
        ({"l": True}, "'l' must be a finite number"),
        # Values no float or SQLite integer holds are malformed, not exceptions.
        ({"t": 10**400}, "'t' must be a finite number"),
        ({"xi": [10**400, 0]}, "'xi' must be a pair of finite numbers"),
        ({"seq": 2**63}, "'seq' must be an integer within"),
        ({"area": "x" * 5000}, "'area' must be a string of at most"),
    ],
)
def test_malformed_state_names_the_field(change: dict[str, object], message: str) -> None:
    with pytest.raises(FleetError, match=message):
        proto.State.decode(json.dumps(_state_dict() | change))


def test_hostile_payloads_are_malformed_not_exceptions() -> None:
    nested = "[" * 100_000 + "]" * 100_000
    with pytest.raises(FleetError, match="bytes >"):
        proto.State.decode(nested)
    with pytest.raises(FleetError, match="nested too deeply"):
        proto.Event.decode("[" * 30_000 + "]" * 30_000)
    huge_name = json.dumps(_state_dict() | {"uav": "u" * 1_000_000})
    with pytest.raises(FleetError, match="bytes >"):
        proto.State.decode(huge_name)
    with pytest.raises(FleetError) as caught:
        proto.State.decode(json.dumps(_state_dict() | {"t": "x" * 3000}))
    assert len(str(caught.value)) < 200  # a bad field is never echoed back whole


@given(st.binary(max_size=64))
def test_garbage_is_a_fleet_error(data: bytes) -> None:
    for cls in (proto.State, proto.Event, proto.RouteReply, proto.RouteRequest, proto.FleetStatus):
        with pytest.raises(FleetError):
            cls.decode(data)


def test_missing_field_and_nan() -> None:
    doc = _state_dict()
    del doc["v_c"]
    with pytest.raises(FleetError, match="'v_c'"):
        proto.State.decode(json.dumps(doc))
    with pytest.raises(FleetError, match="finite"):
        proto.State.decode(json.dumps(_state_dict() | {"t": math.nan}))
    with pytest.raises(FleetError, match="cannot encode"):
        proto.encode(
            proto.State("u", 0, math.inf, 0, (0, 0), (0, 0), (0, 0), (0, 0), 1, 1, 0, "t", "a")
        )


def test_route_request_needs_one_form() -> None:
    with pytest.raises(FleetError, match="either"):
        proto.RouteRequest(origin="A", destination="B", tubes=("t",))
    with pytest.raises(FleetError, match="either"):
        proto.RouteRequest(origin="A")
    with pytest.raises(FleetError, match="empty"):
        proto.RouteRequest(tubes=())
    assert proto.RouteRequest.decode('{"origin":"A","destination":"B"}').weight == "length"


def test_unknown_event_kind() -> None:
    with pytest.raises(FleetError, match="unknown event kind 'exploded'"):
        proto.Event("u", "exploded", 0, 0, 0, None, (0, 0))


def test_keys() -> None:
    assert proto.state_key("demo", (-3, 12), "uav1") == "utm/demo/state/-3/12/uav1"
    assert proto.cell_key("demo", (-3, 12)) == "utm/demo/state/-3/12"
    assert proto.uav_of_key("utm/demo/state/-3/12/uav1") == "uav1"
    proto.check_sender("uav1", "utm/demo/event/uav1")
    with pytest.raises(FleetError, match="claims to be from 'uav2'"):
        proto.check_sender("uav2", "utm/demo/state/0/0/uav1")
    assert proto.alive_key("demo", "uav1") == "utm/demo/alive/uav1"
    assert proto.event_key("demo", "uav1") == "utm/demo/event/uav1"
    assert proto.route_key("demo") == "utm/demo/route"
    assert proto.status_key("demo") == "utm/demo/status"
    assert proto.state_wildcard("demo") == "utm/demo/state/**"
    assert proto.uav_of_alive_key("demo", "utm/demo/alive/uav7") == "uav7"
    with pytest.raises(FleetError):
        proto.uav_of_alive_key("demo", "utm/other/alive/uav7")


@pytest.mark.parametrize("bad", ["", "a/b", "a*", "x$y", "q?", "#", "with space"])
def test_names_that_cannot_be_key_chunks(bad: str) -> None:
    with pytest.raises(FleetError, match="invalid UAV id"):
        proto.alive_key("demo", bad)
    with pytest.raises(FleetError, match="invalid fleet name"):
        proto.status_key(bad)


def _square_distance(cell: tuple[int, int], p: tuple[float, float], side: float) -> float:
    dx = max(cell[0] * side - p[0], 0.0, p[0] - (cell[0] + 1) * side)
    dy = max(cell[1] * side - p[1], 0.0, p[1] - (cell[1] + 1) * side)
    return math.hypot(dx, dy)


@given(
    p=st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)),
    radius_in_sides=st.floats(0.0, 4.0),
    side=st.floats(0.5, 100.0),
)
def test_cells_within_are_exactly_the_cells_within_the_radius(
    p: tuple[float, float], radius_in_sides: float, side: float
) -> None:
    radius = radius_in_sides * side
    cells = proto.cells_within(p, radius, side)
    assert len(cells) == len(set(cells))
    assert proto.cell_of(p, side) in cells
    cx, cy = proto.cell_of(p, side)
    reach = math.ceil(radius / side) + 3
    brute = {
        (i, j)
        for i in range(cx - reach, cx + reach + 1)
        for j in range(cy - reach, cy + reach + 1)
        if _square_distance((i, j), p, side) <= radius
    }
    # The cell a state is published in is always listened to, even where the division in
    # cell_of rounds a point just across a cell's edge (y = -5e-324 gives row 0, not -1).
    assert set(cells) == brute | {(cx, cy)}
    if side > radius:
        assert 1 <= len(cells) <= 9


@given(
    p=st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)),
    offset=st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)),
    r_d=st.floats(1.0, 50.0),
    side_factor=st.floats(0.3, 3.0),
)
def test_every_uav_within_r_d_publishes_on_a_subscribed_cell(
    p: tuple[float, float],
    offset: tuple[float, float],
    r_d: float,
    side_factor: float,
) -> None:
    side = r_d * side_factor
    q = (p[0] + offset[0] * r_d * 0.7, p[1] + offset[1] * r_d * 0.7)  # |q - p| <= 0.99 r_d
    assert proto.cell_of(q, side) in proto.cells_within(p, r_d, side)


def test_cell_arguments_are_checked() -> None:
    with pytest.raises(FleetError, match="side"):
        proto.cell_of((0, 0), 0.0)
    with pytest.raises(FleetError, match="radius"):
        proto.cells_within((0, 0), math.inf, 1.0)
    with pytest.raises(FleetError, match="position"):
        proto.cell_of((math.nan, 0), 1.0)
