"""Airspace networks of one-way virtual tubes: the model, the YAML loader and its dump.

Example::

    from utm.airspace import load_airspace
    a = load_airspace("airspaces/three_tubes.yaml")  # AirspaceError lists every problem
    a.tube("AB").length, a.graph.number_of_edges()
"""

from utm.airspace.dump import dump_airspace, write_airspace
from utm.airspace.geo import GeoOrigin
from utm.airspace.loader import load_airspace, parse_airspace
from utm.airspace.model import Airspace, Node, Tube

__all__ = [
    "Airspace",
    "GeoOrigin",
    "Node",
    "Tube",
    "dump_airspace",
    "load_airspace",
    "parse_airspace",
    "write_airspace",
]
