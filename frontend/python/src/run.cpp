// Running: the Simulator (the run API's Simulation, stepwise), the run report (summary.json's
// content as a dict, the probes as NumPy arrays), and load, run, map and sweep. Builds, runs
// and sweeps release the GIL; Python callables in the model take it back while they run.

#include <algorithm>
#include <memory>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "nefsim/core/blas_kernels.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/run/load.hpp"
#include "nefsim/run/map.hpp"
#include "nefsim/run/report_json.hpp"
#include "nefsim/run/simulation.hpp"
#include "nefsim/run/sweep.hpp"
#include "nefsim/run/sweep_spec.hpp"

namespace nefsim::python {
namespace {

using frontend::ModelFile;
using frontend::Network;

py::object json_loads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

const ProbeData& find_probe(const std::vector<ProbeData>& probes, const std::string& name) {
  for (const ProbeData& p : probes)
    if (p.name == name) return p;
  std::string known;
  for (const ProbeData& p : probes) known += (known.empty() ? "" : ", ") + p.name;
  throw Error("no probe '" + name + "' (probes: " + (known.empty() ? "none" : known) + ")");
}

// A probe's name from a Probe object or a string.
std::string probe_name(py::handle key) {
  if (py::isinstance<frontend::Probe>(key)) return key.cast<const frontend::Probe&>().name();
  return key.cast<std::string>();
}

// samples x size, copied (a spike probe is stored sparse).
py::array_t<double> copy_of(const ProbeData& p) {
  py::array_t<double> a({static_cast<py::ssize_t>(p.samples()), static_cast<py::ssize_t>(p.size)});
  double* out = a.mutable_data();
  for (std::size_t s = 0; s < p.samples(); ++s) p.row(s, out + s * p.size);
  return a;
}

py::array_t<double> times_of(const ProbeData& p) {
  return py::array_t<double>(static_cast<py::ssize_t>(p.t.size()), p.t.data());
}

// What a Simulator or run is given: a Network, or a model file with its own dt and duration.
struct Model {
  const Network* network = nullptr;
  RunOptions options;
};

Model model_of(const py::object& model, const py::object& dt, const py::object& seed,
               const std::string& backend, const std::string& chip,
               const std::string& decoder_cache, double tdp, Network& seeded) {
  Model m;
  if (py::isinstance<ModelFile>(model)) {
    const auto& file = model.cast<const ModelFile&>();
    m.options = run_options(file);
    m.network = &file.network;
  } else if (py::isinstance<Network>(model)) {
    m.network = &model.cast<const Network&>();
  } else {
    throw Error("expected a nefsim.Network or a model file from nefsim.load, got " +
                std::string(py::str(py::repr(model))));
  }
  if (!dt.is_none()) m.options.dt = dt.cast<double>();
  if (!seed.is_none()) {
    seeded = *m.network;
    seeded.set_seed(seed.cast<std::uint64_t>());
    m.network = &seeded;
  }
  m.options.backend = backend;
  m.options.chip = chip;
  m.options.decoder_cache = decoder_cache;
  m.options.tdp_watts = tdp;
  return m;
}

// Runs n steps in pieces, giving Python the chance to raise KeyboardInterrupt in between.
void run_interruptibly(Simulation& sim, std::size_t n) {
  constexpr std::size_t kPiece = 5000;
  while (n > 0) {
    const std::size_t k = std::min(n, kPiece);
    {
      const py::gil_scoped_release release;
      sim.run_steps(k);
    }
    n -= k;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
}

class PySimulator {
 public:
  PySimulator(const py::object& model, const py::object& dt, const py::object& seed,
              const std::string& backend, const std::string& chip, const std::string& decoder_cache,
              double tdp) {
    Network seeded;
    const Model m = model_of(model, dt, seed, backend, chip, decoder_cache, tdp, seeded);
    const py::gil_scoped_release release;
    sim_ = std::make_unique<Simulation>(*m.network, m.options);
  }

  Simulation& sim() const {
    if (!sim_) throw Error("the simulator is closed");
    return *sim_;
  }
  void run(double seconds) { run_interruptibly(sim(), step_count(seconds, sim().dt())); }
  void run_steps(std::size_t n) { run_interruptibly(sim(), n); }
  void close() { sim_.reset(); }
  bool closed() const { return !sim_; }

 private:
  std::unique_ptr<Simulation> sim_;
};

py::dict built_ensemble(const BuiltEnsemble& e) {
  py::dict d;
  d["encoders"] = e.encoders;
  d["scaled_encoders"] = e.scaled_encoders;
  d["gain"] = e.gain;
  d["bias"] = e.bias;
  d["max_rates"] = e.max_rates;
  d["intercepts"] = e.intercepts;
  d["eval_points"] = e.eval_points;
  return d;
}

py::dict built_connection(const BuiltConnection& c) {
  py::dict d;
  d["weights"] = Eigen::MatrixXd(c.weights);  // sink x source, post slices scattered
  if (const DecodedConnection* dc = c.decoded()) {
    d["decoders"] = dc->decoders;
    d["rmses"] = dc->solve.rmses;
    // None for explicit decoders, as Nengo's NoSolver connections have no eval points.
    if (dc->problem && dc->problem->solver) d["eval_points"] = dc->problem->eval_points;
  }
  return d;
}

}  // namespace

void bind_run(py::module_& m) {
  py::class_<ModelFile>(m, "ModelFile",
                        "A model file read by nefsim.load: its network and run settings.")
      .def_readonly("path", &ModelFile::path)
      .def_property_readonly(
          "network", [](const ModelFile& f) -> const Network& { return f.network; },
          py::return_value_policy::reference_internal)
      .def_property_readonly("dt", [](const ModelFile& f) { return f.run.dt; })
      .def_property_readonly("duration", [](const ModelFile& f) { return f.run.duration; });

  m.def(
      "load",
      [](const std::string& path, const py::object& set) {
        std::vector<frontend::Override> overrides;
        if (!set.is_none()) {
          for (const auto& [key, value] : set.cast<py::dict>()) {
            // A value is YAML text; JSON is YAML, so numbers, lists and dicts go as JSON.
            const std::string text =
                py::isinstance<py::str>(value)
                    ? value.cast<std::string>()
                    : py::module_::import("json").attr("dumps")(value).cast<std::string>();
            overrides.push_back({key.cast<std::string>(), text, {}});
          }
        }
        const py::gil_scoped_release release;
        return load_model_file(path, overrides);
      },
      py::arg("path"), py::arg("set") = py::none(),
      "Reads a YAML model file with overrides {'ensembles.ctrl.n_neurons': 16}, as --set does.");

  py::class_<RunReport, std::shared_ptr<RunReport>>(m, "Report", "What a run knows when it ends.")
      .def_readonly("status", &RunReport::status)
      .def_property_readonly("ok", &RunReport::ok)
      .def_property_readonly(
          "summary",
          [](const RunReport& r) {
            return json_loads(summary_json(r, {false, {}}));
          },
          "summary.json's content, as a dict.")
      .def_property_readonly("probes",
                             [](const RunReport& r) {
                               std::vector<std::string> names;
                               for (const ProbeData& p : r.probes) names.push_back(p.name);
                               return names;
                             })
      .def(
          "probe",
          [](const py::object& self, const py::object& key) -> py::array_t<double> {
            const auto& r = self.cast<const RunReport&>();
            const ProbeData& p = find_probe(r.probes, probe_name(key));
            if (p.sparse) return copy_of(p);
            // The report does not change: a read-only view that keeps it alive.
            py::array_t<double> a(
                {static_cast<py::ssize_t>(p.samples()), static_cast<py::ssize_t>(p.size)},
                p.values.data(), self);
            a.attr("flags").attr("writeable") = false;
            return a;
          },
          py::arg("probe"), "A probe's samples x values (a view, not a copy, but for spikes).")
      .def(
          "probe_times",
          [](const RunReport& r, const py::object& key) {
            return times_of(find_probe(r.probes, probe_name(key)));
          },
          py::arg("probe"));

  py::class_<PySimulator>(m, "Simulator",
                          "A network built and compiled on a backend, run stepwise.")
      .def(py::init<const py::object&, const py::object&, const py::object&, const std::string&,
                    const std::string&, const std::string&, double>(),
           py::arg("model"), py::arg("dt") = py::none(), py::arg("seed") = py::none(),
           py::arg("backend") = "reference", py::arg("chip") = "", py::arg("decoder_cache") = "",
           py::arg("tdp") = 65.0)
      .def("run", &PySimulator::run, py::arg("seconds"))
      .def("run_steps", &PySimulator::run_steps, py::arg("n"))
      .def("step", [](PySimulator& s) { s.run_steps(1); })
      .def("close", &PySimulator::close)
      .def_property_readonly("closed", &PySimulator::closed)
      .def_property_readonly("dt", [](const PySimulator& s) { return s.sim().dt(); })
      .def_property_readonly("n_steps", [](const PySimulator& s) { return s.sim().steps(); })
      .def_property_readonly("time", [](const PySimulator& s) { return s.sim().time(); })
      .def_property_readonly("probes",
                             [](const PySimulator& s) {
                               std::vector<std::string> names;
                               for (const ProbeData& p : s.sim().probe_data())
                                 names.push_back(p.name);
                               return names;
                             })
      .def(
          "probe",
          [](const PySimulator& s, const py::object& key) {
            return copy_of(find_probe(s.sim().probe_data(), probe_name(key)));
          },
          py::arg("probe"), "A probe's samples so far (samples x values), copied.")
      .def(
          "probe_times",
          [](const PySimulator& s, const py::object& key) {
            return times_of(find_probe(s.sim().probe_data(), probe_name(key)));
          },
          py::arg("probe"))
      .def(
          "ensemble",
          [](const PySimulator& s, const std::string& name) {
            for (const BuiltEnsemble& e : s.sim().model().ensembles)
              if (e.name == name) return built_ensemble(e);
            throw Error("no ensemble '" + name + "'");
          },
          py::arg("name"), "An ensemble's built parameters: encoders, gain, bias, ...")
      .def(
          "connection",
          [](const PySimulator& s, const std::string& label) {
            for (const BuiltConnection& c : s.sim().model().connections)
              if (c.label == label) return built_connection(c);
            throw Error("no connection '" + label + "'");
          },
          py::arg("label"),
          "A connection's built weights (sink x source) and, decoded, its decoders (d x n), "
          "their RMSEs and eval points.")
      .def(
          "report",
          [](const PySimulator& s) { return std::make_shared<RunReport>(s.sim().report()); },
          "The run report so far (the probes copied).");

  m.def(
      "run",
      [](const py::object& model, const py::object& duration, const py::object& dt,
         const py::object& seed, const std::string& backend, const std::string& chip,
         const std::string& decoder_cache, double tdp) {
        Network seeded;
        Model mo = model_of(model, dt, seed, backend, chip, decoder_cache, tdp, seeded);
        if (!duration.is_none()) mo.options.duration = duration.cast<double>();
        if (!mo.options.duration) throw Error("give a duration: the model does not set one");
        const py::gil_scoped_release release;
        return std::make_shared<RunReport>(nefsim::run(*mo.network, mo.options));
      },
      py::arg("model"), py::arg("duration") = py::none(), py::arg("dt") = py::none(),
      py::arg("seed") = py::none(), py::arg("backend") = "reference", py::arg("chip") = "",
      py::arg("decoder_cache") = "", py::arg("tdp") = 65.0,
      "Builds, runs `duration` seconds and reports, as `nefsim run` does. A failure during the "
      "run does not raise: the report's status says it, with the data up to it.");

  m.def(
      "map",
      [](const py::object& model, const py::object& dt, const std::string& chip) {
        Network seeded;
        const Model mo = model_of(model, dt, py::none(), "loihi", chip, "", 65.0, seeded);
        std::string text;
        {
          const py::gil_scoped_release release;
          text = map_json(mo.options.model, map(*mo.network, {mo.options.dt, chip}));
        }
        return json_loads(text);
      },
      py::arg("model"), py::arg("dt") = py::none(), py::arg("chip") = "",
      "How the model fits on Loihi's cores, as `nefsim map --json`.");

  m.def("blas_kernels", &blas_kernels,
        "The OpenBLAS kernels the decoder solves run (loading OpenBLAS if nothing has).");
  m.def("blas_kernels_chosen", &blas_kernels_chosen,
        "Whether those are the kernels the nefsim executable runs on this CPU.");

  m.def(
      "_sweep",
      [](const std::string& spec_path, const std::string& out, std::size_t jobs, bool keep_runs,
         const py::object& timeout, bool restart, const std::string& executable) {
        SweepOptions o;
        o.out_dir = out;
        o.jobs = jobs;
        o.keep_runs = keep_runs;
        o.executable = executable;
        if (!timeout.is_none()) o.timeout_seconds = timeout.cast<double>();
        o.restart = restart;
        SweepResult r;
        {
          const py::gil_scoped_release release;
          r = run_sweep(load_sweep_spec(spec_path), o);
        }
        py::dict d;
        d["rows"] = r.rows.size();
        d["finished"] = r.finished();
        d["failed"] = r.failed();
        d["kept"] = r.kept();
        d["missing_columns"] = r.missing_columns;
        d["wall_seconds"] = r.wall_seconds;
        d["interrupted_by"] = r.interrupted_by;
        return d;
      },
      py::arg("spec"), py::arg("out"), py::arg("jobs"), py::arg("keep_runs"), py::arg("timeout"),
      py::arg("restart"), py::arg("executable"));
}

}  // namespace nefsim::python
