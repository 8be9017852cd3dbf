"""Tests of `nefsim plot`'s Python half (frontend/plot/nefsim_plot).

Run:
    NEFSIM_CLI=build/bin/nefsim PYTHONPATH=frontend/plot \\
        /usr/bin/python3 -m unittest discover -s tests/plot

The tests that make real run and sweep folders need NEFSIM_CLI (the nefsim executable) and
are skipped without it; the others use small hand-written folders. Each figure is checked to
exist and, for png, to be a valid PNG of the documented size that is not blank.
"""

import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
EXAMPLES = os.path.join(REPO, "examples")

try:
    import nefsim_plot  # noqa: F401
except ImportError:
    sys.path.insert(0, os.path.join(REPO, "frontend", "plot"))
    import nefsim_plot  # noqa: F401

import numpy as np  # noqa: E402

from nefsim_plot import expected_size_px  # noqa: E402

PACKAGE_PARENT = os.path.dirname(os.path.dirname(os.path.abspath(nefsim_plot.__file__)))
CLI = os.environ.get("NEFSIM_CLI")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def plot(*args):
    """Run `python3 -m nefsim_plot ARGS` as `nefsim plot` does; returns the CompletedProcess."""
    env = dict(os.environ)
    env["PYTHONPATH"] = PACKAGE_PARENT + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.pop("NEFSIM_PLOT_DEBUG", None)
    return subprocess.run([sys.executable, "-m", "nefsim_plot"] + [str(a) for a in args],
                          capture_output=True, text=True, env=env, timeout=120)


def nefsim(*args):
    proc = subprocess.run([CLI] + [str(a) for a in args], capture_output=True, text=True,
                          timeout=120)
    return proc


class FigureChecks(unittest.TestCase):
    """Assertions shared by the tests."""

    def assert_png(self, path):
        stem = os.path.splitext(os.path.basename(path))[0]
        self.assertTrue(os.path.isfile(path), "missing figure %s" % path)
        with open(path, "rb") as f:
            head = f.read(33)
        self.assertEqual(head[:8], PNG_SIGNATURE, "%s is not a PNG" % path)
        self.assertEqual(head[12:16], b"IHDR", "%s has no IHDR chunk first" % path)
        width, height = struct.unpack(">II", head[16:24])
        self.assertEqual((width, height), expected_size_px(stem), "%s has the wrong size" % path)
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.image as mpimg

        pixels = mpimg.imread(path)
        self.assertEqual(pixels.shape[:2], (height, width))
        rgb = pixels[..., :3].astype(float)
        self.assertGreater(float(rgb.std()), 0.02, "%s looks blank" % path)
        self.assertTrue(bool(np.any(rgb < 0.9)), "%s is all white" % path)
        # Something is drawn in more than a sliver of the figure (lines, labels, markers).
        self.assertGreater(float(np.mean(np.any(rgb < 0.9, axis=2))), 0.005, "%s is nearly empty" % path)

    def assert_figures(self, out, stems, fmt="png", exact=True):
        for stem in stems:
            path = os.path.join(out, stem + "." + fmt)
            if fmt == "png":
                self.assert_png(path)
            else:
                self.assertTrue(os.path.isfile(path), "missing figure %s" % path)
        if exact:
            found = sorted(os.path.splitext(f)[0] for f in os.listdir(out) if f.endswith("." + fmt))
            self.assertEqual(found, sorted(stems))
        leftovers = [f for f in os.listdir(out) if f.endswith(".tmp")]
        self.assertEqual(leftovers, [], "temporary files left in %s" % out)

    def assert_ok(self, proc):
        self.assertEqual(proc.returncode, 0, "exit %d\nstdout:\n%s\nstderr:\n%s"
                         % (proc.returncode, proc.stdout, proc.stderr))
        self.assertNotIn("Traceback", proc.stderr)
        self.assertEqual(proc.stderr.strip(), "", proc.stderr)

    def assert_error(self, proc, *fragments):
        self.assertEqual(proc.returncode, 2, "exit %d\nstdout:\n%s\nstderr:\n%s"
                         % (proc.returncode, proc.stdout, proc.stderr))
        lines = proc.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, "expected one line on stderr, got:\n" + proc.stderr)
        self.assertTrue(lines[0].startswith("nefsim plot: error: "), lines[0])
        self.assertNotIn("Traceback", proc.stderr)
        for fragment in fragments:
            self.assertIn(fragment, lines[0])

    def assert_says(self, proc, *lines):
        out = [line.strip() for line in proc.stdout.splitlines()]
        for line in lines:
            self.assertTrue(any(o.startswith(line) for o in out),
                            "no line starting %r in:\n%s" % (line, proc.stdout))


