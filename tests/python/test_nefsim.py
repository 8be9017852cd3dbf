"""The nefsim Python package against the library's other faces: a model file run from Python
gives the numbers `nefsim run` gives, a network built in Python the numbers its YAML twin gives,
Python callables compute what they say, and errors carry the command line's messages.

Run by CTest (Python.Package) with PYTHONPATH at the build tree's python/ folder and
NEFSIM_CLI at the nefsim executable; by hand:
    PYTHONPATH=build/python NEFSIM_CLI=build/bin/nefsim /usr/bin/python3 -m pytest tests/python
"""

import nefsim  # noqa: I001  (before numpy: nefsim chooses OpenBLAS's kernels, as the CLI does)

import csv
import json
import os
import subprocess
import threading

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FLAGSHIP = os.path.join(ROOT, "examples", "cartpole_spiking_lqr.yaml")
CLI = os.environ.get("NEFSIM_CLI", os.path.join(ROOT, "build", "bin", "nefsim"))


def flagship_network():
    """examples/cartpole_spiking_lqr.yaml, value for value, built in Python."""
    net = nefsim.Network(seed=0)
    plant = net.node("plant", "cart_pendulum", cart_mass=1.0,
                     links=[{"mass": 1.0, "length": 2.0}], gravity=9.81, initial_angles=[0.2])
    ctrl = net.ensemble("ctrl", 100, 1, radius=15)
    net.connect(plant, ctrl, transform=nefsim.lqr("plant", Q=[1, 1, 1.0e4, 1.0e3], R=20))
    net.connect(ctrl, plant, synapse=0.005)
    net.probe("state", plant)
    net.probe("force", ctrl, synapse=0.005)
    net.probe("ctrl_spikes", ctrl.neurons, attr="spikes")
    net.metric("theta", "state", index=2, control="force", reference=0.0, band=0.05)
    return net


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return np.array([[float(x) for x in r] for r in rows[1:]])


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "run"
    subprocess.run([CLI, "run", FLAGSHIP, "--out", str(out), "--duration", "2"], check=True,
                   capture_output=True)
    return out


def test_model_file_run_is_the_command_lines(cli_run):
    report = nefsim.run(nefsim.load(FLAGSHIP), duration=2)
    assert report.ok
    with open(cli_run / "summary.json") as f:
        cli = json.load(f)
    assert report.summary["metrics"] == cli["metrics"]
    assert report.summary["ensembles"] == cli["ensembles"]
    state = read_csv(cli_run / "probes" / "state.csv")
    # The CSV's first column is t, written rounded to the step; its values round-trip doubles.
    np.testing.assert_allclose(report.probe_times("state"), state[:, 0], rtol=1e-12)
    np.testing.assert_array_equal(report.probe("state"), state[:, 1:])


def test_network_built_in_python_is_its_model_file():
    from_yaml = nefsim.run(nefsim.load(FLAGSHIP), duration=2)
    from_python = nefsim.run(flagship_network(), duration=2)
    for name in ("state", "force", "ctrl_spikes"):
        np.testing.assert_array_equal(from_python.probe(name), from_yaml.probe(name))
    assert from_python.summary["metrics"] == from_yaml.summary["metrics"]


def test_the_flagship_balances():
    report = nefsim.run(nefsim.load(FLAGSHIP))
    theta = report.summary["metrics"]["theta"]
    assert abs(report.probe("state")[-1, 2]) < 0.01  # upright at the end (rad)
    assert theta["settling_time"] < 10


def test_overrides_as_set_does():
    small = nefsim.load(FLAGSHIP, set={"ensembles.ctrl.n_neurons": 16})
    report = nefsim.run(small, duration=0.1)
    assert report.summary["ensembles"]["ctrl"]["n_neurons"] == 16


def test_a_report_probe_is_a_read_only_view():
    report = nefsim.run(flagship_network(), duration=0.1)
    a, b = report.probe("state"), report.probe("state")
    assert np.shares_memory(a, b)
    assert not a.flags.writeable
    del report  # the arrays keep the report alive
    assert a.shape == (100, 4) and np.isfinite(a).all()


