"""Generated airspaces and demand: Manhattan grids, irregular cities, vertiport missions."""

from utm.generate.city import city_airspace
from utm.generate.grid import grid_airspace
from utm.generate.streets import StreetReport, streets_to_airspace

__all__ = ["StreetReport", "city_airspace", "grid_airspace", "streets_to_airspace"]
