"""The traffic manager: its service (router, route service, monitor, log), what it watches,
and its durable log. ``python -m utm.fleet.manager`` is ``utm serve``."""
