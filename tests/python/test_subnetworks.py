"""Subnetworks and ensemble arrays from Python: the same objects, and so the same numbers, as
the model files' `networks` and `ensemble_array` forms (docs/model-files.md)."""
import nefsim  # noqa: I001  (before numpy, as in test_nefsim.py)
import os

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def channel(n_neurons=100):
    """examples/subnetworks/channel.yaml."""
    sub = nefsim.Network()
    inp = sub.node("in", size_in=1)
    a = sub.ensemble("a", n_neurons, 1)
    sub.connect(inp, a, synapse=None)
    sub.probe("a", a, synapse=0.01)
    return sub


def test_included_networks_give_the_model_files_numbers():
    """examples/subnetworks/chain.yaml (with a constant input), built in Python."""
    net = nefsim.Network(seed=1)
    net.include("left", channel())
    net.include("right", channel(200))  # the file's set: {ensembles.a.n_neurons: 200}
    stim = net.node("stim", output=0.5)
    net.connect(stim, net["left.in"], synapse=0.005)
    net.connect(net["left.a"], net["right.in"], synapse=0.005)
    net.probe("out", net["right.a"], synapse=0.01)
    assert net["right.a"].n_neurons == 200
    ours = nefsim.run(net, duration=0.5)
    chain = os.path.join(ROOT, "examples", "subnetworks", "chain.yaml")
    theirs = nefsim.run(nefsim.load(chain, set={"nodes.stim.output": 0.5}), duration=0.5)
    for probe in ("out", "left.a", "right.a"):
        np.testing.assert_array_equal(ours.probe(probe), theirs.probe(probe))


def test_ensemble_array_matches_its_model_file():
    net = nefsim.Network(seed=1)
    stim = net.node("stim", output=[0.5, -0.3, 0.8, 0.1])
    ea = net.ensemble_array("ea", 4, 50, 1, max_rates=nefsim.Uniform(100, 200))
    net.connect(stim, ea.input)
    net.probe("out", ea.output, synapse=0.01)
    net.probe("spikes_0", ea.ensembles[0].neurons)
    assert [e.name for e in ea.ensembles] == ["ea.0", "ea.1", "ea.2", "ea.3"]
    ours = nefsim.run(net, duration=1.0)
    theirs = nefsim.run(nefsim.load(os.path.join(ROOT, "examples", "ensemble_array.yaml")))
    for probe in ("out", "spikes_0"):
        np.testing.assert_array_equal(ours.probe(probe), theirs.probe(probe))


def test_include_and_lookup_errors():
    net = nefsim.Network()
    net.include("c", channel())
    with pytest.raises(nefsim.ValidationError, match="already exists"):
        net.include("c", channel())
    with pytest.raises(KeyError, match="no ensemble or node 'c.b'"):
        net["c.b"]
    with pytest.raises(nefsim.ValidationError, match="n_ensembles"):
        net.ensemble_array("ea", 0, 10)
    with pytest.raises(nefsim.ValidationError, match="unknown keyword|unexpected"):
        net.ensemble_array("eb", 2, 10, radiuss=2)
    assert "eb.0" not in net.ensembles


def test_random_sparse_cuba_is_its_model_file():
    """examples/cuba.yaml built in Python with nefsim.RandomSparse: the same synapses, so the
    same spikes (0.1 s of it)."""
    net = nefsim.Network(seed=1)
    p = net.ensemble("P", 4000, 1, gain=1, bias=0, neuron=nefsim.NeuronType(
        "membrane_lif", c_mem=0.02, g_leak=1.0, v_leak=-0.049, v_th=-0.050, v_reset=-0.060,
        v_min=-1.0, tau_ref=0.005))
    net.connect(p.neurons[0:3200], p.neurons, name="excitatory", synapse=0.005,
                transform=nefsim.RandomSparse(0.02, 8.1e-6, allow_self=True))
    net.connect(p.neurons[3200:4000], p.neurons, name="inhibitory", synapse=0.010,
                transform=nefsim.RandomSparse(0.02, -9.0e-5, allow_self=True))
    net.probe("spikes", p.neurons, attr="spikes")
    ours = nefsim.run(net, dt=0.0001, duration=0.1)
    theirs = nefsim.run(nefsim.load(os.path.join(ROOT, "examples", "cuba.yaml")), duration=0.1)
    np.testing.assert_array_equal(ours.probe("spikes"), theirs.probe("spikes"))
    with pytest.raises(nefsim.ValidationError, match="probability"):
        nefsim.RandomSparse(1.5, 1.0)
