"""nefsim's synapses against Nengo's: a node's output run through each synapse by nefsim equals
Nengo's own ``synapse.filt`` of the same values one step later (nefsim, as Nengo's simulator,
reads a synapse's output in the step after it is computed), and a loop through Lowpass(0) runs
as nengo.Simulator runs it. Skipped where Nengo is not importable."""

import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import numpy as np
import pytest

nengo = pytest.importorskip("nengo")

DT = 0.001
STEPS = 300


def signal(t):
    # Smooth, with a jump every 37 steps, so the filters' transients are exercised.
    return np.sin(23 * t) + 0.5 * np.cos(71 * t) + (np.round(t / DT) % 37 == 0)


def through_nefsim(synapse, steps=STEPS):
    net = nefsim.Network()
    stim = net.node("stim", output=lambda t: [signal(t)])
    out = net.node("out", size_in=1)
    net.connect(stim, out, synapse=synapse)
    p = net.probe("out", out)
    with nefsim.Simulator(net, dt=DT) as sim:
        sim.run_steps(steps)
        return sim.data[p][:, 0]


def nengo_filt_one_step_late(synapse, steps=STEPS):
    x = signal(DT * np.arange(1, steps + 1))  # the node's values, at the steps' ends
    y = synapse.filt(x, dt=DT, y0=0)
    return np.concatenate([[0.0], y[:-1]])


CASES = [
    (nefsim.Lowpass(0.005), nengo.Lowpass(0.005), 1e-13),
    (nefsim.Lowpass(0.0), nengo.Lowpass(0.0), 0),
    (nefsim.Alpha(0.01), nengo.Alpha(0.01), 1e-13),
    (nefsim.Alpha(0.0), nengo.Alpha(0.0), 0),
    (nefsim.LinearFilter([1], [0.005, 1]), nengo.LinearFilter([1], [0.005, 1]), 1e-13),
    (nefsim.LinearFilter([1], [1 / 251.3**2, 0.6 / 251.3, 1]),
     nengo.LinearFilter([1], [1 / 251.3**2, 0.6 / 251.3, 1]), 1e-12),
    (nefsim.LinearFilter([1], np.polymul([0.002, 1], [0.005**2, 0.01, 1])),
     nengo.LinearFilter([1], np.polymul([0.002, 1], [0.005**2, 0.01, 1])), 1e-12),
    (nefsim.LinearFilter([0.01, 0], [0.01, 1]), nengo.LinearFilter([0.01, 0], [0.01, 1]), 1e-12),
    (nefsim.LinearFilter([0.1], [1, -0.9], analog=False),
     nengo.LinearFilter([0.1], [1, -0.9], analog=False), 1e-13),
    (nefsim.LinearFilter([1, 0.5, 0], [1, -0.5, 0.06], analog=False),
     nengo.LinearFilter([1, 0.5, 0], [1, -0.5, 0.06], analog=False), 1e-13),
    (nefsim.Triangle(0.02), nengo.Triangle(0.02), 1e-13),
    (nefsim.Triangle(0.0), nengo.Triangle(0.0), 1e-14),
]


@pytest.mark.parametrize("ours, theirs, atol", CASES, ids=[repr(c[0]) for c in CASES])
def test_node_through_synapse_is_nengos_filt_a_step_late(ours, theirs, atol):
    got = through_nefsim(ours)
    expected = nengo_filt_one_step_late(theirs)
    assert got[0] == 0.0  # nothing is visible in the first step
    np.testing.assert_allclose(got, expected, rtol=0, atol=atol)
    assert np.abs(expected).max() > 0.1  # the comparison saw a signal