def test_python_time_function_node_and_data():
    calls = []

    def f(t):
        calls.append(t)
        return [np.sin(t), 2 * t]

    net = nefsim.Network(seed=1)
    stim = net.node("stim", output=f)
    assert calls == [0.0]  # called once to learn its size, as Nengo does
    p = net.probe("stim", stim)
    with nefsim.Simulator(net, dt=0.001) as sim:
        sim.run(0.05)
        sim.run_steps(50)
        t = sim.trange()
        np.testing.assert_array_equal(t, 0.001 * np.arange(1, 101))
        np.testing.assert_array_equal(sim.probe_times(p), t)
        np.testing.assert_array_equal(sim.data[p], np.column_stack([np.sin(t), 2 * t]))
        assert sim.n_steps == 100 and sim.time == pytest.approx(0.1)
        np.testing.assert_array_equal(calls[1:], t)  # once a step, at the step's end
    assert sim.closed
    with pytest.raises(nefsim.Error, match="closed"):
        sim.run(0.1)


def test_python_input_function_node_sees_this_steps_input():
    net = nefsim.Network()
    stim = net.node("stim", output=[0.25, -0.5])
    f = net.node("f", output=lambda t, x: x * 3 + t, size_in=2)
    net.connect(stim, f, synapse=None)
    p = net.probe("f", f)
    sim = nefsim.Simulator(net)
    sim.run_steps(10)
    t = sim.trange()[:, None]
    np.testing.assert_array_equal(sim.data[p], np.array([[0.25, -0.5]]) * 3 + t)


def test_python_connection_function_equals_the_named_one():
    def build(function):
        net = nefsim.Network(seed=3)
        stim = net.node("stim", output=lambda t: [np.sin(6 * t)])
        a = net.ensemble("a", 50, 1)
        b = net.node("b", size_in=1)
        net.connect(stim, a)
        net.connect(a, b, function=function)
        net.probe("b", b)
        return nefsim.run(net, duration=0.3).probe("b")

    np.testing.assert_array_equal(build(lambda x: x * x), build("square"))
    np.testing.assert_array_equal(build(nefsim.expr("x[0]^2")), build("square"))


def test_seed_replaces_the_networks():
    net = flagship_network()
    again = nefsim.Network(seed=7)
    del again
    a = nefsim.Simulator(net, seed=7)
    a.run(0.2)
    net.seed = 7
    b = nefsim.Simulator(net)
    b.run(0.2)
    np.testing.assert_array_equal(a.data["force"], b.data["force"])
    net.seed = 8
    c = nefsim.Simulator(net)
    c.run(0.2)
    assert not np.array_equal(a.data["force"], c.data["force"])


def test_built_ensemble_parameters():
    net = nefsim.Network(seed=2)
    e = net.ensemble("e", 20, 2, max_rates=nefsim.Uniform(100, 200),
                     intercepts=nefsim.Uniform(-0.5, 0.5))
    sim = nefsim.Simulator(net)
    built = sim.data[e]
    assert built.encoders.shape == (20, 2)
    np.testing.assert_allclose(np.linalg.norm(built.encoders, axis=1), 1.0)
    assert (built.max_rates >= 100).all() and (built.max_rates < 200).all()
    # A LIF neuron at its max rate: J = gain + bias gives rate = max_rate (Nengo's gain_bias).
    tau_rc, tau_ref = 0.02, 0.002
    J = built.gain + built.bias
    rate = 1.0 / (tau_ref + tau_rc * np.log1p(1.0 / (J - 1.0)))
    np.testing.assert_allclose(rate, built.max_rates, rtol=1e-9)


