// perigran._core: the engine, its files and the analysis for Python (pybind11). The Python package
// (python/perigran/__init__.py) wraps it in the user's API: Scene, run, open, analysis.
//
// run() is `perigran run` in-process: the same run_start.h, RunSession and run_end.h, so the files
// it writes are the command's, byte for byte. The callback sees the live state through read-only
// NumPy views of the state's own arrays (no copies); each view keeps the run's session alive.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "analysis/critical_width.h"
#include "analysis/ensemble.h"
#include "analysis/flux_statistics.h"
#include "analysis/sweep_store.h"
#ifdef PERIGRAN_HAVE_RENDER
#include "render/frame_reader.h"
#include "render/input_error.h"
#endif
#include "sim/hdf5/h5_error.h"
#include "sim/io/run_file.h"
#include "sim/observe/diagnostics.h"
#include "sim/scene/nearest_name.h"
#include "sim/scene/scene.h"
#include "sim/session/run_end.h"
#include "sim/session/run_session.h"
#include "sim/session/run_start.h"
#include "sim/version.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace py = pybind11;
using namespace perigran;

namespace {

// A live state for the callback: the run's session (so the arrays outlive the callback) and
// the state inside it.
struct StateView {
  std::shared_ptr<RunSession> session;
  const ParticleState& state() const { return session->simulation().state(); }
};

// A read-only NumPy view of `data` (rows × columns doubles, row stride `row_stride` doubles),
// kept alive by `owner`.
py::array view(const double* data, py::ssize_t rows, py::ssize_t columns, py::ssize_t row_stride,
               py::handle owner) {
  std::vector<py::ssize_t> shape{rows}, strides{row_stride * py::ssize_t(sizeof(double))};
  if (columns > 0) shape.push_back(columns), strides.push_back(py::ssize_t(sizeof(double)));
  py::array a(py::dtype::of<double>(), shape, strides, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

void say(const std::string& line) {
  py::module_::import("sys").attr("stderr").attr("write")("perigran: " + line + "\n");
}

py::dict run_scene(std::optional<Scene> scene_given, const std::string& out,
                   std::optional<std::int64_t> steps, std::int64_t every,
                   const py::object& callback, bool resume, bool force) {
  if (every < 1) throw py::value_error("every = " + std::to_string(every) + ": expected >= 1");
  const std::filesystem::path dir(out);
  std::shared_ptr<FolderLock> lock;
  std::shared_ptr<RunSession> session;
  py::dict result;
  if (resume) {
    std::vector<std::string> overrides;
    if (steps) overrides.push_back("run.steps=" + std::to_string(*steps));
    ResumePlan plan = plan_resume(dir, overrides);
    if (!plan.nothing_to_do.empty()) {
      result["exit_status"] = kExitFinished, result["kind"] = "nothing to do";
      result["message"] = plan.nothing_to_do, result["step"] = plan.done;
      return result;
    }
    lock = plan.lock;
    session = RunSession::resume(plan.scene, dir);
  } else {
    if (!scene_given) throw py::type_error("a new run needs a scene (Scene.load(path))");
    Scene scene = *scene_given;
    if (steps) { // as `--set run.steps=N`: the scene is the file's with that one key changed
      scene.run.steps = *steps;
      validate_and_derive(scene);
    }
    std::vector<std::string> notes;
    lock = prepare_run_folder(dir, force, notes);
    for (const auto& note : notes)
      say(note);
    session = RunSession::start(scene, dir);
  }
  for (const auto& warning : session->warnings())
    say("warning: " + warning);
  Simulation& sim = session->simulation();
  const std::int64_t first = sim.state().step, total = sim.scene().run.steps;
  std::string interrupted_by;
  std::optional<py::error_already_set> raised;
  py::object state_object = py::cast(StateView{session});
  auto progress = [&](const ParticleState& s) {
    if (PyErr_CheckSignals() != 0) { // Ctrl-C: stopped as SIGINT stops perigran run
      raised.emplace();
      interrupted_by = "SIGINT";
      return false;
    }
    if (callback.is_none()) return true;
    try {
      const py::object answer = callback(s.step, state_object);
      if (answer.is(py::bool_(false))) {
        interrupted_by = "the callback";
        return false;
      }
    } catch (py::error_already_set& e) {
      // Ctrl-C while the callback runs arrives as its KeyboardInterrupt.
      interrupted_by =
          e.matches(PyExc_KeyboardInterrupt) ? "SIGINT" : "an exception in the callback";
      raised.emplace(std::move(e));
      return false;
    }
    return true;
  };
  const GuardTrip trip = sim.run(std::max<std::int64_t>(0, total - first), progress, every);
  session->finish();
  const RunEnd end = end_run(*session, dir, trip, interrupted_by, SIGINT);
  if (!end.message.empty()) say(end.message);
  if (raised) throw *raised;
  result["exit_status"] = end.exit_status;
  result["kind"] = end.kind == RunEndKind::finished  ? "finished"
                   : end.kind == RunEndKind::stopped ? "stopped"
                   : end.kind == RunEndKind::guard   ? "guard"
                                                     : "interrupted";
  result["message"] = end.message;
  result["step"] = sim.state().step;
  result["time"] = sim.state().time;
  return result;
}

py::array_t<double> doubles(const std::vector<double>& v) {
  return py::array_t<double>(py::ssize_t(v.size()), v.data());
}
py::array_t<std::int64_t> integers(const std::vector<std::int64_t>& v) {
  return py::array_t<std::int64_t>(py::ssize_t(v.size()), v.data());
}

py::dict line_dict(const analysis::Line& l) {
  py::dict d;
  d["slope"] = l.slope, d["intercept"] = l.intercept, d["t_begin"] = l.t_begin,
  d["t_end"] = l.t_end;
  return d;
}

py::dict transition_dict(const analysis::Transition& t) {
  py::dict d;
  d["status"] = analysis::to_string(t.status);
  d["found"] = t.found, d["tau"] = t.tau, d["tau_bound"] = t.tau_bound;
  d["y_before"] = t.y_before, d["y_after"] = t.y_after;
  d["t_startup_end"] = t.t_startup_end, d["t_plateau_end"] = t.t_plateau_end;
  d["t_reach"] = t.t_reach, d["reason"] = t.reason;
  d["gentle"] = line_dict(t.gentle), d["steep"] = line_dict(t.steep);
  return d;
}

py::dict ensemble_dict(const analysis::EnsembleSummary& e) {
  py::dict d;
  const auto& p = e.parameters;
  py::dict parameters;
  parameters["w"] = p.w, parameters["strain_rate"] = p.strain_rate,
  parameters["density"] = p.density;
  parameters["J_tilde"] = p.J_tilde, parameters["period"] = p.period, parameters["a"] = p.a;
  parameters["N"] = p.N, parameters["initial"] = p.initial;
  d["parameters"] = parameters;
  d["t"] = doubles(e.t), d["J_mean"] = doubles(e.J_mean), d["chi_J"] = doubles(e.chi_J);
  py::array_t<double> runs({py::ssize_t(e.J_runs.size()), py::ssize_t(e.t.size())});
  auto r = runs.mutable_unchecked<2>();
  for (std::size_t k = 0; k < e.J_runs.size(); ++k)
    for (std::size_t i = 0; i < e.t.size(); ++i)
      r(py::ssize_t(k), py::ssize_t(i)) = e.J_runs[k][i];
  d["J_runs"] = runs;
  py::list run_list;
  for (const auto& run : e.runs) {
    py::dict x = transition_dict(run.transition);
    x["seed"] = run.seed, x["J_st"] = run.J_st, x["t_stop"] = run.t_stop;
    run_list.append(x);
  }
  d["runs"] = run_list;
  py::list excluded;
  for (const auto& x : e.excluded)
    excluded.append(py::make_tuple(x.seed, x.reason));
  d["excluded"] = excluded;
  d["chi_J_max"] = e.chi_J_max, d["t_chi_J_max"] = e.t_chi_J_max;
  d["tau_mean"] = e.tau.tau_mean, d["chi_tau"] = e.tau.chi_tau;
  d["transitions"] = e.tau.transitions;
  d["J_st_mean"] = e.J_st_mean, d["J_st_sem"] = e.J_st_sem;
  d["notes"] = e.notes;
  return d;
}

#ifdef PERIGRAN_HAVE_RENDER
py::dict spheres_dict(const render::SphereSet& set) {
  const py::ssize_t n = py::ssize_t(set.size());
  py::array_t<double> centres({n, py::ssize_t(3)}),
      velocities({set.velocities.empty() ? 0 : n, py::ssize_t(3)});
  auto c = centres.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    c(i, 0) = set.centres[i].x, c(i, 1) = set.centres[i].y, c(i, 2) = set.centres[i].z;
  auto v = velocities.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < py::ssize_t(set.velocities.size()); ++i)
    v(i, 0) = set.velocities[i].x, v(i, 1) = set.velocities[i].y, v(i, 2) = set.velocities[i].z;
  py::dict d;
  d["centres"] = centres, d["radii"] = doubles(set.radii), d["ids"] = integers(set.ids);
  d["velocities"] = velocities;
  return d;
}
#endif

} // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "perigran's engine, files and analysis (the Python package wraps it)";
  m.attr("__version__") = std::string(kVersion);
  py::register_exception<SceneError>(m, "SceneError", PyExc_ValueError);
  py::register_exception<RunRefused>(m, "RunRefused", PyExc_RuntimeError);
  py::register_exception<OutputError>(m, "OutputError", PyExc_OSError);

