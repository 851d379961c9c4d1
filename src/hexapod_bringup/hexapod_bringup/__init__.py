"""Experiment orchestration, recording, replay and reports for the hexapod graph."""
