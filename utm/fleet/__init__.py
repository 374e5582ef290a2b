"""The fleet over Eclipse Zenoh, by role (docs/fleet.md):

- :mod:`utm.fleet.wire`: what every process agrees on: the wire protocol, session
  configuration, credentials, and the checks a receiver makes before it believes a message;
- :mod:`utm.fleet.uav`: the UAV's side: its neighbour table, the pilot of M UAVs, re-routing;
- :mod:`utm.fleet.manager`: the traffic manager (``python -m utm.fleet.manager``): its
  service, monitor and log;
- :mod:`utm.fleet.run`: ``utm run``: child processes, the routers, and the report from the log.
"""
