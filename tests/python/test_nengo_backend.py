"""nefsim.nengo.Simulator against nengo.Simulator itself, on the same unchanged nengo.Network:
the same sampled ensembles, decoders equal to Nengo's within rounding, and outputs that agree.
Skipped where Nengo is not importable (CTest puts ../shared/third_party/nengo on PYTHONPATH
when it is there; tests/nengo runs Nengo's own suite)."""

import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import numpy as np
import pytest

nengo = pytest.importorskip("nengo")
import nefsim.nengo  # noqa: E402


def channel(seed=3):
    with nengo.Network(seed=seed) as net:
        stim = nengo.Node(lambda t: np.sin(2 * np.pi * t))
        a = nengo.Ensemble(100, 1)
        b = nengo.Ensemble(80, 2, radius=1.5)
        nengo.Connection(stim, a)
        conn = nengo.Connection(a, b, function=lambda x: [x[0], x[0] ** 2])
        p = nengo.Probe(b, synapse=0.02)
    return net, a, b, conn, p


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


def test_outputs_agree():
    net, _, _, _, p = channel()
    with nengo.Simulator(net, progress_bar=False) as ref:
        ref.run(1.0)
    with nefsim.nengo.Simulator(net) as sim:
        sim.run(1.0)
    np.testing.assert_array_equal(sim.trange(), ref.trange())
    assert sim.data[p].shape == ref.data[p].shape == (1000, 2)
    t = ref.trange()
    target = np.column_stack([np.sin(2 * np.pi * t), np.sin(2 * np.pi * t) ** 2])
    late = t > 0.1  # past the filters' rise
    ours = np.sqrt(np.mean((sim.data[p][late] - target[late]) ** 2))
    theirs = np.sqrt(np.mean((ref.data[p][late] - target[late]) ** 2))
    # The initial voltages are nefsim's own draw, so the spikes differ: the errors are alike.
    assert ours < 0.2 and theirs < 0.2  # mostly the filters' lag on a 1 Hz sine
    assert abs(ours - theirs) < 0.03


def test_unsupported_names_the_object():
    with nengo.Network() as net:
        nengo.Ensemble(10, 1, neuron_type=nengo.Izhikevich(), label="izzy")
    with pytest.raises(nefsim.nengo.Unsupported, match="izzy.*Izhikevich"):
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
