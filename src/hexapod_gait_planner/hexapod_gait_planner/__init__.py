"""High-level gait planning: tripod/ripple/wave schedules, Bezier swing, linear stance."""