# ---------------------------------------------------------------------------------------------
# Hand-written folders (no nefsim needed)

def write_csv(path, header, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join("%.9g" % v if isinstance(v, float) else str(v) for v in r) + "\n")


def make_synthetic_run(folder, with_plant=True, with_spikes=True, drop_probe=None):
    """A small run folder shaped like `nefsim run --out`: a 1-link cartpole with a spiking
    controller of 100 neurons over 1 s."""
    dt = 0.001
    t = np.arange(1, 1001) * dt
    rng = np.random.default_rng(0)
    theta = 0.2 * np.exp(-3 * t) * np.cos(4 * t)
    x = 0.5 * (1 - np.exp(-2 * t))
    state = np.column_stack([x, np.gradient(x, dt), theta, np.gradient(theta, dt)])
    force = 10 * np.exp(-5 * t) + 0.3 * rng.standard_normal(len(t))
    spikes = (rng.random((len(t), 100)) < 0.05) / dt
    summary = {
        "model": "/x/synthetic_cartpole.yaml", "status": "ok", "backend": "reference", "dt": dt,
        "simulated_seconds": 1.0,
        "ensembles": {"ctrl": {"n_neurons": 100, "dimensions": 1, "neuron": "lif(tau_rc=0.02)",
                               "spikes": int(spikes.sum() * dt), "spikes_per_neuron": 50.0}},
        "probes": {}, "probe_info": {}, "plants": {}, "metric_specs": [],
        "metrics": {},
        "tuning": {"ctrl": {"file": "tuning/ctrl.csv", "along": "x", "radius": 1, "neurons_shown": 100}},
    }
    if with_plant:
        summary["probes"]["state"] = "probes/state.csv"
        summary["probe_info"]["state"] = {
            "target": "plant", "attr": "output", "size": 4, "sample_every": dt,
            "labels": ["x", "x_dot", "theta1", "theta1_dot"], "units": ["m", "m/s", "rad", "rad/s"]}
        summary["plants"]["plant"] = {"model": "cart_pendulum(links=1)",
                                      "state": ["x", "x_dot", "theta1", "theta1_dot"],
                                      "state_units": ["m", "m/s", "rad", "rad/s"],
                                      "input": ["F"], "input_units": ["N"]}
        summary["metric_specs"].append({"name": "theta", "signal": "state", "index": 2,
                                        "control": "force", "control_index": 0, "reference": 0})
        summary["metrics"]["theta"] = {"iae": 0.1}
        write_csv(os.path.join(folder, "probes", "state.csv"),
                  ["t"] + ["state[%d]" % i for i in range(4)],
                  [[ti] + list(row) for ti, row in zip(t, state)])
    summary["probes"]["force"] = "probes/force.csv"
    summary["probe_info"]["force"] = {"target": "ctrl", "attr": "decoded", "size": 1,
                                      "sample_every": dt, "labels": ["ctrl[0]"], "units": [""]}
    write_csv(os.path.join(folder, "probes", "force.csv"), ["t", "force[0]"],
              [[ti, fi] for ti, fi in zip(t, force)])
    if with_spikes:
        summary["probes"]["ctrl_spikes"] = "probes/ctrl_spikes.csv"
        summary["probe_info"]["ctrl_spikes"] = {
            "target": "ctrl.neurons", "attr": "spikes", "size": 100, "sample_every": dt,
            "labels": ["ctrl.neurons[%d]" % i for i in range(100)], "units": ["1/s"] * 100,
            "ensemble": "ctrl"}
        write_csv(os.path.join(folder, "probes", "ctrl_spikes.csv"),
                  ["t"] + ["ctrl_spikes[%d]" % i for i in range(100)],
                  [[ti] + [int(v) for v in row] for ti, row in zip(t, spikes)])
    xs = np.linspace(-1, 1, 101)
    enc = np.where(np.arange(100) % 2 == 0, 1.0, -1.0)
    icpt = np.linspace(-0.9, 0.9, 100)
    rates = np.maximum(0, 300 * (enc[None, :] * xs[:, None] - icpt[None, :] * enc[None, :]))
    write_csv(os.path.join(folder, "tuning", "ctrl.csv"), ["x"] + ["n%d" % i for i in range(100)],
              [[xi] + list(r) for xi, r in zip(xs, rates)])
    if drop_probe:
        os.unlink(os.path.join(folder, "probes", drop_probe + ".csv"))
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    return folder


