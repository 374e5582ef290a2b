"""The fleet's wire protocol: key expressions, JSON payloads and the spatial cell scheme.

docs/protocol.md is the reference for people; this module is the reference for code. Every key
lives under ``utm/<fleet>/``:

========================================  ==========================================  ==========
key                                        payload                                     congestion
========================================  ==========================================  ==========
``utm/<fleet>/state/<cx>/<cy>/<uav>``      :class:`State`, each control period          DROP
``utm/<fleet>/alive/<uav>``                liveliness token, no payload                 --
``utm/<fleet>/done/<uav>``                 liveliness token, declared on landing        --
``utm/<fleet>/last/<uav>``                 queryable (manager): :class:`LastRequest`
                                           in, :class:`LastReply` out                  --
``utm/<fleet>/route``                      queryable: :class:`RouteRequest` in,
                                           :class:`RouteReply` or :class:`ErrorReply` out  --
``utm/<fleet>/event/<uav>``                :class:`Event`                               BLOCK
``utm/<fleet>/status``                     :class:`FleetStatus`, about once a second     BLOCK
========================================  ==========================================  ==========

Payloads are UTF-8 JSON objects (Zenoh encoding ``application/json``). Decoders ignore fields
they do not know, so that a newer sender can add fields without breaking older receivers; a
missing or mistyped field raises :class:`~utm.errors.FleetError`.

All positions are m in the airspace's local east-north frame, velocities m/s, times s.
``t`` is scenario time (``(wall - epoch) * speedup``); ``wall`` is Unix time, only for latency.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, fields
from typing import Any, Literal, Protocol

import msgspec
import numpy as np
from numpy.typing import ArrayLike

from utm.errors import FleetError

PREFIX = "utm"
ENCODING = "application/json"

_NAME = re.compile(r"^[A-Za-z0-9_.\-]+$")

MAX_PAYLOAD = 65_536
"""Largest message, bytes, a receiver decodes (a route of a few hundred tubes fits)."""

MAX_NAME = 64
"""Longest fleet name, UAV id or tube id accepted, characters."""

MAX_TEXT = 4096
"""Longest string field of any message, characters."""

MAX_INT = 2**53
"""Integers beyond JSON's exact range (|n| >= 2**53) are malformed."""

Vec2 = tuple[float, float]

EventKind = Literal[
    "ready", "departed", "arrived", "leg", "completed", "stopped", "failed", "rejected", "rerouted"
]
EVENT_KINDS: tuple[str, ...] = (
    "ready",
    "departed",
    "arrived",
    "leg",
    "completed",
    "stopped",
    "failed",
    "rejected",
    "rerouted",
)
"""Event kinds, in the order they can happen to one UAV (docs/protocol.md, "Events");
``rejected`` (a received message the agent refused, utm.fleet.wire.plausibility) at any time;
``rerouted`` (it took another way from the end of its current leg: ``info`` has the new
``route``, ``old_rest``, ``new_rest`` and both expected times) in flight."""


def check_name(name: str, what: str) -> str:
    """Return ``name`` if it can be one chunk of a key expression, else raise FleetError.

    Fleet names and UAV ids become key chunks: letters, digits, ``_ . -`` only (no ``/``, no
    Zenoh wildcard or special characters ``* $ ? #``).
    """
    if not is_name(name):
        raise FleetError(
            f"invalid {what} {name!r}: use letters, digits, '_', '.' or '-' (it becomes part of a "
            "Zenoh key)"
        )
    return name


def is_name(name: object) -> bool:
    """Whether ``name`` is a string that can be one key chunk, at most MAX_NAME long."""
    return isinstance(name, str) and len(name) <= MAX_NAME and bool(_NAME.match(name))


# -- key expressions ------------------------------------------------------------------------


def fleet_prefix(fleet: str) -> str:
    """``utm/<fleet>``."""
    return f"{PREFIX}/{check_name(fleet, 'fleet name')}"


def state_key(fleet: str, cell: tuple[int, int], uav: str) -> str:
    """``utm/<fleet>/state/<cx>/<cy>/<uav>``: where UAV ``uav`` in ``cell`` publishes its state.

    The UAV id is in the key so that the access-control rules can bind it to the sender's
    certificate (docs/protocol.md, "Security").
    """
    return f"{cell_key(fleet, cell)}/{check_name(uav, 'UAV id')}"


def cell_key(fleet: str, cell: tuple[int, int]) -> str:
    """``utm/<fleet>/state/<cx>/<cy>``: the states of one cell are ``cell_key(...)/*``."""
    return f"{fleet_prefix(fleet)}/state/{int(cell[0])}/{int(cell[1])}"


def uav_of_key(key: str) -> str:
    """The last chunk of a state or event key: the UAV the key belongs to."""
    return key.rsplit("/", 1)[-1]


def check_sender(uav: str, key: str) -> None:
    """FleetError unless the ``uav`` field of a state or event names the UAV of its key.

    The access-control rules let a UAV's certificate put only on keys ending with its id, so
    a message whose ``uav`` field names another UAV is a forgery (or a bug) and is dropped.
    """
    owner = uav_of_key(key)
    if uav != owner:
        raise FleetError(f"message on {key!r} claims to be from {uav[:64]!r}, not {owner!r}")


def state_wildcard(fleet: str) -> str:
    """``utm/<fleet>/state/**``: every state of the fleet (the manager, observers)."""
    return f"{fleet_prefix(fleet)}/state/**"


def alive_key(fleet: str, uav: str) -> str:
    """``utm/<fleet>/alive/<uav>``: the liveliness token of one agent."""
    return f"{fleet_prefix(fleet)}/alive/{check_name(uav, 'UAV id')}"


def alive_wildcard(fleet: str) -> str:
    """``utm/<fleet>/alive/*``: every agent's liveliness token."""
    return f"{fleet_prefix(fleet)}/alive/*"


