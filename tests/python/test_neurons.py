"""nefsim's neuron types and initial neuron state against nengo.Simulator itself on the same
network: ensembles driven by their biases alone (gain 1, no input), started from the same given
state, spike at the same steps. Skipped where Nengo is not importable (CTest puts
../shared/third_party/nengo on PYTHONPATH when it is there)."""

import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import numpy as np
import pytest

nengo = pytest.importorskip("nengo")

STEPS = 300


def nengo_run(neuron_type, bias, **ensemble_args):
    n = len(bias)
    with nengo.Network(seed=0) as net:
        ens = nengo.Ensemble(n, 1, neuron_type=neuron_type, gain=np.ones(n), bias=bias,
                             **ensemble_args)
        p = nengo.Probe(ens.neurons, "output")
    with nengo.Simulator(net, progress_bar=False) as sim:
        sim.run_steps(STEPS)
        return sim.data[p], sim.data[ens]


def nefsim_run(neuron, bias, initial_state):
    n = len(bias)
    net = nefsim.Network(seed=0)
    e = net.ensemble("e", n, 1, neuron=neuron, gain=np.ones(n), bias=bias,
                     initial_state=initial_state)
    p = net.probe("spikes", e.neurons, attr="spikes")
    with nefsim.Simulator(net, dt=0.001) as sim:
        sim.run_steps(STEPS)
        return sim.data[p], sim.data[e]


def test_lif_from_nengos_make_state():
    bias = np.array([1.5, 3.0, 12.0, 6.0, 0.5, 20.0, 2.2, 40.0])
    drawn = nengo.LIF(initial_state={"refractory_time": nengo.dists.Uniform(-0.001, 0.004)})
    state = drawn.make_state(len(bias), rng=np.random.RandomState(7))
    given = {"voltage": state["voltage"], "refractory_time": state["refractory_time"]}
    theirs, _ = nengo_run(nengo.LIF(initial_state=given), bias)
    ours, _ = nefsim_run(nefsim.LIF(), bias, given)
    assert (theirs > 0).sum() > 400
    np.testing.assert_array_equal(ours, theirs)


def test_regular_spiking_tanh_is_nengos():
    bias = np.array([-1.5, -0.2, 0.3, 2.0, 0.0])
    v0 = np.array([0.1, 0.5, 0.9, 0.0, 0.75])
    their_type = nengo.RegularSpiking(nengo.Tanh(tau_ref=0.0025), amplitude=0.5,
                                      initial_state={"voltage": v0})
    theirs, _ = nengo_run(their_type, bias)
    neuron = nefsim.RegularSpiking(nefsim.Tanh(tau_ref=0.0025), amplitude=0.5)
    assert neuron.name == "regular_spiking" and neuron.base.name == "tanh"
    ours, _ = nefsim_run(neuron, bias, {"voltage": v0})
    assert (theirs < 0).any() and (theirs > 0).any()  # negative spikes, as Nengo's
    np.testing.assert_array_equal(ours, theirs)


@pytest.mark.parametrize("params", [{}, {"reset_voltage": -50, "reset_recovery": 2}])
def test_izhikevich_is_nengos(params):
    bias = np.array([-50.0, 5.0, 10.0, 25.0, 3.0])
    given = {"voltage": np.array([0.3, -70.0, -65.0, 10.0, 0.9]),
             "recovery": np.array([0.0, -14.0, 2.0, 0.0, -3.0])}
    theirs, their_ens = nengo_run(nengo.Izhikevich(initial_state=given, **params), bias)
    ours, our_ens = nefsim_run(nefsim.Izhikevich(**params), bias, given)
    np.testing.assert_array_equal(ours, theirs)
    # Given gain and bias, the max rates and intercepts are Nengo's numerical inverse.
    np.testing.assert_array_equal(our_ens.max_rates, their_ens.max_rates)
    np.testing.assert_array_equal(our_ens.intercepts, their_ens.intercepts)


def test_izhikevich_gain_bias_is_nengos():
    max_rates, intercepts = np.array([120.0, 200.0, 310.0]), np.array([-0.6, 0.0, 0.7])
    with nengo.Network(seed=0) as net:
        ens = nengo.Ensemble(3, 1, neuron_type=nengo.Izhikevich(), max_rates=max_rates,
                             intercepts=intercepts)
    with nengo.Simulator(net, progress_bar=False) as sim:
        theirs = sim.data[ens]
    ours_net = nefsim.Network(seed=0)
    e = ours_net.ensemble("e", 3, 1, neuron=nefsim.Izhikevich(), max_rates=max_rates,
                          intercepts=intercepts)
    with nefsim.Simulator(ours_net) as ours_sim:
        ours = ours_sim.data[e]
    np.testing.assert_array_equal(ours.gain, theirs.gain)
    np.testing.assert_array_equal(ours.bias, theirs.bias)


def test_initial_state_errors_name_ensemble_and_field():
    net = nefsim.Network()
    net.ensemble("e", 3, 1, initial_state={"voltag": np.zeros(3)})
    with pytest.raises(nefsim.Error, match=r"ensemble 'e': initial_state: unknown state variable "
                                           r"'voltag'; lif has voltage, refractory_time"):
        nefsim.Simulator(net)
    net = nefsim.Network()
    net.ensemble("e", 3, 1, initial_state={"voltage": np.zeros(2)})
    with pytest.raises(nefsim.Error, match=r"ensemble 'e': initial_state.voltage: explicit values "
                                           r"have shape 2x1, expected 3x1"):
        nefsim.Simulator(net)
    with pytest.raises(nefsim.ValidationError, match="initial_state"):
        nefsim.Network().ensemble("e", 3, 1, initial_state=[0.1, 0.2, 0.3])
    with pytest.raises(nefsim.ValidationError, match="spiking type"):
        nefsim.RegularSpiking(nefsim.LIF())
    with pytest.raises(nefsim.ValidationError, match="needs a base"):
        nefsim.NeuronType("poisson_spiking")


def test_initial_state_distribution_is_sampled():
    net = nefsim.Network(seed=3)
    e = net.ensemble("e", 50, 1, neuron=nefsim.SpikingRectifiedLinear(),
                     gain=np.ones(50), bias=np.zeros(50),
                     initial_state={"voltage": nefsim.Uniform(0.9, 1.0)})
    p = net.probe("v", e.neurons, attr="voltage")
    with nefsim.Simulator(net) as sim:
        sim.run_steps(1)
        v = sim.data[p][0]
    assert ((v >= 0.9) & (v < 1.0)).all()  # no input: the sampled voltages, unchanged
    assert len(np.unique(v)) == 50