  py::class_<Scene>(m, "Scene")
      .def_static(
          "load",
          [](const std::string& path, const std::vector<std::string>& overrides) {
            return load_scene_file(path, overrides);
          },
          py::arg("path"), py::arg("overrides") = std::vector<std::string>{})
      .def_static(
          "from_toml",
          [](const std::string& text, const std::vector<std::string>& overrides,
             const std::string& source) { return load_scene_string(text, overrides, source); },
          py::arg("text"), py::arg("overrides") = std::vector<std::string>{},
          py::arg("source") = "<string>")
      .def("to_toml", &Scene::to_toml)
      .def("annotated_toml", &Scene::annotated_toml)
      .def("resolved", &Scene::resolved)
      .def_readonly("source", &Scene::source)
      .def_property_readonly("N", [](const Scene& s) { return s.derived.N; })
      .def_property_readonly("J_tilde", [](const Scene& s) { return s.derived.J_tilde; })
      .def_property_readonly("period", [](const Scene& s) { return s.derived.period; })
      .def_property_readonly("wave_speed", [](const Scene& s) { return s.derived.c; });

  py::class_<StateView>(m, "State")
      .def_property_readonly("step", [](const StateView& v) { return v.state().step; })
      .def_property_readonly("time", [](const StateView& v) { return v.state().time; })
      .def_property_readonly("positions",
                             [](py::object self) {
                               const ParticleState& s = self.cast<const StateView&>().state();
                               return view(s.position.data(), s.size(), 3, 3, self);
                             })
      .def_property_readonly("velocities",
                             [](py::object self) {
                               const ParticleState& s = self.cast<const StateView&>().state();
                               return view(s.velocity.data(), s.size(), 3, 3, self);
                             })
      .def_property_readonly("diameters",
                             [](py::object self) {
                               const ParticleState& s = self.cast<const StateView&>().state();
                               return view(s.diameter.data(), s.size(), 0, 1, self);
                             })
      .def_property_readonly(
          "J", [](const StateView& v) { return flux(v.session->simulation().scene(), v.state()); })
      .def(
          "address",
          [](const StateView& v, const std::string& array) {
            const ParticleState& s = v.state();
            const double* p = array == "positions"    ? s.position.data()
                              : array == "velocities" ? s.velocity.data()
                              : array == "diameters"  ? s.diameter.data()
                                                      : nullptr;
            if (!p) throw py::key_error(array + ": expected positions, velocities or diameters");
            return reinterpret_cast<std::uintptr_t>(p);
          },
          "Where the state's own array lives (the views point there: they are not copies).");

