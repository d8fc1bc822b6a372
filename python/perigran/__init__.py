"""perigran from Python: scenes, runs, their files and the analysis.

    import perigran
    scene = perigran.Scene.load("examples/scenes/paper.toml", set={"control.w": 2.5})
    perigran.run(scene, "out", steps=20000, every=100, callback=lambda step, state: True)
    run = perigran.open("out")          # run.h5: .timeseries (pandas), .fields (xarray), .events
    perigran.analysis.transition_time(run.timeseries.t, run.timeseries.J_over_Jtilde, run.period)

The engine is perigran's own (the C++ library behind `perigran run`), so a run made here writes
the files `perigran run` writes, byte for byte, and the analysis is the code `perigran analyze`
runs. docs/python.md has the whole API.
"""
import math
import os

from . import _core
from . import analysis  # noqa: F401  (perigran.analysis)

__version__ = _core.__version__
SceneError = _core.SceneError
RunRefused = _core.RunRefused
OutputError = _core.OutputError


def _toml_value(value):
    """A Python value as the TOML text a `--set key=value` takes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            raise SceneError(f"{value!r}: a scene value must be finite")
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    raise SceneError(f"{value!r}: expected a number, a bool or a string")


def _overrides(values):
    if values is None:
        return []
    if not isinstance(values, dict):
        raise SceneError(f"set = {values!r}: expected a dict of 'section.key': value")
    return [f"{key}={_toml_value(value)}" for key, value in values.items()]


def _parse_printed(text):
    """A resolved value as /scene prints it, back to a Python value."""
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


class Scene:
    """A validated scene: the TOML file, the --set values, every default resolved.

    Scene.load(path, set={...}) and Scene.from_toml(text, set={...}) validate as `perigran run`
    does and raise perigran.SceneError with the command's message (the key, its value, what was
    expected, and the nearest known key for a misspelt one)."""

    def __init__(self, core):
        self._core = core
        self._values = dict(core.resolved())

    @classmethod
    def load(cls, path, set=None):  # noqa: A002  (the CLI's word)
        return cls(_core.Scene.load(os.fspath(path), _overrides(set)))

    @classmethod
    def from_toml(cls, text, set=None):  # noqa: A002
        return cls(_core.Scene.from_toml(text, _overrides(set)))

    def to_toml(self):
        return self._core.to_toml()

    def keys(self):
        return list(self._values)

    def __getitem__(self, key):
        if key not in self._values:
            near = _core.nearest_name(key, list(self._values))
            raise SceneError(f"unknown scene key \"{key}\"" +
                             (f" (did you mean \"{near}\"?)" if near else ""))
        return _parse_printed(self._values[key])

    def __contains__(self, key):
        return key in self._values

    @property
    def N(self):
        return self._core.N

    @property
    def J_tilde(self):
        return self._core.J_tilde

    @property
    def period(self):
        return self._core.period

    def __repr__(self):
        return f"perigran.Scene({self._core.source!r}, N = {self.N})"


def run(scene, out, steps=None, every=100, callback=None, resume=False, force=False):
    """Runs `scene` into the folder `out` as `perigran run SCENE --out OUT` does.

    steps: as `--set run.steps=N`. callback(step, state) is called every `every` steps with the
    live state (state.positions, .velocities, .diameters: read-only NumPy views, not copies) and
    may return False to stop the run, which then ends as an interrupted one: checkpoint written,
    continued with run(..., resume=True) or `perigran run --resume OUT`. Ctrl-C
    (KeyboardInterrupt) stops it the same way, then raises. resume=True continues `out` (scene
    may be None). force=True replaces an earlier run in `out`, as --force does.
    Returns a dict: exit_status (that of `perigran run`), kind, message, step, time."""
    if resume:  # the checkpoint's scene; `scene` is not needed
        return _core.run(None, os.fspath(out), steps, every, callback, True, force)
    if not isinstance(scene, Scene):
        raise TypeError(f"scene = {scene!r}: expected a perigran.Scene (Scene.load(path))")
    return _core.run(scene._core, os.fspath(out), steps, every, callback, False, force)


def open(path):  # noqa: A001  (perigran.open, as h5py.File or xarray.open_dataset)
    """A run.h5, ensemble.h5 or sweep.h5, or the folder that holds one, as labelled arrays."""
    from . import files
    return files.open(path)
