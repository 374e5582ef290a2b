"""A UAV's side of the fleet, for agents (one UAV) and hosts (M UAVs) alike: what it knows of
its neighbours, the pilot around the law, and re-routing in flight."""
