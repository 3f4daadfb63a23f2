"""What a user runs: the per-HX sizing studies, the single-exchanger transient study, a
mission run, the mission-integrated optimization and its drivers."""