SWEEP_HEADER = ["ensembles.ctrl.n_neurons", "seed", "backend", "status",
                "theta.rise_time", "theta.overshoot_percent", "theta.settling_time",
                "theta.steady_state_error", "theta.iae", "theta.itae", "theta.isc",
                "simulated_seconds", "wall_seconds", "real_time_factor", "peak_rss_mib",
                "peak_allocated_mib", "peak_allocated_method", "spikes_per_neuron", "cpu_energy_j"]


def make_synthetic_sweep(folder, paper_csv=None):
    rows = [
        [2, 0, "reference", "failed: node 'plant' at t = 1.028 s: link 1 fell", "", 0, "", 1.4,
         0.63, 0.44, 0.01, 1.027, 0.02, 50.0, 11.8, 4.1, '"malloc interposition"', 0.5, 0.2],
        [16, 0, "reference", "ok", 0.58, 10.5, 5.5, 0.0016, 0.17, 0.39, 28.8, 10, 0.04, 250.0,
         12.0, 4.2, '"malloc interposition"', 900.0, 0.5],
        [128, 0, "reference", "ok", 0.55, 16.0, 5.2, 0.0030, 0.20, 0.40, 15.0, 10, 0.06, 170.0,
         12.5, 4.4, '"malloc interposition"', 850.0, 0.7],
    ]
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "results.csv"), "w") as f:
        f.write(",".join(SWEEP_HEADER) + "\n")
        for r in rows:
            f.write(",".join(str(v) for v in r) + "\n")
    if paper_csv:
        with open(os.path.join(folder, "sweep.json"), "w") as f:
            json.dump({"spec": "/x/ensemble_size.yaml", "axes": ["ensembles.ctrl.n_neurons"],
                       "metrics": ["theta"],
                       "paper_tables": [{"file": paper_csv, "key": "n_neurons",
                                         "axis": "ensembles.ctrl.n_neurons"}]}, f)
    return folder


def write_paper_csv(path):
    write_csv(path, ["n_neurons", "overshoot_percent", "rise_time", "iae", "wall_seconds"],
              [[2, 67.5, 1.48, 0.357, 18.4], [16, 30.0, 0.86, 0.196, 19.0],
               [128, 29.0, 0.85, 0.202, 19.5], [2048, 28.0, 0.85, 0.205, 21.0]])
    return path