  m.def("run", &run_scene, py::arg("scene"), py::arg("out"), py::arg("steps") = py::none(),
        py::arg("every") = 100, py::arg("callback") = py::none(), py::arg("resume") = false,
        py::arg("force") = false);

  m.def("nearest_name", [](const std::string& word, const std::vector<std::string>& names) {
    return nearest_name(word, names);
  });

  m.def("read_run", [](const std::string& path) {
    const RunFileContents r = read_run_file(path);
    py::dict d;
    d["scene"] = r.scene;
    py::dict series;
    series["t"] = doubles(r.t), series["step"] = integers(r.step), series["J"] = doubles(r.J);
    series["J_over_Jtilde"] = doubles(r.J_over_Jtilde);
    series["kinetic_energy"] = doubles(r.kinetic_energy);
    series["max_overlap"] = doubles(r.max_overlap), series["contacts"] = integers(r.contacts);
    d["timeseries"] = series;
    py::list log;
    for (const auto& l : r.log)
      log.append(py::make_tuple(l.t, l.step, l.kind, l.message));
    d["log"] = log;
    std::vector<double> t;
    std::vector<std::int64_t> particle, direction;
    for (const auto& c : r.crossings)
      t.push_back(c.t), particle.push_back(c.particle), direction.push_back(c.direction);
    py::dict crossings;
    crossings["t"] = doubles(t), crossings["particle"] = integers(particle);
    crossings["direction"] = integers(direction);
    d["crossings"] = crossings;
    return d;
  });
  m.def("read_fields", [](const std::string& path) {
    const RunFields f = read_run_fields(path);
    py::dict d;
    d["z_edges"] = doubles(f.z_edges), d["t"] = doubles(f.t);
    const py::ssize_t rows = py::ssize_t(f.t.size()), bins = py::ssize_t(f.bins);
    d["count"] = py::array_t<std::int32_t>({rows, bins}, f.count.data());
    d["mean_u"] = py::array_t<double>({rows, bins}, f.mean_vz.data());
    return d;
  });
  m.def("read_ensemble",
        [](const std::string& path) { return ensemble_dict(analysis::read_ensemble_file(path)); });
  m.def("read_sweep", [](const std::string& path) {
    const analysis::SweepResults s = analysis::read_sweep_file(path);
    py::dict d;
    d["grid_keys"] = s.grid_keys, d["values"] = s.values, d["fingerprint"] = s.fingerprint;
    py::list points;
    for (const auto& p : s.points)
      points.append(ensemble_dict(p));
    d["points"] = points;
    return d;
  });

#ifdef PERIGRAN_HAVE_RENDER
  // The saved frames, read by perigran render's reader (render/frame_reader.h).
  m.def("list_frames", [](const std::string& run_dir) {
    py::list out;
    for (const render::FrameFiles& f : render::list_run_frames(run_dir))
      out.append(py::make_tuple(f.time, f.particles.string(),
                                f.wall ? py::object(py::str(f.wall->string())) : py::none()));
    return out;
  });
  m.def(
      "read_frame",
      [](const std::string& particles, const std::optional<std::string>& wall) {
        render::FrameFiles files;
        files.particles = particles;
        if (wall) files.wall = *wall;
        const render::ParticleFrame f = render::read_frame(files);
        py::dict d;
        d["time"] = f.time, d["step"] = f.step;
        d["J_over_Jtilde"] =
            f.has_j_over_jtilde ? py::object(py::float_(f.j_over_jtilde)) : py::none();
        d["transported"] = spheres_dict(f.transported);
        d["wall"] = spheres_dict(f.wall);
        d["wall_is_surface"] = f.wall_is_surface;
        return d;
      },
      py::arg("particles"), py::arg("wall") = py::none());
  py::register_exception<render::InputError>(m, "FrameError", PyExc_ValueError);
#endif

