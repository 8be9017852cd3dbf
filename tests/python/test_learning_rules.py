"""nefsim's learning rules (PES on decoded and neuron connections, BCM, Oja) against
nengo.Simulator itself: the same tiny network built in both, with rate neurons and explicit
gains, biases and encoders (so the activities are the same numbers), and the learned weights
compared step by step. Skipped where Nengo is not importable (CTest puts
../shared/third_party/nengo on PYTHONPATH when it is there)."""

import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import numpy as np
import pytest

nengo = pytest.importorskip("nengo")

STEPS = 300
DT = 0.001


def stim(t):
    return [0.8 * np.sin(2 * np.pi * 3 * t)]


def error(t):
    return [np.cos(2 * np.pi * 5 * t) + 0.3, 0.5 * np.sin(2 * np.pi * 2 * t)]


def params(n, d, seed):
    rng = np.random.RandomState(seed)
    enc = rng.normal(size=(n, d))
    enc /= np.linalg.norm(enc, axis=1, keepdims=True)
    gain = rng.uniform(1.0, 3.0, size=n)
    bias = rng.uniform(0.5, 2.5, size=n)
    return enc, gain, bias


A = params(6, 1, 1)
B = params(5, 2, 2)


def synapse(tau):
    return None if tau is None else nengo.Lowpass(tau)


def nengo_run(connect, rule, error_size=None):
    """`connect(a, b)` makes the learning connection's ends and transform in Nengo."""
    with nengo.Network(seed=0) as net:
        x = nengo.Node(stim)
        y = nengo.Node(lambda t: [0.5, -0.4])
        a = nengo.Ensemble(6, 1, neuron_type=nengo.LIFRate(), encoders=A[0], gain=A[1],
                           bias=A[2])
        b = nengo.Ensemble(5, 2, neuron_type=nengo.LIFRate(), encoders=B[0], gain=B[1],
                           bias=B[2])
        nengo.Connection(x, a, synapse=None)
        nengo.Connection(y, b, synapse=None)
        pre, post, kw = connect(a, b)
        c = nengo.Connection(pre, post, learning_rule_type=rule, **kw)
        if error_size:
            e = nengo.Node(lambda t: error(t)[:error_size])
            nengo.Connection(e, c.learning_rule, synapse=None)
        p = nengo.Probe(c, "weights")
    with nengo.Simulator(net, dt=DT, progress_bar=False) as sim:
        sim.run_steps(STEPS)
    return sim.data[p]


def nefsim_run(connect, rule, error_size=None, error_transform=1.0):
    net = nefsim.Network(seed=0)
    x = net.node("x", output=stim)
    y = net.node("y", output=[0.5, -0.4])
    rate = nefsim.NeuronType("lif_rate")
    a = net.ensemble("a", 6, 1, neuron=rate, encoders=A[0], gain=A[1], bias=A[2])
    b = net.ensemble("b", 5, 2, neuron=rate, encoders=B[0], gain=B[1], bias=B[2])
    net.connect(x, a, synapse=None)
    net.connect(y, b, synapse=None)
    pre, post, kw = connect(a, b)
    c = net.connect(pre, post, name="learned", learning_rule=rule, **kw)
    if error_size:
        e = net.node("e", output=lambda t: error(t)[:error_size])
        net.connect(e, c.learning_rule, transform=error_transform, synapse=None)
    p = net.probe("w", c)
    with nefsim.Simulator(net, dt=DT) as sim:
        sim.run_steps(STEPS)
        return sim.data[p]


def assert_same(ours, theirs):
    theirs = theirs.reshape(theirs.shape[0], -1)
    assert ours.shape == theirs.shape
    change = np.abs(theirs - theirs[0]).max()
    assert change > 1e-4 * max(1.0, np.abs(theirs).max())  # it learned something
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9 * np.abs(theirs).max())


W_NEURONS = np.random.RandomState(5).uniform(-0.02, 0.02, size=(5, 6))
W_SLICE = np.random.RandomState(6).uniform(-0.2, 0.2, size=(3, 4))