def uav_of_alive_key(fleet: str, key: str) -> str:
    """The UAV id in a liveliness key of ``fleet``; FleetError if ``key`` is not one."""
    head = f"{fleet_prefix(fleet)}/alive/"
    uav = key[len(head) :] if key.startswith(head) else ""
    if not uav or not _NAME.match(uav):
        raise FleetError(f"{key!r} is not a liveliness key of fleet {fleet!r}")
    return uav


def done_key(fleet: str, uav: str) -> str:
    """``utm/<fleet>/done/<uav>``: a liveliness token an agent declares as it lands, before
    its ``alive`` token goes with its session: its neighbours then know it left for good
    (docs/protocol.md, "A silent neighbour stays an obstacle")."""
    return f"{fleet_prefix(fleet)}/done/{check_name(uav, 'UAV id')}"


def done_wildcard(fleet: str) -> str:
    """``utm/<fleet>/done/*``: every agent's ``done`` token."""
    return f"{fleet_prefix(fleet)}/done/*"


def token_of_key(fleet: str, key: str) -> tuple[str, str]:
    """``(kind, uav)`` of a liveliness key of ``fleet``, kind ``alive`` or ``done``;
    FleetError if ``key`` is neither."""
    head = fleet_prefix(fleet) + "/"
    kind, _, uav = key[len(head) :].partition("/") if key.startswith(head) else ("", "", "")
    if kind not in ("alive", "done") or not _NAME.match(uav):
        raise FleetError(f"{key!r} is not a liveliness key of fleet {fleet!r}")
    return kind, uav


def last_key(fleet: str, uav: str | None = None) -> str:
    """``utm/<fleet>/last/<uav>``: where UAV ``uav`` asks the manager for the last states
    near it (:class:`LastRequest`, :class:`LastReply`); its certificate may query only its
    own, and only the manager may answer (docs/protocol.md, "Last states").
    ``uav=None``: ``utm/<fleet>/last/*``, the manager's queryable."""
    return f"{fleet_prefix(fleet)}/last/{'*' if uav is None else check_name(uav, 'UAV id')}"


LANDED = "landed"
"""``State.area`` of a UAV's last states, sent as it lands: its neighbours stop holding it."""


def route_key(fleet: str, uav: str | None = None) -> str:
    """``utm/<fleet>/route``: the manager's route service (a queryable), for observers and
    plain fleets; ``utm/<fleet>/route/<uav>``: the same service for one UAV, the only route key
    its certificate may query (docs/protocol.md, "Security"), so a request cannot claim
    another UAV."""
    base = f"{fleet_prefix(fleet)}/route"
    return base if uav is None else f"{base}/{uav}"


def event_key(fleet: str, uav: str) -> str:
    """``utm/<fleet>/event/<uav>``: events of one UAV."""
    return f"{fleet_prefix(fleet)}/event/{check_name(uav, 'UAV id')}"


def event_wildcard(fleet: str) -> str:
    """``utm/<fleet>/event/*``: events of every UAV."""
    return f"{fleet_prefix(fleet)}/event/*"


def status_key(fleet: str) -> str:
    """``utm/<fleet>/status``: the manager's live summary."""
    return f"{fleet_prefix(fleet)}/status"


# -- the spatial cell scheme ----------------------------------------------------------------


def cell_of(p: ArrayLike, side: float) -> tuple[int, int]:
    """The cell ``(floor(x / side), floor(y / side))`` that contains position ``p``.

    Parameters
    ----------
    p : (2,) float
        Position, m.
    side : float
        Cell side, m: one value for the whole fleet (docs/protocol.md, "Cells").
    """
    _check_side(side)
    x, y = _xy(p)
    return (math.floor(x / side), math.floor(y / side))


def cells_within(p: ArrayLike, radius: float, side: float) -> list[tuple[int, int]]:
    """Every cell whose closed square lies within ``radius`` of ``p``, sorted.

    A UAV subscribes to these cells with ``radius = r_d``: any UAV whose position is within r_d
    publishes on one of them, and no cell beyond r_d is subscribed. With ``side > radius``
    there are at most 9 cells.

    Parameters
    ----------
    p : (2,) float
        Position of the subscriber, m.
    radius : float
        Detection radius r_d, m (finite, >= 0).
    side : float
        Cell side, m.

    Returns
    -------
    list of (int, int)
    """
    _check_side(side)
    if not (math.isfinite(radius) and radius >= 0):
        raise FleetError(f"the cell radius must be finite and >= 0, got {radius}")
    x, y = _xy(p)
    cx, cy = cell_of(p, side)
    reach = math.ceil(radius / side) + 1
    cells = []
    for i in range(cx - reach, cx + reach + 1):
        dx = max(i * side - x, 0.0, x - (i + 1) * side)
        if dx > radius and i != cx:
            continue
        for j in range(cy - reach, cy + reach + 1):
            dy = max(j * side - y, 0.0, y - (j + 1) * side)
            # The cell that cell_of() assigns is always in (x / side can underflow to -0.0).
            if math.hypot(dx, dy) <= radius or (i, j) == (cx, cy):
                cells.append((i, j))
    return cells


def _xy(p: ArrayLike) -> tuple[float, float]:
    a = np.asarray(p, dtype=float).reshape(-1)
    if a.shape != (2,) or not np.all(np.isfinite(a)):
        raise FleetError(f"a position must be two finite numbers, got {p!r}")
    return float(a[0]), float(a[1])


def _check_side(side: float) -> None:
    if not (math.isfinite(side) and side > 0):
        raise FleetError(f"the cell side must be finite and positive, got {side}")


# -- payloads ---------------------------------------------------------------------------------


class _Payload(Protocol):
    def to_dict(self) -> dict[str, Any]: ...


