"""``utm run``: a fleet's child processes, its routers, and its report from the log."""
