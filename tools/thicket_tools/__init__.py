"""The Python side of thicket: run the binary, load a run or a study, read its HDF5 files. Used by the
tools (tools/*.py), the bench scripts (bench/thicket_tools links here) and the Python tests."""
from .binary import call, default_binary, require
from .runs import observables, resolved_scene, study_rows, summary

__all__ = ["call", "default_binary", "require", "observables", "resolved_scene", "study_rows", "summary"]