@pytest.mark.parametrize("tau", [0.01, None])
def test_pes_decoded_is_nengos(tau):
    def theirs(a, b):
        return a, b[0], dict(function=lambda x: [0.0])

    def ours(a, b):
        return a, b[0], dict(function="zero")

    assert_same(nefsim_run(ours, nefsim.PES(1e-3, pre_synapse=tau), 1),
                nengo_run(theirs, nengo.PES(1e-3, pre_synapse=synapse(tau)), 1))


@pytest.mark.parametrize("tau", [0.01, None])
def test_pes_from_neurons_into_an_ensemble_is_nengos(tau):
    def ends(a, b):
        return a.neurons[1:5], b, dict(transform=W_SLICE[:2])

    assert_same(nefsim_run(ends, nefsim.PES(1e-3, pre_synapse=tau), 2),
                nengo_run(ends, nengo.PES(1e-3, pre_synapse=synapse(tau)), 2))


def test_pes_from_neurons_into_neurons_is_nengos():
    def ends(a, b):
        return a.neurons[1:5], b.neurons[1:4], dict(transform=W_SLICE)

    # Nengo encodes the 2-D error by the post slice's scaled encoders; nefsim takes it per
    # neuron, so the error connection encodes it.
    encode = (B[0] * B[1][:, None])[1:4]
    assert_same(nefsim_run(ends, nefsim.PES(1e-3), 2, encode), nengo_run(ends, nengo.PES(1e-3), 2))


def neurons(a, b):
    return a.neurons, b.neurons, dict(transform=W_NEURONS)


@pytest.mark.parametrize("pre,post,theta", [(0.005, "default", 0.05), (None, None, 0.02),
                                            (0.01, 0.002, 1.0)])
def test_bcm_is_nengos(pre, post, theta):
    kw = dict(learning_rate=1e-7, pre_synapse=pre, theta_synapse=theta)
    kn = dict(learning_rate=1e-7, pre_synapse=synapse(pre), theta_synapse=nengo.Lowpass(theta))
    if post != "default":
        kw["post_synapse"], kn["post_synapse"] = post, synapse(post)
    assert_same(nefsim_run(neurons, nefsim.BCM(**kw)), nengo_run(neurons, nengo.BCM(**kn)))


@pytest.mark.parametrize("pre,post,beta", [(0.005, "default", 1.0), (None, None, 0.5),
                                           (0.01, 0.002, 2.0)])
def test_oja_is_nengos(pre, post, beta):
    kw = dict(learning_rate=1e-6, pre_synapse=pre, beta=beta)
    kn = dict(learning_rate=1e-6, pre_synapse=synapse(pre), beta=beta)
    if post != "default":
        kw["post_synapse"], kn["post_synapse"] = post, synapse(post)
    assert_same(nefsim_run(neurons, nefsim.Oja(**kw)), nengo_run(neurons, nengo.Oja(**kn)))


def test_rules_have_nengos_defaults():
    for ours, theirs in [(nefsim.PES(), nengo.PES()), (nefsim.BCM(), nengo.BCM()),
                         (nefsim.Oja(), nengo.Oja())]:
        assert ours.learning_rate == theirs.learning_rate
        for attr in ("pre_synapse", "post_synapse", "theta_synapse"):
            if hasattr(theirs, attr):
                assert getattr(ours, attr).tau == getattr(theirs, attr).tau, attr
    assert nefsim.Oja().beta == nengo.Oja().beta
    assert nefsim.BCM(pre_synapse=0.02).post_synapse == nefsim.Lowpass(0.02)
    assert nefsim.BCM(post_synapse=None).post_synapse == nefsim.BCM(pre_synapse=None).pre_synapse