def test_lowpass_zero_loop_is_nengos():
    # out = stim + out through Lowpass(0): a one-step delay, no algebraic loop, in both.
    with nengo.Network() as model:
        stim = nengo.Node(lambda t: np.sin(10 * t))
        out = nengo.Node(size_in=1)
        nengo.Connection(stim, out, synapse=None)
        nengo.Connection(out, out, synapse=nengo.Lowpass(0))
        p = nengo.Probe(out)
    with nengo.Simulator(model, dt=DT, progress_bar=False) as ref:
        ref.run_steps(100)

    net = nefsim.Network()
    s = net.node("stim", output=lambda t: [np.sin(10 * t)])
    o = net.node("out", size_in=1)
    net.connect(s, o, synapse=None)
    net.connect(o, o, synapse=nefsim.Lowpass(0.0))
    q = net.probe("out", o)
    with nefsim.Simulator(net, dt=DT) as sim:
        sim.run_steps(100)
        np.testing.assert_allclose(sim.data[q], ref.data[p], rtol=0, atol=1e-13)

    # Without a synapse the same loop is refused.
    net.connect(o, o, synapse=None)
    with pytest.raises(nefsim.BuildError, match="algebraic loop"):
        nefsim.Simulator(net, dt=DT)


def test_python_api():
    lf = nefsim.LinearFilter([1], [0.005, 1])
    assert repr(lf) == "LinearFilter([1], [0.005, 1])"
    assert lf.kind == "linear_filter" and lf.num == [1] and lf.den == [0.005, 1] and lf.analog
    assert lf == nefsim.LinearFilter(np.array([1.0]), (0.005, 1.0))
    assert lf != nefsim.Lowpass(0.005)
    assert lf.discretize(DT) == nefsim.Lowpass(0.005).discretize(DT)  # bit for bit
    d = nefsim.LinearFilter([0.1], [1, -0.9], analog=False)
    assert repr(d) == "LinearFilter([0.1], [1, -0.9], analog=False)" and not d.analog
    assert d.discretize(0.5) == ([0.9], [0.1])
    tri = nefsim.Triangle(0.003)
    assert repr(tri) == "Triangle(0.003)" and tri.kind == "triangle" and tri.t == 0.003
    assert tri.num is None
    np.testing.assert_allclose(tri.discretize(DT)[1], [0.4, 0.3, 0.2, 0.1], rtol=1e-15)
    assert repr(nefsim.Lowpass(0.0)) == "Lowpass(0)"
    assert nefsim.Lowpass(0.0).discretize(DT) == ([], [1.0])
    assert nefsim.Alpha(0.01).den == [0.01**2, 0.02, 1.0]
    assert nefsim.Lowpass(0.01).t is None

    with pytest.raises(nefsim.ValidationError, match=r"synapse\.den: its leading coefficient"):
        nefsim.LinearFilter([1], [0, 1])
    with pytest.raises(nefsim.ValidationError, match=r"synapse\.num: has 3 coefficients"):
        nefsim.LinearFilter([1, 2, 3], [1, 1])
    with pytest.raises(nefsim.ValidationError, match=r"synapse\.den: must have at least one"):
        nefsim.LinearFilter([1], [])
    with pytest.raises(nefsim.ValidationError, match=r"synapse\.den: must be finite"):
        nefsim.LinearFilter([1], [1, np.nan])
    with pytest.raises(nefsim.ValidationError, match=r"synapse\.t: must be >= 0"):
        nefsim.Triangle(-1)
    with pytest.raises(nefsim.ValidationError, match=r"synapse\.tau: must be >= 0"):
        nefsim.Lowpass(-0.1)

    # A number is a Lowpass, 0 included, as Nengo's synapse=0 is Lowpass(0): a loop through it
    # runs.
    net = nefsim.Network()
    a = net.node("a", output=[1.0])
    b = net.node("b", size_in=1)
    net.connect(a, b, synapse=None)
    net.connect(b, b, synapse=0)
    p = net.probe("b", b)
    with nefsim.Simulator(net, dt=DT) as sim:
        sim.run_steps(5)
        np.testing.assert_array_equal(sim.data[p][:, 0], [1, 2, 3, 4, 5])
