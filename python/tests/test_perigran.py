"""perigran from Python against perigran the command: the same files byte for byte, the same
refusals, the same numbers."""
import os
import signal
import time

import numpy as np
import pytest

import perigran
from conftest import PAPER, perigran_cli


def same_bytes(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def folder_files(folder):
    """Every file of a run's folder but its lock, relative to it."""
    out = []
    for root, _, files in os.walk(folder):
        for name in files:
            if name != ".perigran-lock":
                out.append(os.path.relpath(os.path.join(root, name), folder))
    return sorted(out)


def test_version_is_the_commands():
    _, text = perigran_cli("--version")
    assert perigran.__version__ == text.split()[0]


def test_a_run_from_python_writes_the_commands_files_byte_for_byte(tmp_path):
    overrides = {"output.frame_every": 500}
    scene = perigran.Scene.load(PAPER, set=overrides)
    result = perigran.run(scene, tmp_path / "py", steps=2000)
    assert result["exit_status"] == 0 and result["kind"] == "finished"
    time.sleep(1.1)  # HDF5 would record creation times in seconds: none may be in the files
    perigran_cli("run", PAPER, "--out", str(tmp_path / "cli"), "--set", "output.frame_every=500",
                 "--set", "run.steps=2000")
    files = folder_files(tmp_path / "cli")
    assert "run.h5" in files and "checkpoint.h5" in files and "particles.pvd" in files
    assert folder_files(tmp_path / "py") == files
    for name in files:
        assert same_bytes(tmp_path / "py" / name, tmp_path / "cli" / name), name


def test_a_callback_that_stops_leaves_a_run_that_resumes_to_the_same_bytes(tmp_path):
    scene = perigran.Scene.load(PAPER)
    seen = []

    def stop_at_1000(step, state):
        seen.append(step)
        return step < 1000

    result = perigran.run(scene, tmp_path / "stopped", steps=3000, every=250,
                          callback=stop_at_1000)
    assert result["kind"] == "interrupted" and result["exit_status"] == 130
    assert result["step"] == 1000 and seen[-1] == 1000
    assert os.path.exists(tmp_path / "stopped" / "checkpoint.h5")
    run = perigran.open(tmp_path / "stopped")
    assert "interrupted by the callback at step 1000" in run.events.message.iloc[-1]
    perigran_cli("run", "--resume", str(tmp_path / "stopped"))  # the command continues it
    perigran.run(scene, tmp_path / "whole", steps=3000)
    # The same run: every table equal to the last bit (the log also says it was interrupted).
    resumed, whole = perigran.open(tmp_path / "stopped"), perigran.open(tmp_path / "whole")
    assert resumed.timeseries.equals(whole.timeseries)
    assert resumed.crossings.equals(whole.crossings)
    assert resumed.fields.equals(whole.fields)
    assert resumed.events[["step", "kind"]].values.tolist() == [
        [0, "start"], [0, "setup"], [0, "warning"], [1000, "end"], [1000, "resume"], [3000, "end"]]
    assert whole.events[["step", "kind"]].values.tolist() == [
        [0, "start"], [0, "setup"], [0, "warning"], [3000, "end"]]


def test_keyboard_interrupt_stops_with_a_checkpoint_then_raises(tmp_path):
    def interrupt(step, state):
        if step >= 500:
            os.kill(os.getpid(), signal.SIGINT)
        return True

    with pytest.raises(KeyboardInterrupt):
        perigran.run(perigran.Scene.load(PAPER), tmp_path / "r", steps=3000, every=100,
                     callback=interrupt)
    run = perigran.open(tmp_path / "r")
    assert "interrupted by SIGINT" in run.events.message.iloc[-1]
    assert os.path.exists(tmp_path / "r" / "checkpoint.h5")
    result = perigran.run(None, tmp_path / "r", resume=True)
    assert result["kind"] == "finished" and result["step"] == 3000


def test_bad_keys_and_values_raise_naming_the_key():
    with pytest.raises(perigran.SceneError, match=r"control\.strainrate.*control\.strain_rate"):
        perigran.Scene.load(PAPER, set={"control.strainrate": 0.1})
    with pytest.raises(perigran.SceneError, match=r"control\.w"):
        perigran.Scene.load(PAPER, set={"control.w": -1.0})
    scene = perigran.Scene.load(PAPER, set={"control.w": 2.5})
    assert scene["control.w"] == 2.5 and scene["run.initial"] == "rest"
    with pytest.raises(perigran.SceneError, match=r'"control\.ww".*"control\.w"'):
        scene["control.ww"]
    with pytest.raises(perigran.SceneError, match="expected a number, a bool or a string"):
        perigran.Scene.load(PAPER, set={"control.w": [2.5]})


def test_a_folder_that_holds_a_run_is_refused_as_the_command_refuses_it(tmp_path):
    scene = perigran.Scene.load(PAPER)
    perigran.run(scene, tmp_path / "r", steps=100)
    with pytest.raises(perigran.RunRefused, match="holds an earlier run; pass --force"):
        perigran.run(scene, tmp_path / "r", steps=100)
    assert perigran.run(scene, tmp_path / "r", steps=100, force=True)["exit_status"] == 0


def test_the_state_is_seen_through_read_only_views_not_copies(tmp_path):
    scene = perigran.Scene.load(PAPER)
    checked = []

    def look(step, state):
        for name in ("positions", "velocities", "diameters"):
            a = getattr(state, name)
            assert a.ctypes.data == state.address(name), name  # the state's own memory
            assert not a.flags.writeable and not a.flags.owndata
        assert state.positions.shape == (scene.N, 3) and state.diameters.shape == (scene.N,)
        with pytest.raises(ValueError):
            state.positions[0, 0] = 1.0
        # J from the views is the engine's J: (1/L) sum of u = -v_z
        u = -state.velocities[:, 2].sum() / scene["tube.length"]
        assert u == pytest.approx(state.J, rel=1e-12, abs=1e-12)
        checked.append(step)
        return True

    perigran.run(scene, tmp_path / "r", steps=1000, every=250, callback=look)
    assert checked == [250, 500, 750, 1000]


def test_open_gives_labelled_tables_and_the_analysis_gives_the_commands_numbers(tmp_path):
    perigran_cli("ensemble", PAPER, "--runs", "2", "--jobs", "2", "--out", str(tmp_path / "e"),
                 "--set", "control.w=2.5", "--set", "run.steps=16000",
                 "--set", "output.frame_every=0")
    e = perigran.open(tmp_path / "e")
    assert isinstance(e, perigran.files.Ensemble) and len(e.runs) == 2
    assert e.J.dims == ("seed", "t") and list(e.J.seed.values) == [1, 2]
    period = e.parameters["period"]
    for k in range(2):
        mine = perigran.analysis.transition_time(e.J.t.values, e.J.values[k], period)
        assert mine["status"] == e.runs.status[k]
        assert mine["tau"] == e.runs.tau[k] or (np.isnan(mine["tau"]) and np.isnan(e.runs.tau[k]))
    run = perigran.open(tmp_path / "e" / "run-000")
    assert run.timeseries.attrs["units"]["t"] == "(m/k)^1/2"
    assert run.timeseries.index.name == "step"
    fields = run.fields
    assert fields["count"].dims == ("t", "z") and fields.z.size > 0
    # One run's tau and J_st: the ones perigran analyze prints for its folder.
    tr = perigran.analysis.transition_time(run.timeseries.t, run.timeseries.J_over_Jtilde,
                                           run.period)
    _, text = perigran_cli("analyze", str(tmp_path / "e" / "run-000"))
    if tr["status"] == "found":
        assert f"tau = {tr['tau']:.4g} " in text
    J_st = perigran.analysis.stationary_flux(run.timeseries.t, run.timeseries.J_over_Jtilde)
    assert f"J_st/J~ = {J_st:.4g} " in text


def test_frames_are_read_by_the_renders_reader_and_hold_the_state(tmp_path):
    scene = perigran.Scene.load(PAPER, set={"output.frame_every": 500})
    last = {}

    def keep(step, state):
        last["positions"] = np.array(state.positions)  # a copy: the views go on changing
        return True

    perigran.run(scene, tmp_path / "r", steps=2000, every=2000, callback=keep)
    run = perigran.open(tmp_path / "r")
    frames = run.frames()
    assert [round(t / 0.0548) for t, _, _ in frames] == [0, 500, 1000, 1500, 2000]
    frame = run.frame(len(frames) - 1)
    assert frame["step"] == 2000
    assert frame["transported"]["centres"].shape == (scene.N, 3)
    assert np.all(frame["transported"]["radii"] == 0.5)
    # The frame holds the state the callback saw at step 2000 (frames store float32).
    assert np.allclose(frame["transported"]["centres"], last["positions"], atol=1e-5)
    assert frame["wall"]["centres"].shape[0] > 0
