"""Parameters of the control law, validated once, and the scale-aware default gains."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from utm.control.smooth import EPS_S_MAX
from utm.errors import ParameterError

STAND_OFF_FRACTION = 0.03
"""Stand-off gap of the barriers as a fraction of the avoidance band r_a - r_s (for_scale)."""

HOLD_FRACTION = 0.3
"""Stand-off gap of the UAV barrier as a fraction of the remedy's hold gap 2 h v_max / gamma
(for_scale with a control period): large enough that a fast UAV held behind a slower one is
steered round it (issue 9's overtaking loop, benchmarks/overtaking.py)."""

DEFAULT_MARGIN_SHARE = 0.5
"""Default share gamma of the remaining margin the discrete-time remedy lets a UAV use per step."""

HELPER_HALF_WIDTH = 1.0e4
"""Default half-width r_sr = r_rt of the helper tubes (m), as the paper's simulation uses."""


def least_detection_radius(r_s: float, r_a: float, r_v: float) -> float:
    """The least detection radius r_d that hides no neighbour the law needs, m:
    ``r_s + r_a + 2 r_v`` (docs/specification.md §1). Two UAVs whose filtered positions are
    within r_a + r_s are physically within it, each position within ``r_v = v_max / l`` of its
    filtered position. The scenario loader (its default r_d) and ``utm calc-speed``'s sweep
    file refuse a smaller one."""
    return r_s + r_a + 2.0 * r_v


@dataclass(frozen=True, slots=True)
class ControlParams:
    """Parameters of the distributed law (specification §1); SI units.

    Attributes
    ----------
    r_s, r_a : float
        Safety and avoidance radius (m), 0 < r_s < r_a.
    k1 : float
        Gain of line approaching (1/s).
    k2, k3 : float
        Gains of UAV avoidance and tube keeping (m^3/s).
    eps_m, eps_t, eps_s : float
        Small positive constants of the barriers (eq. ``Vmij``, V_t, eq. ``sat``); eps_t is a
        length (m); 0 < eps_s <= 3.414 (the paper's range after eq. ``sat``).
    r_b : float
        Buffer length of the helper tubes (m), paper: r_b = r_a.
    r_sr, r_rt : float
        Half-widths of the LS2R and LR2T helper tubes (m), > r_a.
    eps_0 : float
        Arrival tolerance of Assumption 4, eq. ``arrivialairway`` (m).
    margin_share : float
        Discrete-time safety remedy: the share gamma in (0, 1) of the remaining margin a UAV
        may use up in one control period (docs/control-law.md). Not in the paper.
    """

    r_s: float
    r_a: float
    k1: float
    k2: float
    k3: float
    eps_m: float
    eps_t: float
    eps_s: float
    r_b: float
    r_sr: float
    r_rt: float
    eps_0: float
    margin_share: float = DEFAULT_MARGIN_SHARE

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ParameterError(f"{f.name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ParameterError(f"{f.name} must be finite, got {value!r}")
            object.__setattr__(self, f.name, float(value))
        for name in ("r_s", "k1", "k2", "k3", "eps_m", "eps_t", "eps_s", "r_b", "eps_0"):
            if getattr(self, name) <= 0.0:
                raise ParameterError(f"{name} must be > 0, got {getattr(self, name)!r}")
        if self.r_a <= self.r_s:
            raise ParameterError(
                f"r_a must be > r_s (avoidance radius beyond the safety radius), "
                f"got r_a={self.r_a!r}, r_s={self.r_s!r}"
            )
        if self.eps_s > EPS_S_MAX:
            raise ParameterError(
                f"eps_s must be in (0, {EPS_S_MAX:.6f}] (paper, after eq. sat), got {self.eps_s!r}"
            )
        for name in ("r_sr", "r_rt"):
            if getattr(self, name) <= self.r_a:
                raise ParameterError(
                    f"{name} must be > r_a={self.r_a!r} (a helper tube wider than the "
                    f"avoidance band), got {getattr(self, name)!r}"
                )
        if not 0.0 < self.margin_share < 1.0:
            raise ParameterError(f"margin_share must be in (0, 1), got {self.margin_share!r}")

    @classmethod
    def for_scale(
        cls,
        r_s: float,
        r_a: float,
        v_max: float,
        *,
        eps: float = 1.0e-6,
        r_b: float | None = None,
        r_sr: float = HELPER_HALF_WIDTH,
        r_rt: float = HELPER_HALF_WIDTH,
        eps_0: float | None = None,
        margin_share: float = DEFAULT_MARGIN_SHARE,
        stand_off_fraction: float = STAND_OFF_FRACTION,
        period: float | None = None,
        hold_fraction: float = HOLD_FRACTION,
    ) -> ControlParams:
        """Default gains derived from the airspace and vehicle scale (docs/control-law.md).

        Near contact the repulsion's speed is about ``k2 / g^2`` at gap ``g = d - 2 r_s``, so it
        balances the fastest UAV at the stand-off gap ``g* = sqrt(k2 / v_max)``. Holding
        ``g* = stand_off_fraction (r_a - r_s)`` makes the law look the same at every scale:
        ``k3 = v_max (stand_off_fraction (r_a - r_s))^2``, and k2 the same without a period.

        With a control period h the discrete-time remedy holds a UAV that follows another at
        speed v at the gap ``2 h v / gamma`` (gamma = margin_share), scaling its command down
        without turning it. There a repulsion of ``k2 / g^2`` far below v_max hardly turns
        the command, and a fast UAV queues behind a slow one for good. So the UAV barrier's
        stand-off is also kept at ``hold_fraction`` of the hold gap at v_max:
        ``k2 = v_max max(stand_off_fraction (r_a - r_s), hold_fraction 2 h v_max / gamma)^2``.
        Only a gain changes, so the law's and the remedy's guarantees are untouched.

        ``k1 = v_max / (r_a - r_s)`` lets a UAV slow down only within one avoidance band of its
        finishing line, so it still crosses into the next area (buffer r_b = r_a) at full
        speed. ``eps_0 = r_s / 10`` by default, ``r_b = r_a``.

        Parameters
        ----------
        r_s, r_a : float
            Safety and avoidance radius (m).
        v_max : float
            The fleet's largest maximum speed v_m,i (m/s).
        period : float, optional
            Control period h (s) the remedied law runs at. None: the law as printed, in
            continuous time (no hold gap).
        hold_fraction : float
            In (0, 1]: the UAV barrier's stand-off gap over the remedy's hold gap at v_max.
        """
        if not (isinstance(v_max, int | float) and math.isfinite(v_max) and v_max > 0):
            raise ParameterError(f"v_max must be a finite number > 0, got {v_max!r}")
        if not 0.0 < stand_off_fraction < 1.0:
            raise ParameterError(
                f"stand_off_fraction must be in (0, 1), got {stand_off_fraction!r}"
            )
        if not 0.0 < hold_fraction <= 1.0:
            raise ParameterError(f"hold_fraction must be in (0, 1], got {hold_fraction!r}")
        if period is not None and not (
            isinstance(period, int | float) and math.isfinite(period) and period > 0
        ):
            raise ParameterError(f"period must be a finite number > 0 s, got {period!r}")
        band = r_a - r_s
        if not band > 0:
            raise ParameterError(f"r_a must be > r_s, got r_a={r_a!r}, r_s={r_s!r}")
        stand_off = stand_off_fraction * band
        k3 = v_max * stand_off**2
        if period is not None:
            if not (isinstance(margin_share, int | float) and 0.0 < margin_share < 1.0):
                raise ParameterError(f"margin_share must be in (0, 1), got {margin_share!r}")
            hold_gap = 2.0 * period * v_max / margin_share
            stand_off = max(stand_off, hold_fraction * hold_gap)
        return cls(
            r_s=r_s,
            r_a=r_a,
            k1=v_max / band,
            k2=v_max * stand_off**2,
            k3=k3,
            eps_m=eps,
            eps_t=eps,
            eps_s=eps,
            r_b=r_a if r_b is None else r_b,
            r_sr=r_sr,
            r_rt=r_rt,
            eps_0=0.1 * r_s if eps_0 is None else eps_0,
            margin_share=margin_share,
        )
