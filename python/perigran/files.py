"""perigran's files as labelled arrays: pandas DataFrames for tables, xarray for fields and an
ensemble's runs, the scene and the units as attributes. Read through perigran's own readers (the
ones `perigran info` and `analyze` use), not by dataset names."""
import os

import numpy as np
import pandas as pd
import xarray as xr

from . import _core

# Units of the model (docs/outputs.md): lengths in d, times in (m/k)^1/2.
UNITS = {"t": "(m/k)^1/2", "J": "d (k/m)^1/2", "J_over_Jtilde": "1", "kinetic_energy": "k d^2",
         "max_overlap": "d", "contacts": "1", "step": "1", "z": "d", "u": "d (k/m)^1/2"}


def _find(path):
    path = os.fspath(path)
    if os.path.isdir(path):
        for name in ("run.h5", "ensemble.h5", "sweep.h5"):
            if os.path.exists(os.path.join(path, name)):
                return os.path.join(path, name)
        raise FileNotFoundError(f"{path}: a folder holding no run.h5, ensemble.h5 or sweep.h5")
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such file or folder")
    return path


def open(path):  # noqa: A001
    file = _find(path)
    name = os.path.basename(file)
    if name == "ensemble.h5":
        return Ensemble(file, _core.read_ensemble(file))
    if name == "sweep.h5":
        return Sweep(file, _core.read_sweep(file))
    return Run(file)


class Run:
    """One run's run.h5. timeseries: a DataFrame indexed by step (t, J, J_over_Jtilde, ...);
    fields: an xarray Dataset of count and mean u over (t, z); events: the log; crossings: the
    section crossings; scene: every resolved key; attrs on each give the units."""

    def __init__(self, file):
        self.path = file
        data = _core.read_run(file)
        self.scene = dict(data["scene"])
        series = data["timeseries"]
        self.timeseries = pd.DataFrame({k: v for k, v in series.items() if k != "step"},
                                       index=pd.Index(series["step"], name="step"))
        self.timeseries.attrs["units"] = {k: UNITS[k] for k in self.timeseries.columns}
        self.timeseries.attrs["scene"] = self.scene
        self.events = pd.DataFrame(data["log"], columns=["t", "step", "kind", "message"])
        self.crossings = pd.DataFrame(data["crossings"])
        self._fields = None

    def _number(self, key):
        return float(self.scene[key])

    @property
    def period(self):
        return self._number("period")

    @property
    def J_tilde(self):
        return self._number("J_tilde")

    @property
    def fields(self):
        if self._fields is None:
            f = _core.read_fields(self.path)
            edges = np.asarray(f["z_edges"])
            z = 0.5 * (edges[1:] + edges[:-1])
            self._fields = xr.Dataset(
                {"count": (("t", "z"), f["count"], {"units": "spheres a bin"}),
                 "mean_u": (("t", "z"), f["mean_u"],
                            {"units": UNITS["u"], "long_name": "mean u = -v_z, along the wave"})},
                coords={"t": ("t", f["t"], {"units": UNITS["t"]}),
                        "z": ("z", z, {"units": UNITS["z"]})},
                attrs={"z_edges": edges, "source": self.path})
        return self._fields

    def frames(self):
        """The run's saved frames, in time order, as (time, particles.vtp, wall.vtp or None):
        the series `perigran render` reads (render/frame_reader.h). [] when it saved none."""
        folder = os.path.dirname(self.path)
        if not os.path.exists(os.path.join(folder, "particles.pvd")):
            return []
        return _core.list_frames(folder)

    def frame(self, k):
        """The k-th saved frame, read by perigran render's reader: a dict with time, step,
        J_over_Jtilde, and for "transported" and "wall" the centres (n × 3), radii, ids and
        velocities of the spheres."""
        time, particles, wall = self.frames()[k]
        return _core.read_frame(particles, wall)

    def __repr__(self):
        return f"perigran.Run({self.path!r}, {len(self.timeseries)} rows)"


def _ensemble_arrays(data):
    runs = pd.DataFrame([{k: v for k, v in r.items() if k not in ("gentle", "steep")}
                         for r in data["runs"]])
    J = xr.DataArray(np.asarray(data["J_runs"]), dims=("seed", "t"),
                     coords={"seed": runs["seed"].to_numpy() if len(runs) else [],
                             "t": np.asarray(data["t"])},
                     name="J_over_Jtilde", attrs={"units": "1"})
    return runs, J


class Ensemble:
    """An ensemble.h5: runs (a DataFrame, one row per seed: tau, status, J_st, ...), J (xarray,
    J/J̃ of each run against t), moments (DataFrame: J_mean, chi_J against t), and the summary
    numbers as attributes (tau_mean, chi_tau, chi_J_max, J_st_mean, ...)."""

    def __init__(self, file, data):
        self.path = file
        self.parameters = data["parameters"]
        self.runs, self.J = _ensemble_arrays(data)
        self.moments = pd.DataFrame({"J_mean": data["J_mean"], "chi_J": data["chi_J"]},
                                    index=pd.Index(data["t"], name="t"))
        for key in ("tau_mean", "chi_tau", "transitions", "chi_J_max", "t_chi_J_max",
                    "J_st_mean", "J_st_sem", "excluded", "notes"):
            setattr(self, key, data[key])

    def __repr__(self):
        return f"perigran.Ensemble({self.path!r}, {len(self.runs)} runs)"


class Sweep:
    """A sweep.h5: points (a DataFrame, one row per point: the grid values, tau_mean, J_st_mean,
    ...) and point(i), the i-th point as an Ensemble."""

    def __init__(self, file, data):
        self.path = file
        self.grid_keys = data["grid_keys"]
        self._points = data["points"]
        rows = []
        for values, p in zip(data["values"], data["points"]):
            row = {key: float(v) for key, v in zip(self.grid_keys, values)}
            row.update({k: p[k] for k in ("tau_mean", "chi_tau", "transitions", "chi_J_max",
                                          "J_st_mean", "J_st_sem")})
            row["runs"] = len(p["runs"])
            rows.append(row)
        self.points = pd.DataFrame(rows)

    def point(self, i):
        return Ensemble(f"{self.path}#{i}", self._points[i])

    def __repr__(self):
        return f"perigran.Sweep({self.path!r}, {len(self.points)} points)"