class HandWrittenFolders(FigureChecks):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="nefsim-plot-test-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_run_draws_every_figure(self):
        run = make_synthetic_run(os.path.join(self.tmp, "run"))
        proc = plot(run)
        self.assert_ok(proc)
        out = os.path.join(run, "figures")
        self.assert_figures(out, ["states", "control_ctrl_spikes", "tuning_ctrl", "phase"])
        self.assert_says(proc, "wrote " + os.path.join(out, "states.png"),
                         "note: control_ctrl_spikes: 64 of 100 neurons of ctrl shown",
                         "skipped signals:")

    def test_run_svg_and_pdf(self):
        run = make_synthetic_run(os.path.join(self.tmp, "run"), with_spikes=False)
        for fmt, magic in (("svg", b"<?xml"), ("pdf", b"%PDF")):
            out = os.path.join(self.tmp, fmt)
            proc = plot(run, "--out", out, "--format", fmt)
            self.assert_ok(proc)
            self.assert_figures(out, ["states", "control", "tuning_ctrl", "phase"], fmt=fmt)
            with open(os.path.join(out, "states." + fmt), "rb") as f:
                self.assertTrue(f.read(16).startswith(magic))

    def test_run_without_plant_or_spikes(self):
        run = make_synthetic_run(os.path.join(self.tmp, "run"), with_plant=False, with_spikes=False)
        proc = plot(run, "--out", os.path.join(self.tmp, "out"))
        self.assert_ok(proc)
        self.assert_figures(os.path.join(self.tmp, "out"), ["tuning_ctrl", "signals"])
        self.assert_says(proc, "skipped states: no plant", "skipped phase: no plant",
                         "skipped control force: no metric names a control probe",
                         "skipped spike raster: no spikes probe")

    def test_run_with_nothing_to_draw(self):
        run = os.path.join(self.tmp, "empty")
        os.makedirs(run)
        with open(os.path.join(run, "summary.json"), "w") as f:
            json.dump({"model": "m.yaml", "status": "ok"}, f)
        proc = plot(run)
        self.assert_ok(proc)
        self.assert_says(proc, "skipped states: no plant", "skipped tuning: no ensembles",
                         "0 figures in")

    def test_subsample(self):
        from nefsim_plot.run_figures import subsample

        self.assertEqual(subsample(5, 64), [0, 1, 2, 3, 4])
        picked = subsample(2048, 64)
        self.assertEqual(len(picked), 64)
        self.assertEqual((picked[0], picked[-1]), (0, 2047))
        self.assertEqual(picked, sorted(set(picked)))

    def test_missing_probe_file_skips_its_figure(self):
        run = make_synthetic_run(os.path.join(self.tmp, "run"), drop_probe="state")
        proc = plot(run)
        self.assert_ok(proc)
        self.assert_figures(os.path.join(run, "figures"), ["control_ctrl_spikes", "tuning_ctrl"])
        self.assert_says(proc, "skipped states: missing probe file", "skipped phase: missing probe file")

    def test_sweep_with_paper_overlay(self):
        paper = write_paper_csv(os.path.join(self.tmp, "tab_test.csv"))
        sweep = make_synthetic_sweep(os.path.join(self.tmp, "sweep"), paper)
        proc = plot(sweep, "--out", os.path.join(self.tmp, "out"))
        self.assert_ok(proc)
        self.assert_figures(os.path.join(self.tmp, "out"), ["metrics_ctrl_n_neurons", "cpu_ctrl_n_neurons"])
        self.assert_says(proc, "note: metrics_ctrl_n_neurons: the paper's values from tab_test.csv",
                         "note: cpu_ctrl_n_neurons: the paper's values from tab_test.csv")

    def test_sweep_without_sweep_json(self):
        sweep = make_synthetic_sweep(os.path.join(self.tmp, "sweep"))
        proc = plot(sweep)
        self.assert_ok(proc)
        self.assert_figures(os.path.join(sweep, "figures"), ["metrics_ctrl_n_neurons", "cpu_ctrl_n_neurons"])
        self.assertNotIn("paper", proc.stdout)

    def test_sweep_missing_paper_table_is_skipped(self):
        sweep = make_synthetic_sweep(os.path.join(self.tmp, "sweep"),
                                     os.path.join(self.tmp, "no_such_table.csv"))
        proc = plot(sweep)
        self.assert_ok(proc)
        self.assert_says(proc, "skipped paper overlay no_such_table.csv: missing file")

    # Errors: one line, exit 2.
    def test_missing_folder(self):
        self.assert_error(plot(os.path.join(self.tmp, "nope")), "no such folder", "nope")

    def test_neither_run_nor_sweep(self):
        self.assert_error(plot(self.tmp), "neither a run folder", "summary.json", "results.csv")

    def test_corrupt_summary(self):
        run = make_synthetic_run(os.path.join(self.tmp, "run"))
        with open(os.path.join(run, "summary.json"), "w") as f:
            f.write('{"model": "m", "probes": ')
        self.assert_error(plot(run), "summary.json", "not valid JSON")
        with open(os.path.join(run, "summary.json"), "w") as f:
            f.write('{"model": "m", "probes": [1, 2]}')
        self.assert_error(plot(run), "summary.json", "'probes' must be a JSON object")

    def test_corrupt_probe_csv(self):
        run = make_synthetic_run(os.path.join(self.tmp, "run"))
        with open(os.path.join(run, "probes", "state.csv"), "a") as f:
            f.write("0.5,1,2,oops,4\n")
        self.assert_error(plot(run), "state.csv", "oops")

    def test_corrupt_results_csv(self):
        sweep = make_synthetic_sweep(os.path.join(self.tmp, "sweep"))
        with open(os.path.join(sweep, "results.csv"), "a") as f:
            f.write("4,0,reference\n")
        self.assert_error(plot(sweep), "results.csv:5", "fields")
        with open(os.path.join(sweep, "results.csv"), "w") as f:
            f.write("a,b\n1,2\n")
        self.assert_error(plot(sweep), "results.csv", "status")

    def test_corrupt_sweep_json(self):
        sweep = make_synthetic_sweep(os.path.join(self.tmp, "sweep"))
        with open(os.path.join(sweep, "sweep.json"), "w") as f:
            f.write("{axes: nope}")
        self.assert_error(plot(sweep), "sweep.json", "not valid JSON")

    def test_bad_format_and_arguments(self):
        run = make_synthetic_run(os.path.join(self.tmp, "run"), with_spikes=False)
        self.assert_error(plot(run, "--format", "gif"), "--format", "gif")
        self.assert_error(plot(run, "--bogus"), "--bogus")
        self.assert_error(plot(), "RUN_OR_SWEEP_DIR")
        self.assertFalse(os.path.exists(os.path.join(run, "figures", "states.gif")))

    def test_out_is_a_file(self):
        run = make_synthetic_run(os.path.join(self.tmp, "run"), with_spikes=False)
        path = os.path.join(self.tmp, "file")
        open(path, "w").close()
        self.assert_error(plot(run, "--out", path), "--out", "not a folder")

    def test_help(self):
        proc = plot("--help")
        self.assertEqual(proc.returncode, 0)
        self.assertIn("nefsim plot", proc.stdout)


