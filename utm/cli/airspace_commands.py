"""Commands of this group register on ``utm.cli.app.app``."""

from utm.cli.app import app  # noqa: F401
