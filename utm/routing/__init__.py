"""Routes over an airspace's tubes: shortest paths (``shortest``) and capacity-aware routes
that see the occupancy booked by the missions already routed (``capacity``)."""

from utm.routing.capacity import (
    Bookings,
    CapacityModel,
    Mission,
    PlannedRoute,
    capacity_route,
    plan_missions,
    tube_capacity,
)
from utm.routing.shortest import (
    TubeWeight,
    Weight,
    min_flight_time,
    route,
    route_length,
    route_summary,
)

__all__ = [
    "Bookings",
    "CapacityModel",
    "Mission",
    "PlannedRoute",
    "TubeWeight",
    "Weight",
    "capacity_route",
    "min_flight_time",
    "plan_missions",
    "route",
    "route_length",
    "route_summary",
    "tube_capacity",
]
