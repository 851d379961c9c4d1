"""Per-leg low-level control: contact detection, impedance filter, IK (paper Sect. 3)."""
