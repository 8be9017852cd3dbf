#!/usr/bin/python3
"""The flagship, examples/cartpole_spiking_lqr.yaml, as a nengo.Network: nefsim's
cart_pendulum plant inside Nengo (nefsim.nengo.NodeModel), the LQR gains designed on it, 100
LIF neurons computing the command. nefsim.nengo.Simulator runs the plant natively in C++;
nengo.Simulator runs the same network, stepping the plant through nefsim's binding.

    PYTHONPATH=build/python:../shared/third_party/nengo examples/nengo/cartpole_spiking_lqr.py
"""
import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import numpy as np

import nengo

import nefsim.nengo

Q, R = [1, 1, 1.0e4, 1.0e3], 20


def network():
    """The network and its probes: the plant's state (x, x', theta, theta') and the command."""
    cart = nefsim.nengo.NodeModel("cart_pendulum", cart_mass=1.0,
                                  links=[{"mass": 1.0, "length": 2.0}], gravity=9.81,
                                  initial_angles=[0.2])
    with nengo.Network(seed=0) as net:
        plant = nengo.Node(cart, label="plant")
        ctrl = nengo.Ensemble(100, 1, radius=15, label="ctrl")
        # u = -K x, designed on the plant's linearisation, as the model file's transform.
        nengo.Connection(plant, ctrl, transform=cart.lqr(Q=Q, R=R), synapse=None)
        nengo.Connection(ctrl, plant, synapse=0.005)
        net.state = nengo.Probe(plant)
        net.force = nengo.Probe(ctrl, synapse=0.005)
        net.spikes = nengo.Probe(ctrl.neurons)
    return net


def main():
    net = network()
    with nefsim.nengo.Simulator(net, progress_bar=False) as sim:
        sim.run(10.0)
    theta = sim.data[net.state][:, 2]
    print(f"theta: {theta[0]:+.3f} rad at the start, max |theta| over the last 2 s "
          f"{np.abs(theta[-2000:]).max():.4f} rad; |u| at most {np.abs(sim.data[net.force]).max():.1f} N")


if __name__ == "__main__":
    main()
