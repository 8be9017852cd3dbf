# The paper's first Lu.i test (tab:Lui_power_table): a 10 Hz input spike train on one synapse
# with weights 1.42 and 0.71; the output rate should be the product, 14.2 Hz and 7.1 Hz (the
# paper measured 14.73 Hz and 7.39 Hz, 3.5 % and 3.8 % off). Each board here counts its output
# over 10 s of board time in one inference: the constant input 1 at 10 Hz per unit, no bias, and
# weight_scale 1 so the potentiometer is the weight itself. The probe `rate_1_42` (and
# `rate_0_71`) is the board's output rate in Hz. Try weight_mismatch 0.04 to see how far hand-set
# potentiometers move the product.
seed: 0
dt: 0.01
duration: 10.0
nodes:
  - {name: input, output: [1.0, 0.0, 0.0]}
  - name: lui_1_42
    model: {type: lui_board, K: [1.42, 0, 0], weight_scale: 1.0, input_rate: 10, input_bias: 0,
            window: 10.0, period: 10.0}
  - name: lui_0_71
    model: {type: lui_board, K: [0.71, 0, 0], weight_scale: 1.0, input_rate: 10, input_bias: 0,
            window: 10.0, period: 10.0}
connections:
  - {pre: input, post: lui_1_42, synapse: null}
  - {pre: input, post: lui_0_71, synapse: null}
probes:
  - {name: rate_1_42, target: "lui_1_42[1]"}
  - {name: rate_0_71, target: "lui_0_71[1]"}