def encode(payload: _Payload) -> bytes:
    """UTF-8 JSON of a payload (compact, no NaN: JSON has none)."""
    if type(payload) is State:  # the message sent most: the same bytes, 20 times cheaper
        return payload.encode()
    try:
        return json.dumps(payload.to_dict(), separators=(",", ":"), allow_nan=False).encode()
    except ValueError as error:
        raise FleetError(f"cannot encode {type(payload).__name__}: {error}") from error


def _load(data: bytes | str, what: str) -> Mapping[str, Any]:
    if len(data) > MAX_PAYLOAD:
        raise FleetError(f"malformed {what} message: {len(data)} bytes > {MAX_PAYLOAD}")
    try:
        obj = json.loads(data)
    except (ValueError, UnicodeDecodeError) as error:
        raise FleetError(f"malformed {what} message: not JSON ({error})") from error
    except RecursionError:
        raise FleetError(f"malformed {what} message: nested too deeply") from None
    if not isinstance(obj, dict):
        raise FleetError(f"malformed {what} message: a JSON object is expected")
    return obj


def _finite(value: object) -> float | None:
    """``value`` as a finite float, or None (not a number, non-finite, or an integer such as
    10**400 that no float holds)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    try:
        number = float(value)
    except OverflowError:
        return None
    return number if math.isfinite(number) else None


class _Fields:
    """Typed access to a decoded JSON object, every error naming the message and the field."""

    def __init__(self, obj: Mapping[str, Any], what: str) -> None:
        self.obj = obj
        self.what = what

    def _bad(self, name: str, expected: str) -> FleetError:
        got = repr(self.obj.get(name, "<missing>"))
        if len(got) > 80:  # never echo a huge field back into a log
            got = got[:77] + "..."
        return FleetError(f"malformed {self.what} message: {name!r} must be {expected}, got {got}")

    def number(self, name: str, *, optional: bool = False) -> float | None:
        value = self.obj.get(name)
        if value is None and optional:
            return None
        number = _finite(value)
        if number is None:
            raise self._bad(name, "a finite number")
        return number

    def real(self, name: str) -> float:
        value = self.number(name)
        assert value is not None  # number() raises unless optional
        return value

    def integer(self, name: str) -> int:
        value = self.obj.get(name)
        if isinstance(value, bool) or not isinstance(value, int) or not -MAX_INT < value < MAX_INT:
            raise self._bad(name, "an integer within +-2**53")
        return value

    def text(self, name: str, *, optional: bool = False) -> str | None:
        value = self.obj.get(name)
        if value is None and optional:
            return None
        if not isinstance(value, str) or len(value) > MAX_TEXT:
            raise self._bad(name, f"a string of at most {MAX_TEXT} characters")
        return value

    def string(self, name: str) -> str:
        value = self.text(name)
        assert value is not None
        return value

    def vec2(self, name: str) -> Vec2:
        value = self.obj.get(name)
        pair = [_finite(c) for c in value] if isinstance(value, list | tuple) else []
        if len(pair) != 2 or pair[0] is None or pair[1] is None:
            raise self._bad(name, "a pair of finite numbers [x, y]")
        return (pair[0], pair[1])

    def mapping(self, name: str) -> dict[str, Any]:
        value = self.obj.get(name, {})
        if not isinstance(value, dict):
            raise self._bad(name, "a JSON object")
        return dict(value)


@dataclass(frozen=True, slots=True)
class State:
    """One UAV's state, published every control period on the key of the cell of ``p``.

    The control law of a receiver uses ``xi`` only (and ``p`` for the detection radius);
    ``uav`` is an opaque sender token, used to keep the latest state per sender, to measure
    latency and loss and by the manager to attribute states; the law never reads it.

    Attributes
    ----------
    uav : str
        Sender token (the agent's UAV id).
    seq : int
        Sequence number, +1 per published state (loss and duplicate detection).
    t : float
        Scenario time of the measurement, s.
    wall : float
        Unix time when it was published, s (latency only; every host needs a synchronised clock).
    p, v : (float, float)
        Position, m, and velocity, m/s.
    xi : (float, float)
        Filtered position xi = p + v / l (eq. FilteredPosition), m.
    v_c : (float, float)
        The velocity command the sender holds from ``t`` until its next step, m/s. Since
        d(xi)/dt = v_c exactly (specification §5), a receiver knows the sender's filtered position
        at any later time of that step: ``xi + v_c (t_now - t)``.
    l : float
        Autopilot gain l of the sender, 1/s.
    v_max : float
        The sender's maximum speed v_m, m/s.
    leg : int
        Index of the current leg in the sender's route (0-based).
    tube : str
        Id of the tube of the current leg.
    area : str
        The sender's area in its tube's frame (``tube``, ``extension``, ``left_standby``...).
    """

    uav: str
    seq: int
    t: float
    wall: float
    p: Vec2
    v: Vec2
    xi: Vec2
    v_c: Vec2
    l: float  # noqa: E741 (the paper's name)
    v_max: float
    leg: int
    tube: str
    area: str

    def to_dict(self) -> dict[str, Any]:
        """The JSON object (docs/protocol.md, "State")."""
        return {
            "uav": self.uav,
            "seq": self.seq,
            "t": self.t,
            "wall": self.wall,
            "p": list(self.p),
            "v": list(self.v),
            "xi": list(self.xi),
            "v_c": list(self.v_c),
            "l": self.l,
            "v_max": self.v_max,
            "leg": self.leg,
            "tube": self.tube,
            "area": self.area,
        }

    def encode(self) -> bytes:
        """:func:`encode` of this state, by msgspec: the JSON document ``json.dumps`` writes
        (a number may be spelled otherwise, 1e-9 for 1e-09, and reads back bit for bit). The
        numbers are checked first: msgspec would write a NaN as null."""
        # A finite sum proves every number finite; an overflowing one is checked number by number.
        if not math.isfinite(_sum_of_numbers(self)) and not all(
            math.isfinite(x) for x in _numbers_of(self)
        ):
            raise FleetError("cannot encode State: a number is not finite")
        return _STATE_JSON.encode(self)

    @classmethod
    def decode(cls, data: bytes | str) -> State:
        """Parse a state message; FleetError if malformed.

        msgspec decodes a well-formed state with its types checked (no bool for a number, no
        float for an integer; bench_wire.py: several times cheaper than json.loads and a check
        per field), then a few sums bound its numbers and strings. Anything that fails, or
        would need a closer look, goes through :meth:`decode_checked`, which decides and says
        what is wrong: both always agree (tests/test_wire.py)."""
        if len(data) <= MAX_PAYLOAD:
            try:
                w = _STATE_WIRE.decode(data)
            except msgspec.DecodeError:  # ValidationError too
                return cls.decode_checked(data)
            if (
                math.isfinite(_sum_of_numbers(w))
                and -MAX_INT < w.seq < MAX_INT
                and -MAX_INT < w.leg < MAX_INT
                and len(w.uav) + len(w.tube) + len(w.area) <= MAX_TEXT
            ):
                return w
        return cls.decode_checked(data)

    @classmethod
    def decode_checked(cls, data: bytes | str) -> State:
        """:meth:`decode` with the standard library and a check per field, naming the first
        field that is wrong in its FleetError."""
        f = _Fields(_load(data, "state"), "state")
        return cls(
            uav=f.string("uav"),
            seq=f.integer("seq"),
            t=f.real("t"),
            wall=f.real("wall"),
            p=f.vec2("p"),
            v=f.vec2("v"),
            xi=f.vec2("xi"),
            v_c=f.vec2("v_c"),
            l=f.real("l"),
            v_max=f.real("v_max"),
            leg=f.integer("leg"),
            tube=f.string("tube"),
            area=f.string("area"),
        )


def _numbers_of(s: State) -> tuple[float, ...]:
    """A state's real numbers, one by one."""
    return (s.t, s.wall, *s.p, *s.v, *s.xi, *s.v_c, s.l, s.v_max)


def _sum_of_numbers(s: State) -> float:
    """The sum of a state's real numbers: finite only if every one is (a finite sum that
    overflows is a false alarm, and only sends a state the slow way)."""
    return (s.t + s.wall + s.p[0] + s.p[1] + s.v[0] + s.v[1] + s.xi[0] + s.xi[1] + s.v_c[0]
            + s.v_c[1] + s.l + s.v_max)  # fmt: skip


# msgspec reads State itself (a dataclass): its annotations are the wire's types.
_STATE_WIRE = msgspec.json.Decoder(State)


def _plain_number(value: object) -> object:
    """msgspec's hook for what it cannot write itself: NumPy scalars, as Python numbers."""
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    raise NotImplementedError(f"cannot encode {type(value).__name__}")


_STATE_JSON = msgspec.json.Encoder(enc_hook=_plain_number)


@dataclass(frozen=True, slots=True)
class RouteRequest:
    """A mission sent to the route service: either ``origin`` and ``destination`` node ids
    (routed by ``utm.routing.route`` with ``weight``) or an explicit ``tubes`` sequence.
    ``uav`` (optional) names the asking UAV, so that the manager can compare the route it
    flies with the one served.

    ``rest`` (optional, with ``origin`` and ``destination``) makes it a **re-route**: UAV
    ``uav`` in flight will reach node ``origin`` at the end of its current tube and then fly
    the tubes ``rest`` to ``destination``; the service answers the rest to fly from there,
    the same or another way (docs/protocol.md, "Re-routing in flight"). ``at`` (optional)
    is the scenario time, s, at which it expects to reach ``origin``."""

    origin: str | None = None
    destination: str | None = None
    tubes: tuple[str, ...] | None = None
    weight: str = "length"
    uav: str | None = None
    rest: tuple[str, ...] | None = None
    at: float | None = None

    def __post_init__(self) -> None:
        by_nodes = self.origin is not None and self.destination is not None
        if by_nodes == (self.tubes is not None) or (
            (self.origin is None) != (self.destination is None)
        ):
            raise FleetError(
                "a route request has either 'origin' and 'destination' or 'tubes', not both"
            )
        if self.tubes is not None and not self.tubes:
            raise FleetError("a route request's 'tubes' must not be empty")
        if self.rest is not None and (not by_nodes or not self.rest):
            raise FleetError("a re-route request's 'rest' must be a non-empty list of tube ids")

    def to_dict(self) -> dict[str, Any]:
        """The JSON object (docs/protocol.md, "Route service")."""
        who = {} if self.uav is None else {"uav": self.uav}
        if self.tubes is not None:
            return {"tubes": list(self.tubes), **who}
        rest: dict[str, Any] = {} if self.rest is None else {"rest": list(self.rest)}
        if self.at is not None:
            rest["at"] = self.at
        return {"origin": self.origin, "destination": self.destination, "weight": self.weight,
                **who, **rest}  # fmt: skip

    @classmethod
    def decode(cls, data: bytes | str) -> RouteRequest:
        """Parse a route request; FleetError if malformed."""
        obj = _load(data, "route request")
        f = _Fields(obj, "route request")
        if "tubes" in obj:
            return cls(tubes=_tube_ids(f, "tubes"), uav=f.text("uav", optional=True))
        return cls(
            origin=f.string("origin"),
            destination=f.string("destination"),
            weight=f.text("weight", optional=True) or "length",
            uav=f.text("uav", optional=True),
            rest=_tube_ids(f, "rest") if obj.get("rest") is not None else None,
            at=f.number("at", optional=True),
        )


def _tube_ids(f: _Fields, name: str) -> tuple[str, ...]:
    tubes = f.obj[name]
    if not isinstance(tubes, list) or not all(isinstance(t, str) for t in tubes):
        raise f._bad(name, "a list of tube ids")
    return tuple(tubes)


@dataclass(frozen=True, slots=True)
class TubeSpec:
    """The geometry of one leg, as the route service returns it (a ``utm.airspace.Tube``).

    Attributes
    ----------
    id, from_node, to_node : str
    start, end : (float, float)
        Centreline p_t1 -> p_t2, m.
    half_width : float
        r_t, m.
    max_speed : float or None
        Speed limit, m/s.
    """

    id: str
    from_node: str
    to_node: str
    start: Vec2
    end: Vec2
    half_width: float
    max_speed: float | None = None

    @classmethod
    def from_tube(cls, tube: Any) -> TubeSpec:
        """From a ``utm.airspace.Tube`` (any object with the same attributes)."""
        return cls(
            id=tube.id,
            from_node=tube.from_node,
            to_node=tube.to_node,
            start=(float(tube.start[0]), float(tube.start[1])),
            end=(float(tube.end[0]), float(tube.end[1])),
            half_width=float(tube.half_width),
            max_speed=None if tube.max_speed is None else float(tube.max_speed),
        )

    @property
    def length(self) -> float:
        """Centreline length, m."""
        return math.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of one tube."""
        return {
            "id": self.id,
            "from": self.from_node,
            "to": self.to_node,
            "start": list(self.start),
            "end": list(self.end),
            "half_width": self.half_width,
            "max_speed": self.max_speed,
        }

    @classmethod
    def from_dict(cls, obj: Any) -> TubeSpec:
        """Parse one tube object; FleetError if malformed."""
        if not isinstance(obj, dict):
            raise FleetError("malformed route reply: each tube must be a JSON object")
        f = _Fields(obj, "route reply tube")
        spec = cls(
            id=f.string("id"),
            from_node=f.string("from"),
            to_node=f.string("to"),
            start=f.vec2("start"),
            end=f.vec2("end"),
            half_width=f.real("half_width"),
            max_speed=f.number("max_speed", optional=True),
        )
        if spec.half_width <= 0 or spec.length <= 0:
            raise FleetError(f"malformed route reply: tube {spec.id!r} has no width or length")
        return spec


@dataclass(frozen=True, slots=True)
class RouteReply:
    """The route service's answer: the legs in order. To a re-route (``RouteRequest.rest``)
    the legs are the rest to fly from the asked node, with ``expected_s``, their expected
    time, and ``rest_expected_s``, that of the rest the UAV had (both s, None otherwise)."""

    tubes: tuple[TubeSpec, ...]
    expected_s: float | None = None
    rest_expected_s: float | None = None

    @property
    def length(self) -> float:
        """Total centreline length, m."""
        return sum(t.length for t in self.tubes)

    def to_dict(self) -> dict[str, Any]:
        """The JSON object (docs/protocol.md, "Route service")."""
        times = {
            k: v
            for k, v in (("expected_s", self.expected_s), ("rest_expected_s", self.rest_expected_s))
            if v is not None
        }
        return {"tubes": [t.to_dict() for t in self.tubes], "length_m": self.length, **times}

    @classmethod
    def decode(cls, data: bytes | str) -> RouteReply:
        """Parse a route reply; FleetError if malformed or empty."""
        obj = _load(data, "route reply")
        tubes = obj.get("tubes")
        if not isinstance(tubes, list) or not tubes:
            raise FleetError("malformed route reply: 'tubes' must be a non-empty list")
        f = _Fields(obj, "route reply")
        return cls(
            tubes=tuple(TubeSpec.from_dict(t) for t in tubes),
            expected_s=f.number("expected_s", optional=True),
            rest_expected_s=f.number("rest_expected_s", optional=True),
        )


MAX_LAST_STATES = 128
"""Most states in one :class:`LastReply` (the nearest first): well within MAX_PAYLOAD."""


@dataclass(frozen=True, slots=True)
class LastRequest:
    """A UAV's question to the manager: the last state of every UAV in the air (not landed,
    not finished) whose last published position lies within ``radius`` of ``centre``
    (None: anywhere); or, with ``uavs`` (at most :data:`MAX_LAST_STATES` names), of those
    UAVs by name, wherever they are (``centre`` and ``radius`` then unused)."""

    centre: Vec2
    radius: float | None
    uavs: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        if not all(math.isfinite(c) for c in self.centre):
            raise FleetError("a last-state request's centre must be finite")
        if self.radius is not None and not (math.isfinite(self.radius) and self.radius >= 0):
            raise FleetError(f"a last-state request's radius must be >= 0, got {self.radius}")
        if self.uavs is not None and (
            len(self.uavs) > MAX_LAST_STATES or not all(map(is_name, self.uavs))
        ):
            raise FleetError(
                f"a last-state request's 'uavs' must be at most {MAX_LAST_STATES} UAV ids"
            )

    def to_dict(self) -> dict[str, Any]:
        """The JSON object (docs/protocol.md, "Last states")."""
        by_name = {} if self.uavs is None else {"uavs": list(self.uavs)}
        return {"centre": list(self.centre), "radius": self.radius, **by_name}

    @classmethod
    def decode(cls, data: bytes | str) -> LastRequest:
        """Parse a last-state request; FleetError if malformed."""
        obj = _load(data, "last-state request")
        f = _Fields(obj, "last-state request")
        uavs = obj.get("uavs")
        if uavs is not None and not isinstance(uavs, list):
            raise f._bad("uavs", "a list of UAV ids")
        return cls(
            centre=f.vec2("centre"),
            radius=f.number("radius", optional=True),
            uavs=None if uavs is None else tuple(uavs),
        )


@dataclass(frozen=True, slots=True)
class LastReply:
    """The manager's answer to a :class:`LastRequest`: states as their senders published
    them (at most :data:`MAX_LAST_STATES`); to a question by name also ``landed``, the
    UAVs asked about that the manager knows are down (landed, completed or stopped)."""

    states: tuple[State, ...]
    landed: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """The JSON object ``{"states": [State, ...]}`` (and ``"landed": [id, ...]``)."""
        down = {"landed": list(self.landed)} if self.landed else {}
        return {"states": [s.to_dict() for s in self.states], **down}

    @classmethod
    def decode(cls, data: bytes | str) -> LastReply:
        """Parse a last-state reply; FleetError if malformed or too long."""
        obj = _load(data, "last-state reply")
        states, landed = obj.get("states"), obj.get("landed", [])
        if not isinstance(states, list) or len(states) > MAX_LAST_STATES:
            raise FleetError(
                f"malformed last-state reply: 'states' must be a list of at most "
                f"{MAX_LAST_STATES} states"
            )
        if (
            not isinstance(landed, list)
            or len(landed) > MAX_LAST_STATES
            or not all(map(is_name, landed))
        ):
            raise FleetError(
                f"malformed last-state reply: 'landed' must be a list of at most "
                f"{MAX_LAST_STATES} UAV ids"
            )
        return cls(tuple(State.decode_checked(json.dumps(s)) for s in states), tuple(landed))


@dataclass(frozen=True, slots=True)
class ErrorReply:
    """An error reply of the route service (Zenoh ``reply_err``).

    ``kind`` is the exception class name (``NoRouteError``, ``UnknownNameError``,
    ``FleetError`` for a malformed request); ``message`` is the text a user must see.
    """

    kind: str
    message: str

    def to_dict(self) -> dict[str, Any]:
        """The JSON object ``{"error": kind, "message": message}``."""
        return {"error": self.kind, "message": self.message}

    @classmethod
    def decode(cls, data: bytes | str) -> ErrorReply:
        """Parse an error reply; FleetError if malformed."""
        f = _Fields(_load(data, "error reply"), "error reply")
        return cls(kind=f.string("error"), message=f.string("message"))


@dataclass(frozen=True, slots=True)
class Event:
    """Something that happened to one UAV, published with congestion control BLOCK.

    Attributes
    ----------
    uav : str
    kind : str
        One of :data:`EVENT_KINDS`: ``ready`` (route held, waiting to depart), ``departed``
        (entered the airspace on leg 0), ``arrived`` (passed the finishing line of leg
        ``leg``), ``leg`` (now flying leg ``leg``), ``completed`` (arrived at the end of its last
        leg and left the airspace), ``stopped`` (stopped by a signal before completion: landed),
        ``failed`` (could not fly; ``info["message"]`` says why).
    t : float
        Scenario time, s.
    wall : float
        Unix time, s.
    leg : int
        Leg index the event refers to (-1 before departure).
    tube : str or None
        Tube of that leg.
    p : (float, float)
        Position at the event, m.
    info : dict
        Kind-specific extras: ``ready`` carries ``route`` (tube ids) and ``departure``;
        ``completed``/``stopped`` carry the agent's loop statistics (docs/agents.md).
    """

    uav: str
    kind: str
    t: float
    wall: float
    leg: int
    tube: str | None
    p: Vec2
    info: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.kind not in EVENT_KINDS:
            raise FleetError(f"unknown event kind {self.kind!r} (known: {', '.join(EVENT_KINDS)})")

    def to_dict(self) -> dict[str, Any]:
        """The JSON object (docs/protocol.md, "Events")."""
        return {
            "uav": self.uav,
            "kind": self.kind,
            "t": self.t,
            "wall": self.wall,
            "leg": self.leg,
            "tube": self.tube,
            "p": list(self.p),
            "info": self.info,
        }

    @classmethod
    def decode(cls, data: bytes | str) -> Event:
        """Parse an event; FleetError if malformed."""
        f = _Fields(_load(data, "event"), "event")
        return cls(
            uav=f.string("uav"),
            kind=f.string("kind"),
            t=f.real("t"),
            wall=f.real("wall"),
            leg=f.integer("leg"),
            tube=f.text("tube", optional=True),
            p=f.vec2("p"),
            info=f.mapping("info"),
        )


@dataclass(frozen=True, slots=True)
class FleetStatus:
    """The manager's live summary of a fleet, published on ``utm/<fleet>/status``.

    Attributes
    ----------
    t : float
        Scenario time, s.
    wall : float
        Unix time, s.
    n_uav : int
        UAVs the run expects.
    waiting, flying, completed, lost, stopped : int
        UAVs alive but not departed; in the air; done; whose agent vanished before completing;
        stopped by a signal before completing.
    conflicts : int
        Pairs currently closer than 2 r_s (filtered positions).
    conflicts_total : int
        Conflict onsets seen since the start of the run.
    nonconforming : int
        UAVs currently outside their tube's band (lateral offset beyond r_t - r_s).
    """

    t: float
    wall: float
    n_uav: int
    waiting: int
    flying: int
    completed: int
    lost: int
    stopped: int
    conflicts: int
    conflicts_total: int
    nonconforming: int

    def to_dict(self) -> dict[str, Any]:
        """The JSON object (docs/protocol.md, "FleetStatus")."""
        return asdict(self)

    @classmethod
    def decode(cls, data: bytes | str) -> FleetStatus:
        """Parse a status message; FleetError if malformed."""
        f = _Fields(_load(data, "status"), "status")
        counts = {name: f.integer(name) for name in _STATUS_COUNTS}
        return cls(t=f.real("t"), wall=f.real("wall"), **counts)


_STATUS_COUNTS = (
    "n_uav",
    "waiting",
    "flying",
    "completed",
    "lost",
    "stopped",
    "conflicts",
    "conflicts_total",
    "nonconforming",
)


# -- batches of states (hosts) ----------------------------------------------------------------

MAX_BATCH = 200
"""Most states in one :class:`StateBatch` (200 records are 51 KB: under MAX_PAYLOAD)."""

BATCH_CELLS = 64
"""A batch cell is BATCH_CELLS x BATCH_CELLS state cells (``cell_of``, the fleet's side;
2.8 km with 44 m cells, 704 m with the 11 m of r_d): a host puts one batch per batch cell it
has UAVs in, so a fleet sends few, large messages, and a receiver drops the states outside
the state cells it listens to on the array, before any work per state. Measured on a city of
300 UAVs in 2 hosts (benchmarks/bench_hosts.py, same load): 8 x 8 cells cost the hosts 38 %
of a core, 16 x 16 30 %, 64 x 64 12 %; the states the log missed fell from 14,299 to 105."""


def batch_key(fleet: str, cell: tuple[int, int], host: str) -> str:
    """``utm/<fleet>/batch/<cx>/<cy>/<host>``: where host ``host`` (a process flying several
    UAVs) publishes the states of its UAVs in ``cell``, one :class:`StateBatch` a period. The
    host's name ends the key, so the access-control rules bind it to the host's certificate,
    which may put only batches under its own name (docs/protocol.md, "Batches")."""
    return f"{batch_cell_key(fleet, cell)}/{check_name(host, 'host name')}"


def batch_cell_key(fleet: str, cell: tuple[int, int]) -> str:
    """``utm/<fleet>/batch/<cx>/<cy>``: the batches of one cell are ``batch_cell_key(...)/*``."""
    return f"{fleet_prefix(fleet)}/batch/{int(cell[0])}/{int(cell[1])}"


def batch_wildcard(fleet: str) -> str:
    """``utm/<fleet>/batch/**``: every batch of the fleet (the manager, observers)."""
    return f"{fleet_prefix(fleet)}/batch/**"


BATCH_ENCODING = "application/octet-stream"
"""Zenoh encoding of a batch: binary records, not JSON (docs/protocol.md, "Batches")."""

BATCH_MAGIC = b"UTMB\x01"
"""First bytes of a batch: format name and version 1."""

RECORD = np.dtype(
    [
        ("uav", f"S{MAX_NAME}"),
        ("seq", "<i8"),
        ("t", "<f8"),
        ("wall", "<f8"),
        ("p", "<f8", (2,)),
        ("v", "<f8", (2,)),
        ("xi", "<f8", (2,)),
        ("v_c", "<f8", (2,)),
        ("l", "<f8"),
        ("v_max", "<f8"),
        ("leg", "<i8"),
        ("tube", f"S{MAX_NAME}"),
        ("area", "S16"),
    ]
)
"""One state in a batch: a packed little-endian record, the fields of :class:`State` in its
order (names ASCII, NUL-padded; 256 bytes). Decoding a batch is one ``numpy.frombuffer``:
about 0.4 us a state against 10 us for its JSON (benchmarks/bench_wire.py)."""

_REAL_FIELDS = ("t", "wall", "p", "v", "xi", "v_c", "l", "v_max")
_GOOD_NAMES: set[bytes] = set()
"""Names of records already found valid key chunks (checked once each)."""


@dataclass(frozen=True)
class StateRecords:
    """A host's batch as records (:data:`RECORD`), for receivers that check and keep states
    as arrays; :class:`StateBatch` is the same message as :class:`State` objects.

    Attributes
    ----------
    host : str
    rec : (K,) RECORD array
    """

    host: str
    rec: np.ndarray

    @property
    def uavs(self) -> list[str]:
        """Each record's UAV id."""
        return [u.decode("ascii") for u in self.rec["uav"].tolist()]

    @classmethod
    def of_states(cls, host: str, states: tuple[State, ...] | list[State]) -> StateRecords:
        """The records of ``states``."""
        rec = np.zeros(len(states), RECORD)
        if states:
            rec["uav"] = [s.uav.encode() for s in states]
            rec["seq"] = [s.seq for s in states]
            rec["t"] = [s.t for s in states]
            rec["wall"] = [s.wall for s in states]
            for name in ("p", "v", "xi", "v_c"):
                rec[name] = [getattr(s, name) for s in states]
            rec["l"] = [s.l for s in states]
            rec["v_max"] = [s.v_max for s in states]
            rec["leg"] = [s.leg for s in states]
            rec["tube"] = [s.tube.encode() for s in states]
            rec["area"] = [s.area.encode() for s in states]
        return cls(host, rec)

    def encode(self) -> bytes:
        """The batch message: :data:`BATCH_MAGIC`, the host name's length (one byte) and
        name, then the records."""
        if len(self.rec) > MAX_BATCH:
            raise FleetError(f"cannot encode a batch of {len(self.rec)} states (> {MAX_BATCH})")
        name = check_name(self.host, "host name").encode("ascii")
        reals = [self.rec[f] for f in _REAL_FIELDS]
        if not all(bool(np.all(np.isfinite(x))) for x in reals):
            raise FleetError("cannot encode a batch: a number is not finite")
        body = self.rec.astype(RECORD, copy=False).tobytes()
        return BATCH_MAGIC + bytes([len(name)]) + name + body

    @classmethod
    def decode(cls, data: bytes) -> StateRecords:
        """Parse a batch; FleetError if it or any of its records is malformed (the whole
        batch is dropped: a well-behaved host never sends a bad state). Ranges and names are
        checked here; plausibility is the receiver's (``utm.fleet.wire.plausibility``)."""
        if len(data) > MAX_PAYLOAD:
            raise FleetError(f"malformed batch: larger than {MAX_PAYLOAD} bytes")
        head = len(BATCH_MAGIC)
        if data[:head] != BATCH_MAGIC or len(data) <= head:
            raise FleetError("malformed batch: not a utm batch (version 1)")
        n = data[head]
        body = head + 1 + n
        size = len(data) - body
        if size < 0 or size % RECORD.itemsize or size // RECORD.itemsize > MAX_BATCH:
            raise FleetError("malformed batch: its length is not a whole number of records")
        try:
            host = data[head + 1 : body].decode("ascii")
        except UnicodeDecodeError:
            raise FleetError("malformed batch: the host name is not ASCII") from None
        if not is_name(host):
            raise FleetError("malformed batch: invalid host name")
        rec = np.frombuffer(data, RECORD, offset=body)
        for f in _REAL_FIELDS:
            if not np.all(np.isfinite(rec[f])):
                raise FleetError("malformed batch: a number is not finite")
        for f in ("seq", "leg"):
            if np.any(np.abs(rec[f]) >= MAX_INT):
                raise FleetError(f"malformed batch: {f} out of range")
        for f in ("uav", "tube"):
            fresh = set(rec[f].tolist()) - _GOOD_NAMES
            for x in fresh:
                try:
                    good = is_name(x.decode("ascii"))
                except UnicodeDecodeError:
                    good = False
                if not good:
                    raise FleetError(f"malformed batch: an invalid {f} {x[:64]!r}")
            if len(_GOOD_NAMES) < 1_000_000:  # bounded
                _GOOD_NAMES.update(fresh)
        if len(rec) and np.frombuffer(rec["area"].tobytes(), np.uint8).max() >= 128:
            raise FleetError("malformed batch: an area is not ASCII")  # (plausibility: which)
        return cls(host, rec)

    def states(self, rows: ArrayLike | None = None) -> list[State]:
        """The records (or ``rows`` of them) as :class:`State` objects (column by column:
        a record at a time is six times slower)."""
        rec = self.rec if rows is None else self.rec[np.asarray(rows, dtype=np.intp)]
        uav, tube, area = ([x.decode() for x in rec[f].tolist()] for f in ("uav", "tube", "area"))
        seq, t, wall, gain, v_max, leg = (
            rec[f].tolist() for f in ("seq", "t", "wall", "l", "v_max", "leg")
        )
        p, v, xi, v_c = (list(map(tuple, rec[f].tolist())) for f in ("p", "v", "xi", "v_c"))
        return _make_states(uav, seq, t, wall, p, v, xi, v_c, gain, v_max, leg, tube, area)


def _state_maker() -> Any:
    """A function of :class:`State`'s columns (its fields in order, one list each) to the
    State of each row, equal to ``State(...)`` of it, in half the time: it sets the slots
    through their descriptors, where the frozen dataclass's ``__init__`` goes through
    ``object.__setattr__`` once per field (a host turns about 20,000 records a second into
    States). The objects stay frozen: ``State.__setattr__`` still refuses."""
    setters = tuple(getattr(State, name).__set__ for name in State.__slots__)
    assert tuple(State.__slots__) == tuple(f.name for f in fields(State))
    s_uav, s_seq, s_t, s_wall, s_p, s_v, s_xi, s_vc, s_l, s_vmax, s_leg, s_tube, s_area = setters
    new = object.__new__

    def make(*columns: list[Any]) -> list[State]:
        made = []
        for uav, seq, t, wall, p, v, xi, v_c, gain, v_max, leg, tube, area in zip(
            *columns, strict=True
        ):
            state = new(State)
            s_uav(state, uav)
            s_seq(state, seq)
            s_t(state, t)
            s_wall(state, wall)
            s_p(state, p)
            s_v(state, v)
            s_xi(state, xi)
            s_vc(state, v_c)
            s_l(state, gain)
            s_vmax(state, v_max)
            s_leg(state, leg)
            s_tube(state, tube)
            s_area(state, area)
            made.append(state)
        return made

    return make


_make_states = _state_maker()


@dataclass(frozen=True)
class StateBatch:
    """The states of several UAVs of one host in one batch cell, in one message.

    Each state is a :class:`State` as a UAV publishes it alone, and is read as one: a
    receiver checks each (plausibility, rate per UAV) and keeps it per sender. ``host`` must
    be the last chunk of the key, and every state's ``uav`` one of that host's UAVs
    (``fleet.json``'s ``hosts``; :func:`check_batch_sender`). On the wire it is binary
    (:class:`StateRecords`); :meth:`to_dict` is its JSON form for people and tools.
    """

    host: str
    states: tuple[State, ...]

    @property
    def uavs(self) -> list[str]:
        return [s.uav for s in self.states]

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of the batch (docs/protocol.md, "Batches")."""
        return {"host": self.host, "states": [s.to_dict() for s in self.states]}

    def encode(self) -> bytes:
        """The binary message (:meth:`StateRecords.encode`)."""
        return StateRecords.of_states(self.host, self.states).encode()

    @classmethod
    def decode(cls, data: bytes) -> StateBatch:
        """Parse a batch (:meth:`StateRecords.decode`)."""
        records = StateRecords.decode(data)
        return StateBatch(records.host, tuple(records.states()))


class _Batch(Protocol):
    @property
    def host(self) -> str: ...
    @property
    def uavs(self) -> list[str]: ...


def check_batch_sender(batch: _Batch, key: str, members: Mapping[str, Any] | None) -> None:
    """FleetError unless ``batch.host`` is the host of its key and, when the fleet's hosts are
    known (``members``: host name -> its UAV ids), every state is of one of its UAVs."""
    owner = uav_of_key(key)
    if batch.host != owner:
        raise FleetError(f"batch on {key!r} claims to be from {batch.host[:64]!r}, not {owner!r}")
    if members is None:
        return
    group = members.get(owner)
    if group is None:
        raise FleetError(f"batch on {key!r}: {owner!r} is not a host of this fleet")
    for uav in batch.uavs:
        if uav not in group:
            raise FleetError(f"batch of host {owner!r} holds a state of {uav[:64]!r}")