# ---------------------------------------------------------------------------------------------
# Real folders made by nefsim

FLAGSHIP_WITH_SPIKES = """\
# The flagship (examples/cartpole_spiking_lqr.yaml), 200 neurons, 2 s, with a spikes probe.
seed: 0
dt: 0.001
duration: 2.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}],
            gravity: 9.81, initial_angles: [0.2]}
ensembles:
  - {name: ctrl, n_neurons: 200, dimensions: 1, radius: 15}
connections:
  - {pre: plant, post: ctrl, transform: {lqr: {plant: plant, Q: [1, 1, 1.0e4, 1.0e3], R: 20}}}
  - {pre: ctrl, post: plant, synapse: 0.005}
probes:
  - {name: state, target: plant}
  - {name: force, target: ctrl, synapse: 0.005}
  - {name: ctrl_spikes, target: ctrl.neurons, attr: spikes}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
"""


@unittest.skipUnless(CLI, "set NEFSIM_CLI to the nefsim executable to plot real runs and sweeps")
class RealFolders(FigureChecks):
    @classmethod
    def setUpClass(cls):
        if not os.access(CLI, os.X_OK):
            raise unittest.SkipTest("NEFSIM_CLI=%s is not an executable" % CLI)
        cls.tmp = tempfile.mkdtemp(prefix="nefsim-plot-real-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_model(self, name, model, *args):
        out = os.path.join(self.tmp, name)
        proc = nefsim("run", model, "--out", out, *args)
        self.assertIn("summary.json", os.listdir(out) if os.path.isdir(out) else [],
                      "nefsim run failed:\n" + proc.stdout + proc.stderr)
        return out

    def sweep(self, name, spec_text, sweep_json=None):
        spec = os.path.join(self.tmp, name + ".yaml")
        with open(spec, "w") as f:
            f.write(spec_text)
        out = os.path.join(self.tmp, name)
        proc = nefsim("sweep", spec, "--jobs", "1", "--out", out)
        self.assertTrue(os.path.isfile(os.path.join(out, "results.csv")),
                        "nefsim sweep failed:\n" + proc.stdout + proc.stderr)
        if sweep_json is not None:
            sweep_json.setdefault("spec", spec)
            with open(os.path.join(out, "sweep.json"), "w") as f:
                json.dump(sweep_json, f)
        return out

    def test_flagship_with_spikes(self):
        model = os.path.join(self.tmp, "flagship_spikes.yaml")
        with open(model, "w") as f:
            f.write(FLAGSHIP_WITH_SPIKES)
        run = self.run_model("flagship", model)
        proc = plot(run)
        self.assert_ok(proc)
        self.assert_figures(os.path.join(run, "figures"),
                            ["states", "control_ctrl_spikes", "tuning_ctrl", "phase"])
        self.assert_says(proc, "note: control_ctrl_spikes: 64 of 200 neurons of ctrl shown")

    def test_through_the_nefsim_command(self):
        """`nefsim plot` finds the package beside the executable and hands over to it: the
        shipped flagship, as the Quick start runs it, gets its figures."""
        run = self.run_model("via_cli", os.path.join(EXAMPLES, "cartpole_spiking_lqr.yaml"), "--duration", "2")
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "NEFSIM_PLOT_PATH")}
        proc = subprocess.run([CLI, "plot", run, "--out", os.path.join(run, "figs")], capture_output=True,
                              text=True, env=env, timeout=120)
        self.assert_ok(proc)
        self.assert_figures(os.path.join(run, "figs"), ["states", "control_ctrl_spikes", "tuning_ctrl", "phase"])
        bad = subprocess.run([CLI, "plot", os.path.join(self.tmp, "no_such_run")], capture_output=True,
                             text=True, env=env, timeout=120)
        self.assertEqual(bad.returncode, 2)
        self.assertIn("nefsim plot: error:", bad.stderr)

    def test_a_folder_that_mixes_runs_is_refused(self):
        """summary.json lists the files its run wrote (size and CRC-32), and is written last: a
        probe file from another run, or one cut short, is refused; a file another run left
        that this run did not write is not drawn."""
        model = os.path.join(EXAMPLES, "cartpole_spiking_lqr.yaml")
        mixed = self.run_model("mixed", model, "--duration", "1")
        other = self.run_model("other", model, "--duration", "0.5")
        shutil.copy(os.path.join(other, "probes", "state.csv"), os.path.join(mixed, "probes", "state.csv"))
        self.assert_error(plot(mixed), "state.csv", "the folder mixes two runs")
        cut = self.run_model("cut", model, "--duration", "1")
        force = os.path.join(cut, "probes", "force.csv")
        with open(force, "r+") as f:
            f.truncate(os.path.getsize(force) // 2)
        self.assert_error(plot(cut), "force.csv", "cut short")
        stale = self.run_model("stale", model, "--duration", "1")
        nefsim("run", model, "--duration", "0.5", "--summary-only", "--out", stale)
        proc = plot(stale)
        self.assert_ok(proc)
        self.assert_says(proc, "skipped states: missing probe file")

    def test_run_without_spikes_probe(self):
        # The flagship's probes without its spikes probe (if it has one).
        run = self.run_model("nospikes", os.path.join(EXAMPLES, "cartpole_spiking_lqr.yaml"),
                             "--duration", "2", "--set",
                             "probes=[{name: state, target: plant}, "
                             "{name: force, target: ctrl, synapse: 0.005}]")
        proc = plot(run)
        self.assert_ok(proc)
        self.assert_figures(os.path.join(run, "figures"), ["states", "control", "tuning_ctrl", "phase"])
        self.assert_says(proc, "skipped spike raster: no spikes probe")

    def test_learning_run(self):
        run = self.run_model("pes", os.path.join(EXAMPLES, "learn_communication_channel.yaml"),
                             "--duration", "2")
        proc = plot(run)
        self.assert_ok(proc)
        self.assert_figures(os.path.join(run, "figures"),
                            ["tuning_pre", "tuning_post", "weights_weights", "signals"])
        self.assert_says(proc, "skipped states: no plant", "skipped phase: no plant")

    def test_double_pendulum(self):
        run = self.run_model("dp", os.path.join(EXAMPLES, "double_pendulum_spiking_lqr.yaml"),
                             "--duration", "2")
        proc = plot(run)
        self.assert_ok(proc)
        self.assert_figures(os.path.join(run, "figures"), ["states", "control", "tuning_ctrl", "phase"])

    def test_run_without_plant(self):
        run = self.run_model("channel", os.path.join(EXAMPLES, "communication_channel.yaml"),
                             "--duration", "1")
        proc = plot(run, "--out", os.path.join(self.tmp, "channel_figures"))
        self.assert_ok(proc)
        self.assert_figures(os.path.join(self.tmp, "channel_figures"),
                            ["control_a_spikes", "tuning_a", "tuning_b", "signals"])
        self.assert_says(proc, "skipped states: no plant", "skipped phase: no plant",
                         "skipped control force: no metric names a control probe")

    def test_small_sweep_with_paper_table(self):
        paper = write_paper_csv(os.path.join(self.tmp, "tab_small.csv"))
        model = os.path.join(EXAMPLES, "cartpole_spiking_lqr.yaml")
        out = self.sweep("sweep_small", "model: %s\naxes:\n  ensembles.ctrl.n_neurons: [2, 16, 64]\n"
                         "seeds: [0]\nduration: 2\n" % model,
                         {"axes": ["ensembles.ctrl.n_neurons"], "metrics": ["theta"],
                          "paper_tables": [{"file": paper, "key": "n_neurons",
                                            "axis": "ensembles.ctrl.n_neurons"}]})
        proc = plot(out)
        self.assert_ok(proc)
        self.assert_figures(os.path.join(out, "figures"), ["metrics_ctrl_n_neurons", "cpu_ctrl_n_neurons"])
        self.assert_says(proc, "note: metrics_ctrl_n_neurons: the paper's values from tab_small.csv")

    def test_loihi_sweep(self):
        model = os.path.join(EXAMPLES, "cartpole_spiking_lqr.yaml")
        out = self.sweep("sweep_loihi", "model: %s\naxes:\n  ensembles.ctrl.n_neurons: [16, 32]\n"
                         "seeds: [0]\nbackends: [loihi]\nduration: 1\n" % model)
        proc = plot(out)
        self.assert_ok(proc)
        self.assert_figures(os.path.join(out, "figures"),
                            ["metrics_ctrl_n_neurons", "cpu_ctrl_n_neurons", "loihi_ctrl_n_neurons"])


if __name__ == "__main__":
    unittest.main()