def test_bad_rules_and_ends_name_the_connection_and_field():
    with pytest.raises(nefsim.ValidationError, match=r"bcm\.learning_rate: must be >= 0"):
        nefsim.BCM(learning_rate=-1)
    with pytest.raises(nefsim.ValidationError, match=r"oja\.beta: must be >= 0"):
        nefsim.Oja(beta=-0.5)
    net = nefsim.Network()
    a = net.ensemble("a", 5, 1)
    b = net.ensemble("b", 4, 1)
    with pytest.raises(nefsim.ValidationError,
                       match=r"connection 'a -> b.neurons'.learning_rule: BCM learns "
                             r"neuron-to-neuron weights, so pre must be an ensemble's neurons"):
        net.connect(a, b.neurons, learning_rule=nefsim.BCM())
    with pytest.raises(nefsim.ValidationError, match=r"learning_rule: expected a nefsim.PES"):
        net.connect(a.neurons, b.neurons, learning_rule="oja")
    c = net.connect(a.neurons, b.neurons, transform=np.zeros((4, 5)), name="c",
                    learning_rule=nefsim.Oja())
    net.connect(net.node("s", output=1.0), c.learning_rule)
    with pytest.raises(nefsim.BuildError, match="learns with Oja, which takes no error"):
        nefsim.Simulator(net)


def test_weights_probe_of_a_neuron_slice_is_post_by_slice():
    net = nefsim.Network(seed=1)
    a = net.ensemble("a", 8, 1)
    b = net.ensemble("b", 6, 1)
    c = net.connect(a.neurons[2:7], b.neurons[0:3], transform=np.full((3, 5), 0.01), name="c",
                    learning_rule=nefsim.BCM(1e-9))
    p = net.probe("w", c)
    with nefsim.Simulator(net) as sim:
        sim.run_steps(3)
        assert sim.data[p].shape == (3, 15)
        np.testing.assert_array_equal(sim.data[p][0], np.full(15, 0.01))


def voja_input(t):
    return [0.6 * np.sin(2 * np.pi * 3 * t), 0.5 * np.cos(2 * np.pi * 2 * t)]


@pytest.mark.parametrize("tau,signal", [(0.005, False), (None, True), (0.02, True)])
def test_voja_is_nengos(tau, signal):
    def learning_signal(t):
        return [np.sin(2 * np.pi * 4 * t) - 0.5]

    with nengo.Network(seed=0) as net:
        x = nengo.Node(voja_input)
        b = nengo.Ensemble(5, 2, radius=1.5, neuron_type=nengo.LIFRate(), encoders=B[0],
                           gain=B[1], bias=B[2])
        c = nengo.Connection(x, b, learning_rule_type=nengo.Voja(2e-3, post_synapse=synapse(tau)))
        if signal:
            nengo.Connection(nengo.Node(learning_signal), c.learning_rule, synapse=None)
        p = nengo.Probe(c.learning_rule, "scaled_encoders")
    with nengo.Simulator(net, dt=DT, progress_bar=False) as sim:
        sim.run_steps(STEPS)
    theirs = sim.data[p]

    ours_net = nefsim.Network(seed=0)
    x = ours_net.node("x", output=voja_input)
    b = ours_net.ensemble("b", 5, 2, radius=1.5, neuron=nefsim.NeuronType("lif_rate"),
                          encoders=B[0], gain=B[1], bias=B[2])
    c = ours_net.connect(x, b, name="c", learning_rule=nefsim.Voja(2e-3, post_synapse=tau))
    if signal:
        ours_net.connect(ours_net.node("s", output=learning_signal), c.learning_rule,
                         synapse=None)
    q = ours_net.probe("e", c)
    with nefsim.Simulator(ours_net, dt=DT) as ours:
        ours.run_steps(STEPS)
        assert_same(ours.data[q], theirs)
    assert theirs.shape == (STEPS, 5, 2)


def test_voja_defaults_and_ends():
    assert nefsim.Voja().learning_rate == nengo.Voja().learning_rate
    assert nefsim.Voja().post_synapse.tau == nengo.Voja().post_synapse.tau
    net = nefsim.Network()
    a = net.ensemble("a", 5, 1)
    b = net.ensemble("b", 4, 1)
    with pytest.raises(nefsim.ValidationError,
                       match=r"Voja learns the post ensemble's encoders, so post must be an "
                             r"ensemble \(got 'b.neurons'\)"):
        net.connect(a, b.neurons, learning_rule=nefsim.Voja())