  m.def(
      "transition_time",
      [](const std::vector<double>& t, const std::vector<double>& y, double period,
         double jammed_level) {
        analysis::TransitionOptions o;
        o.period = period, o.jammed_level = jammed_level;
        return transition_dict(analysis::find_transition(t, y, o));
      },
      py::arg("t"), py::arg("J_over_Jtilde"), py::arg("period"), py::arg("jammed_level") = 0.8);
  m.def("stationary_mean", &analysis::stationary_mean, py::arg("t"), py::arg("J_over_Jtilde"),
        py::arg("stationary_fraction") = 0.25);
  m.def(
      "chi_J",
      [](const std::vector<double>& t, const std::vector<std::vector<double>>& runs,
         std::size_t peak_window) {
        const analysis::EnsembleMoments e = analysis::ensemble_moments(t, runs, peak_window);
        py::dict d;
        d["J_mean"] = doubles(e.J_mean), d["chi_J"] = doubles(e.chi_J);
        d["chi_J_max"] = e.chi_J_max, d["t_chi_J_max"] = e.t_chi_J_max;
        return d;
      },
      py::arg("t"), py::arg("runs"), py::arg("peak_window"));
  m.def(
      "critical_width",
      [](const std::vector<double>& w, const std::vector<std::vector<double>>& taus, int bootstrap,
         unsigned long long seed) {
        const analysis::DivergenceFit f = analysis::fit_tau_divergence(w, taus, bootstrap, seed);
        py::dict d;
        d["ok"] = f.ok, d["w_c"] = f.w_c, d["w_c_error"] = f.w_c_error, d["alpha"] = f.alpha;
        d["alpha_error"] = f.alpha_error, d["ok_alpha1"] = f.ok_alpha1;
        d["w_c_alpha1"] = f.w_c_alpha1, d["w_c_alpha1_error"] = f.w_c_alpha1_error;
        d["w_c_at_bound"] = f.w_c_at_bound, d["points"] = f.points, d["note"] = f.note;
        return d;
      },
      py::arg("w"), py::arg("taus"), py::arg("bootstrap") = 200, py::arg("seed") = 1);
}
