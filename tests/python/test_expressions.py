"""nefsim.expr: an expression where a function or a node output is taken, computing what its
text says (against NumPy) and naming the character of a mistake (test_nefsim.py checks that a
connection's expression decodes as the named function it equals).

Run by CTest (Python.Package); by hand:
    PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python/test_expressions.py
"""

import nefsim  # noqa: I001  (before numpy: nefsim chooses OpenBLAS's kernels, as the CLI does)

import numpy as np
import pytest


def test_node_expression_of_time_and_input():
    net = nefsim.Network()
    stim = net.node("stim", output=[0.25, -0.5])
    f = net.node("f", output=nefsim.expr("0.5 * sin(2 * pi * t) + x[0] * x[1], -x[1]"), size_in=2)
    g = net.node("g", output=nefsim.expr("t^2"))
    net.connect(stim, f, synapse=None)
    pf, pg = net.probe("f", f), net.probe("g", g)
    sim = nefsim.Simulator(net)
    sim.run_steps(20)
    t = sim.trange()
    np.testing.assert_allclose(sim.data[pf][:, 0], 0.5 * np.sin(2 * np.pi * t) + 0.25 * -0.5,
                               rtol=0, atol=1e-15)
    np.testing.assert_array_equal(sim.data[pf][:, 1], np.full(20, 0.5))
    np.testing.assert_allclose(sim.data[pg][:, 0], t**2, rtol=1e-15)


def test_expression_errors_name_the_character():
    net = nefsim.Network()
    with pytest.raises(nefsim.ValidationError, match=r"unknown variable 'y'.*character 8 of"):
        net.node("f", output=nefsim.expr("x[0] + y"), size_in=1)
    with pytest.raises(nefsim.ValidationError, match=r"no input \(size_in 0\)"):
        net.node("g", output=nefsim.expr("sin(t) + x[0]"))
    with pytest.raises(nefsim.ValidationError, match="size_out"):
        net.node("h", output=nefsim.expr("x[0], x[0]"), size_in=1, size_out=1)
    a, b = net.node("a", output=[1.0]), net.node("b", size_in=1)
    with pytest.raises(nefsim.ValidationError, match=r"unknown variable 't'"):
        net.connect(a, b, function=nefsim.expr("t * x[0]"))
    assert repr(nefsim.expr("x[0]")) == "expr('x[0]')"
