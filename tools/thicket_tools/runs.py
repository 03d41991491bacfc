"""A run directory and a study (a sweep's summary.csv), as the files the engine writes (docs/outputs.md)."""
import csv
import json
import os
import tomllib

import h5py
import numpy as np


def summary(run_dir):
    """summary.json of a run (or of an analysis) as a dict."""
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def resolved_scene(run_dir):
    """scene.resolved.toml of a run as a dict of sections."""
    with open(os.path.join(run_dir, "scene.resolved.toml"), "rb") as f:
        return tomllib.load(f)


def observables(run_dir, names, file="rheo.h5"):
    """{name: values} and the records' times, read as a SWMR reader (so also while the run writes): the
    names a file lacks are left out."""
    out = {}
    with h5py.File(os.path.join(run_dir, file), "r", libver="latest", swmr=True) as f:
        o = f["observables"]
        time = np.asarray(o[names[0]]["time"][()]) if names and names[0] in o else np.array([])
        for n in names:
            if n in o:
                out[n] = np.asarray(o[n]["value"][()])
    return out, time


def study_rows(sweep_dir):
    """The rows of a study's summary.csv (a sweep or a merged study) as dicts of strings."""
    with open(os.path.join(sweep_dir, "summary.csv")) as f:
        return list(csv.DictReader(f))
