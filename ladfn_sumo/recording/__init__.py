"""Recordings of a run's sensor data in the formats the field's tools replay."""

from ladfn_sumo.recording.writer import (
    Recording,
    check_record,
    check_record_root,
    estimate_size,
    expected_seconds,
    load_recording,
)

__all__ = ["Recording", "check_record", "check_record_root", "estimate_size", "expected_seconds", "load_recording"]
