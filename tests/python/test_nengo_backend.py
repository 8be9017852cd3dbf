"""nefsim.nengo.Simulator against nengo.Simulator itself, on the same unchanged nengo.Network:
the same sampled ensembles, decoders equal to Nengo's within rounding, and outputs that agree.
Skipped where Nengo is not importable (CTest puts ../shared/third_party/nengo on PYTHONPATH
when it is there; tests/nengo runs Nengo's own suite)."""

import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import os
import sys

import numpy as np
import pytest

nengo = pytest.importorskip("nengo")
import nefsim.nengo  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
FLAGSHIP = os.path.join(ROOT, "examples", "cartpole_spiking_lqr.yaml")
sys.path.insert(0, os.path.join(ROOT, "examples", "nengo"))
import cartpole_spiking_lqr  # noqa: E402  (the flagship as a nengo.Network)


def channel(seed=3):
    with nengo.Network(seed=seed) as net:
        stim = nengo.Node(lambda t: np.sin(2 * np.pi * t))
        a = nengo.Ensemble(100, 1)
        b = nengo.Ensemble(80, 2, radius=1.5)
        nengo.Connection(stim, a)
        conn = nengo.Connection(a, b, function=lambda x: [x[0], x[0] ** 2])
        p = nengo.Probe(b, synapse=0.02)
    return net, a, b, conn, p


def both(net, seconds, **kw):
    """The network run by nengo.Simulator and by nefsim.nengo.Simulator."""
    with nengo.Simulator(net, progress_bar=False, **kw) as ref:
        ref.run(seconds)
    with nefsim.nengo.Simulator(net, progress_bar=False, **kw) as sim:
        sim.run(seconds)
    return ref, sim


def test_ensembles_are_nengos():
    net, a, b, _, _ = channel()
    with nengo.Simulator(net, progress_bar=False) as ref, nefsim.nengo.Simulator(net) as sim:
        for ens in (a, b):
            for attr in ("gain", "bias", "encoders", "eval_points", "max_rates", "intercepts"):
                np.testing.assert_array_equal(getattr(sim.data[ens], attr),
                                              getattr(ref.data[ens], attr), err_msg=attr)


def test_decoders_are_nengos_within_rounding():
    net, _, _, conn, _ = channel()
    with nengo.Simulator(net, progress_bar=False) as ref, nefsim.nengo.Simulator(net) as sim:
        ours, theirs = sim.data[conn].weights, ref.data[conn].weights
        assert ours.shape == theirs.shape == (2, 100)
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9 * np.abs(theirs).max())


def test_spikes_and_outputs_are_nengos():
    # With Nengo's initial state and its LIF step, the spikes are nengo.Simulator's, spike for
    # spike, through a decoded connection too (decoders equal within rounding); the decoded
    # output then differs by rounding alone.
    net, a, b, _, p = channel()
    with net:
        pa, pb = nengo.Probe(a.neurons), nengo.Probe(b.neurons)
    ref, sim = both(net, 1.0)
    np.testing.assert_array_equal(sim.trange(), ref.trange())
    np.testing.assert_array_equal(sim.data[pa], ref.data[pa])
    np.testing.assert_array_equal(sim.data[pb], ref.data[pb])
    assert sim.data[p].shape == ref.data[p].shape == (1000, 2)
    np.testing.assert_allclose(sim.data[p], ref.data[p], rtol=0, atol=1e-9)


def test_unsupported_names_the_object():
    with nengo.Network() as net:
        a = nengo.Ensemble(10, 1)
        nengo.Connection(a, a, learning_rule_type=nengo.RLS(), label="recursive")
    with pytest.raises(nefsim.nengo.Unsupported, match="recursive.*RLS"):
        nefsim.nengo.Simulator(net)
    assert issubclass(nefsim.nengo.Unsupported, nengo.exceptions.BuildError)


def test_loihi_backend_reports_energy():
    net, _, _, _, p = channel()
    with nefsim.nengo.Simulator(net, backend="loihi") as sim:
        sim.run(0.2)
    assert sim.data[p].shape == (200, 2)
    assert sim.report().summary["loihi"]["energy_total_uj"] > 0


def test_reset_starts_processes_afresh():
    with nengo.Network(seed=1) as net:
        noise = nengo.Node(nengo.processes.WhiteNoise())
        p = nengo.Probe(noise)
    with nefsim.nengo.Simulator(net) as sim:
        sim.run(0.05)
        first = sim.data[p].copy()
        sim.reset()
        sim.run(0.05)
        np.testing.assert_array_equal(sim.data[p], first)
        sim.reset(seed=sim.seed + 1)
        sim.run(0.05)
        assert not np.array_equal(sim.data[p], first)


