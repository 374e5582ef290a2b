"""Reports of a run: metrics accumulated over time, trajectory files and the paper's figures."""
