"""``python -m utm.fleet.manager``: ``utm serve`` alone, the way ``utm run`` starts managers."""

import sys

from utm.fleet.manager.service import main

sys.exit(main())