def test_a_filtered_probe_reads_as_nengos():
    # A probe's synapse is an update in Nengo (its value one step behind the filter's input):
    # on a node's output, where nothing is random, the samples are Nengo's to rounding.
    with nengo.Network(seed=1) as net:
        u = nengo.Node(lambda t: np.sin(10 * t))
        raw, low, alpha = (nengo.Probe(u), nengo.Probe(u, synapse=0.03),
                           nengo.Probe(u, synapse=nengo.Alpha(0.01)))
    ref, sim = both(net, 0.2)
    for p in (raw, low, alpha):
        np.testing.assert_allclose(sim.data[p], ref.data[p], rtol=0, atol=1e-12)


def test_a_seeded_white_signal_is_nengos_and_replayed_in_cpp():
    # A seeded process draws from its own seed, as in nengo.Simulator; a WhiteSignal repeats
    # with its period, so it is stepped through one period at build and replayed in C++.
    with nengo.Network(seed=1) as net:
        u = nengo.Node(nengo.processes.WhiteSignal(period=0.1, high=20, seed=7), size_out=2)
        p = nengo.Probe(u)
    ref, sim = both(net, 0.25)  # two and a half periods
    np.testing.assert_array_equal(sim.data[p], ref.data[p])
    assert "sampled_signal" in repr(sim._translation.names[u])


def test_input_probes_are_nengos():
    # Ensemble.input (what its connections give) and Neurons.input (J = bias + E x + gain w)
    # for constant inputs through no synapse: exact but for rounding.
    with nengo.Network(seed=2) as net:
        x = nengo.Node([0.3, -0.2])
        w = nengo.Node([1.5])
        a = nengo.Ensemble(20, 2, radius=1.3)
        nengo.Connection(x, a, synapse=None)
        nengo.Connection(x[0], a[1], transform=0.5, synapse=None)
        nengo.Connection(w, a.neurons[3:6], transform=np.ones((3, 1)), synapse=None)
        pe, pn = nengo.Probe(a, "input"), nengo.Probe(a.neurons, "input")
    ref, sim = both(net, 0.01)
    np.testing.assert_allclose(sim.data[pe], ref.data[pe], rtol=0, atol=1e-12)
    np.testing.assert_allclose(sim.data[pn], ref.data[pn], rtol=0, atol=1e-9)


@pytest.mark.parametrize("transform", [
    nengo.transforms.Sparse((4, 3), indices=[[0, 0], [1, 2], [3, 1]], init=[0.5, -1.0, 2.0]),
    nengo.transforms.Convolution(2, (3, 1), kernel_size=(2,), strides=(1,), padding="same",
                                 init=np.arange(4.0).reshape(2, 1, 2) - 1.5),
])
def test_sparse_and_convolution_transforms_are_nengos(transform):
    # Into neurons (Nengo applies them only to non-decoded connections); read back through
    # the neurons' input current, whose bias is the only other term.
    with nengo.Network(seed=3) as net:
        x = nengo.Node([0.2, -0.7, 0.4])
        a = nengo.Ensemble(transform.size_out, 1)
        nengo.Connection(x, a.neurons, transform=transform, synapse=None)
        p = nengo.Probe(a.neurons, "input")
    ref, sim = both(net, 0.003)
    np.testing.assert_allclose(sim.data[p], ref.data[p], rtol=0, atol=1e-12)


def test_a_nefsim_plant_balances_in_a_nengo_network_on_both_simulators():
    # examples/nengo/cartpole_spiking_lqr.py: nefsim's cart_pendulum as a Nengo process,
    # native on nefsim.nengo, stepped through the binding on nengo.Simulator; the LQR gains
    # are the model file's (its summary reports them). Both keep the pole up.
    net = cartpole_spiking_lqr.network()
    gains = nefsim.Simulator(nefsim.load(FLAGSHIP)).report().summary["gains"]["plant -> ctrl"]
    transform = next(c.transform.init for c in net.all_connections if c.pre_obj.label == "plant")
    np.testing.assert_allclose(transform, -np.asarray(gains), rtol=1e-12)  # u = -K x
    ref, sim = both(net, 3.0)
    for data in (ref.data[net.state], sim.data[net.state]):
        assert data.shape == (3000, 4)
        assert abs(data[0, 2] - 0.2) < 0.01  # the initial angle
        assert np.abs(data[-500:, 2]).max() < 0.05  # balanced
    # nengo.Simulator's probe reads the plant's output (the state at the step's start), one
    # step behind nefsim's (the state after the step's advance): the same trajectory.
    assert np.abs(ref.data[net.state][1:, 2] - sim.data[net.state][:-1, 2]).max() < 0.02