def test_validation_error_names_object_and_field():
    net = nefsim.Network()
    with pytest.raises(nefsim.ValidationError) as e:
        net.ensemble("e", 0, 1)
    assert isinstance(e.value, ValueError)
    assert str(e.value).startswith("ensemble")
    assert e.value.attr == "n_neurons"
    with pytest.raises(nefsim.ValidationError, match="ensemble 'x'.radiuss: unknown keyword"):
        net.ensemble("x", 10, 1, radiuss=2)
    with pytest.raises(nefsim.ValidationError, match="cart_mass"):
        net.node("cart", "cart_pendulum", cart_mass="heavy", links=[{"mass": 1, "length": 1}])
    with pytest.raises(nefsim.ValidationError, match="unknown parameter"):
        net.node("cart2", "cart_pendulum", wheels=4)


def test_model_file_error_has_its_position(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("seed: 0\nensembles:\n  - {name: a, n_neurons: -3, dimensions: 1}\n")
    with pytest.raises(nefsim.ModelFileError) as e:
        nefsim.load(str(path))
    assert (e.value.file, e.value.line) == (str(path), 3)
    assert str(e.value).startswith(f"{path}:3:")
    cli = subprocess.run([CLI, "run", str(path), "--duration", "1"], capture_output=True,
                         text=True)
    assert cli.stderr.strip() == f"nefsim: error: {e.value}"


def test_a_python_exception_fails_the_run_naming_the_node():
    def bad(t):
        if t > 0.0105:
            raise ValueError("out of range")
        return [t]

    net = nefsim.Network()
    net.probe("n", net.node("n", output=bad))
    with pytest.raises(nefsim.SimulationError, match="node 'n'.*ValueError: out of range"):
        nefsim.Simulator(net).run(0.1)
    report = nefsim.run(net, duration=0.1)
    assert report.status.startswith("failed:")
    assert report.probe("n").shape[0] == 10  # the steps before the failure


def test_wrong_output_size_is_an_error():
    net = nefsim.Network()
    flip = net.node("flip", output=lambda t: [1.0] if t < 0.005 else [1.0, 2.0])
    net.probe("flip", flip)
    with pytest.raises(nefsim.SimulationError, match="returned 2 values, expected 1"):
        nefsim.Simulator(net).run(0.01)


def test_runs_release_the_gil():
    import sys
    import time

    net = nefsim.Network(seed=0)
    stim = net.node("stim", output=[0.5])  # a constant: no Python runs during the run
    a = net.ensemble("a", 2000, 1)
    net.connect(stim, a)
    net.probe("a", a, synapse=0.01)
    sim = nefsim.Simulator(net)
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    thread = threading.Thread(target=spin)
    thread.start()
    try:
        # What the other thread counts in one switch interval, the most it can get in while
        # this one holds the GIL outside the run.
        before = count[0]
        time.sleep(sys.getswitchinterval())
        per_interval = max(count[0] - before, 1)
        before = count[0]
        start = time.perf_counter()
        sim.run(20.0)
        wall = time.perf_counter() - start
        during = count[0] - before
    finally:
        stop.set()
        thread.join()
    intervals = wall / sys.getswitchinterval()
    assert intervals > 20, "the run is too short to tell"
    assert during > 5 * per_interval


def test_loihi_backend_and_map():
    report = nefsim.run(flagship_network(), duration=0.5, backend="loihi")
    assert report.ok
    assert report.summary["backend"] == "loihi"
    assert report.summary["loihi"]["energy_total_uj"] > 0
    m = nefsim.map(flagship_network())
    assert m["cores"] >= 1


def test_sweep(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text(f"model: {FLAGSHIP}\nduration: 0.2\naxes:\n"
                    "  ensembles.ctrl.n_neurons: [2, 8]\nseeds: [0]\n")
    out = tmp_path / "out"
    result = nefsim.sweep(str(spec), str(out), jobs=2, executable=CLI)
    assert (result["finished"], result["failed"]) == (2, 0)
    with open(out / "results.json") as f:
        rows = json.load(f)
    assert [r["ensembles.ctrl.n_neurons"] for r in rows] == [2, 8]
    again = nefsim.sweep(str(spec), str(out), executable=CLI)
    assert again["kept"] == 2


def test_openblas_runs_the_executables_kernels():
    # This module imports nefsim before numpy, so OpenBLAS runs the kernels nefsim chose.
    assert nefsim.blas_kernels_chosen(), nefsim.blas_kernels()
    # The other order shares NumPy's choice; where that differs from nefsim's, it says so.
    code = ("import warnings, numpy\n"
            "with warnings.catch_warnings(record=True) as w:\n"
            "    warnings.simplefilter('always')\n"
            "    import nefsim\n"
            "print(nefsim.blas_kernels_chosen(), len(w))\n")
    out = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out in (["True", "0"], ["False", "1"])


def test_a_failed_call_adds_nothing():
    net = nefsim.Network()
    with pytest.raises(nefsim.ValidationError, match="ensemble 'x'.radius: expected a number"):
        net.ensemble("x", 10, 1, radius="big")
    assert net.ensembles == []
    x = net.ensemble("x", 10, 1)  # the name is still free
    with pytest.raises(nefsim.ValidationError, match="probe 'p'.sample_every"):
        net.probe("p", x, sample_every="often")
    net.probe("p", x)
    with pytest.raises(nefsim.ValidationError, match="solver: expected a nefsim.Solver"):
        net.connect(x, x, solver="lstsq")
    report = nefsim.run(net, duration=0.01)  # no half-made connection or probe in it
    assert report.probes == ["p"]


def test_processes_and_ensemble_noise_are_their_model_files():
    """Nengo's processes as nefsim.NodeModel values, and an ensemble's noise=, give the numbers
    of examples/integrator_white_noise.yaml and of the node output forms in YAML."""
    path = os.path.join(ROOT, "examples", "integrator_white_noise.yaml")
    net = nefsim.Network(seed=1)
    u = net.node("u", nefsim.WhiteNoise(std=0.3))
    x = net.ensemble("x", 200, 1, noise=nefsim.WhiteNoise(size=200, std=0.002))
    net.connect(u, x, transform=0.1, synapse=0.1)
    net.connect(x, x, synapse=0.1)
    net.probe("u", u)
    net.probe("x", x, synapse=0.01)
    net.probe("x_current", x.neurons[0:5], attr="current")
    from_python = nefsim.run(net, duration=2)
    from_yaml = nefsim.run(nefsim.load(path))
    for name in ("u", "x", "x_current"):
        np.testing.assert_array_equal(from_python.probe(name), from_yaml.probe(name))

    net = nefsim.Network()
    p = net.node("p", nefsim.Piecewise({0.05: [1, 0], 0.1: [0, 1]}))
    r = net.node("r", nefsim.PresentInput([[1, 2], [3, 4]], presentation_time=0.01))
    s = net.node("s", nefsim.WhiteSignal(1.0, 5.0, rms=0.3, size=2))
    for node in (p, r, s):
        net.probe(node.name, node)
    report = nefsim.run(net, duration=0.1)
    np.testing.assert_array_equal(report.probe("p")[[48, 49, 99]], [[0, 0], [1, 0], [0, 1]])
    np.testing.assert_array_equal(report.probe("r")[[9, 10]], [[1, 2], [3, 4]])
    assert report.probe("s").shape == (100, 2)
    with pytest.raises(nefsim.ValidationError, match="one value per neuron, 3"):
        net.ensemble("a", 3, 1, noise=nefsim.WhiteNoise(size=2))


def test_a_process_steps_from_python_with_its_step():
    step = nefsim.Piecewise({0.05: 1.0}).stepper(dt=0.01)
    # Nengo's rule: a value from half a step before its time.
    assert [step(t)[0] for t in (0.03, 0.04, 0.05)] == [0.0, 0.0, 1.0]
    a = nefsim.WhiteNoise(size=3).stepper(dt=0.001, seed=4)
    b = nefsim.WhiteNoise(size=3).stepper(dt=0.001, seed=4)
    np.testing.assert_array_equal(a(0.001), b(0.001))
    with pytest.raises(nefsim.ValidationError, match="Nyquist"):
        nefsim.WhiteSignal(1.0, 100.0).stepper(dt=0.01)
