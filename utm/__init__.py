"""utm: a UAV traffic manager built on virtual tubes.

The package reads as a pipeline: ``airspace`` (YAML networks of tubes) -> ``routing``
(tube sequences) -> ``control`` (the paper's law, vectorised) -> ``sim`` (fast-time fleet)
or ``fleet`` (one OS process per UAV over Zenoh) -> ``report`` (metrics and figures).
"""

__version__ = "0.1.0"
