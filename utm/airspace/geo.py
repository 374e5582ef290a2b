"""Geographic (WGS84 latitude/longitude) to local east-north metres, about an origin.

The conversion is the local tangent-plane (equirectangular) approximation with the WGS84
radii of curvature at the origin's latitude:

    x = N(lat0) cos(lat0) (lon - lon0),    y = M(lat0) (lat - lat0)        (angles in radians)

with M the meridional and N the prime-vertical radius. It is exact at the origin; the
leading error is in x, relative size about |tan(lat0) (lat - lat0)|: at 45 deg latitude,
0.16 m per km of east offset for a point 1 km north or south of the origin, 16 m per km at
100 km. Keep an airspace within a few kilometres of its origin (city scale) and the frame
is good to well under a metre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

_A = 6_378_137.0  # WGS84 semi-major axis, m
_F = 1.0 / 298.257223563  # WGS84 flattening
_E2 = _F * (2.0 - _F)  # first eccentricity squared


@dataclass(frozen=True, slots=True)
class GeoOrigin:
    """The point of latitude ``lat`` and longitude ``lon`` (degrees) where x = y = 0."""

    lat: float
    lon: float

    def _radii(self) -> tuple[float, float]:
        s = math.sin(math.radians(self.lat))
        w = math.sqrt(1.0 - _E2 * s * s)
        meridional = _A * (1.0 - _E2) / w**3
        prime_vertical = _A / w
        return meridional, prime_vertical

    def to_local(self, lat: float, lon: float) -> tuple[float, float]:
        """(x east, y north) in metres of the point at ``lat``, ``lon`` (degrees)."""
        m, n = self._radii()
        dlon = (lon - self.lon + 180.0) % 360.0 - 180.0  # across the antimeridian too
        x = n * math.cos(math.radians(self.lat)) * math.radians(dlon)
        y = m * math.radians(lat - self.lat)
        return x, y

    def to_geo(self, x: float, y: float) -> tuple[float, float]:
        """(lat, lon) in degrees of the local point (x, y) in metres; inverse of to_local."""
        m, n = self._radii()
        lat = self.lat + math.degrees(y / m)
        lon = self.lon + math.degrees(x / (n * math.cos(math.radians(self.lat))))
        return lat, (lon + 180.0) % 360.0 - 180.0
