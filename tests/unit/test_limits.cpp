// Issue 17's classes of bad input that once passed silently or cost gigabytes before failing:
// sizes are checked against what they cost before anything is allocated, non-finite numbers
// are refused where they arise, and deep or wide graphs cost no stack and linear time. Each
// test is of the class, with the case the tester found.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "error_of.hpp"
#include "loihi/chip_profile.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/memory.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/run/load.hpp"
#include "nefsim/run/simulation.hpp"

namespace nefsim {
namespace {

using test::error_of;

// 10 neurons fed a constant, probed; `extra` appended to the file (more probes, say).
std::string small_model(const std::string& ensemble_fields = "", const std::string& transform = "1",
                        const std::string& probe_target = "a",
                        const std::string& probe_attr = "decoded") {
  return "dt: 0.001\nduration: 0.01\nnodes:\n  - {name: stim, output: 0.5}\nensembles:\n"
         "  - {name: a, n_neurons: 10, dimensions: 1" +
         ensemble_fields +
         "}\n"
         "connections:\n  - {pre: stim, post: a, transform: " +
         transform +
         "}\n"
         "probes:\n  - {name: p, target: \"" +
         probe_target + "\", attr: " + probe_attr + "}\n";
}

RunReport run_text(const std::string& text) {
  const frontend::ModelFile f = parse_model_text(text, "m.yaml");
  return run(f.network, run_options(f));
}

TEST(Limits, ARangeSliceIsCheckedBeforeItIsExpanded) {
  const std::string e =
      error_of([] { run_text(small_model("", "1", "a.neurons[0:4000000000]", "spikes")); });
  EXPECT_EQ(e,
            "m.yaml:10:5: probes[0]: probe 'p': target 'a.neurons[0:4000000000]': index 3999999999 "
            "is out of range for size 10");
}

TEST(Limits, SizesAreRefusedWithWhatTheyNeedBeforeTheyAreAllocated) {
  for (const std::string fields :
       {", n_neurons: 1000000000", ", dimensions: 1000000000", ", n_eval_points: 2000000000"}) {
    std::string text = small_model(fields);
    if (fields.find("n_neurons") != std::string::npos)
      text.replace(text.find("n_neurons: 10, "), 15, "");
    if (fields.find("dimensions") != std::string::npos)
      text.replace(text.find("dimensions: 1, "), 15, "");
    const std::string e = error_of([&] { run_text(text); });
    EXPECT_NE(e.find("m.yaml:6:5: ensembles[0]: ensemble 'a': sampling "), std::string::npos) << e;
    EXPECT_NE(e.find(" GiB, more than the "), std::string::npos) << e;
  }
  const std::string node =
      error_of([] { run_text("duration: 1\nnodes:\n  - {name: big, size_in: 2000000000}\n"); });
  EXPECT_NE(node.find("m.yaml:3:5: nodes[0]: node 'big': 2000000000 inputs and 2000000000 outputs "
                      "needs at least"),
            std::string::npos)
      << node;
  const std::string sparse = error_of([] {
    run_text(small_model(
        "", "{sparse: {shape: [2000000000, 2000000000], indices: [[0, 0]], data: [1]}}"));
  });
  EXPECT_NE(
      sparse.find(
          "rows 2000000000 is more than any object of the model has (the largest has 10 values)"),
      std::string::npos)
      << sparse;
}

// The limit is the process's own: under `ulimit -v` a model that fits the machine but not the
// limit is refused, naming the limit. (Not under AddressSanitizer, which needs its address space.)
TEST(Limits, TheMemoryLimitIsTheProcessesNotTheMachines) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "ulimit -v and AddressSanitizer do not mix";
#else
  EXPECT_GT(memory_limit().bytes, 0);
  const std::filesystem::path model = std::filesystem::temp_directory_path() /
                                      ("nefsim_limit_" + std::to_string(::getpid()) + ".yaml");
  // 320 MB of eval points and targets
  std::ofstream(model) << small_model(", n_eval_points: 20000000");
  const test::CliResult r = test::run_cli("run " + model.string(), "ulimit -v 300000;");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("this process may use (ulimit -v)"), std::string::npos) << r.output;
  std::filesystem::remove(model);
#endif
}

TEST(Limits, NonFiniteNumbersAreRefusedWhereTheyArise) {
  // A radius of 1e308 squares past a double in the solve.
  const std::string radius = error_of([] { run_text(small_model(", radius: 1.0e308")); });
  EXPECT_NE(radius.find("probe 'p': decoders, for targets up to "), std::string::npos) << radius;
  EXPECT_NE(radius.find(": not finite ("), std::string::npos) << radius;
  // A transform of 1e308 overflows the currents in the run: it stops there, with its data.
  const RunReport r = run_text(small_model("", "1.0e308"));
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.status.find("failed: ensemble 'a' at t = "), std::string::npos) << r.status;
  EXPECT_NE(r.status.find("the input current of neuron "), std::string::npos) << r.status;
  EXPECT_GE(r.probe("p").samples(), 1u);
}

TEST(Limits, AChainOfNodeModelReferencesCostsNoStack) {
  // n9999 names n9998 ... names n0, declared in that order: made first to last without recursion.
  std::string text = "duration: 0.01\nnodes:\n";
  for (int i = 9999; i >= 2; --i)
    text += "  - {name: n" + std::to_string(i) + ", model: {type: lqr, plant: n" +
            std::to_string(i - 1) + ", Q: 1, R: 1}}\n";
  text +=
      "  - {name: n1, model: {type: lqr, plant: n0, Q: 1, R: 1}}\n"
      "  - {name: n0, model: {type: cart_pendulum, links: [{mass: 1, length: 1}]}}\n";
  const std::string e = error_of([&] { parse_model_text(text, "m.yaml"); });
  // n1 is made (n0 is a plant); n2 names n1, an LQR, which is not a plant.
  EXPECT_NE(e.find("node 'n1' is not a plant"), std::string::npos) << e.substr(0, 300);
  std::string cycle = "duration: 0.01\nnodes:\n";
  for (int i = 0; i < 5000; ++i)
    cycle += "  - {name: n" + std::to_string(i) + ", model: {type: lqr, plant: n" +
             std::to_string((i + 1) % 5000) + ", Q: 1, R: 1}}\n";
  EXPECT_NE(error_of([&] {
              parse_model_text(cycle, "m.yaml");
            }).find("node models name each other in a cycle"),
            std::string::npos);
}

TEST(Limits, AWideModelBuilds) {
  // 20,000 sources and 20,000 sinks: names are found in constant time, not by a linear search.
  std::string text = "dt: 0.001\nduration: 0.002\nnodes:\n";
  for (int i = 0; i < 20000; ++i)
    text += "  - {name: c" + std::to_string(i) + ", output: 1.0}\n  - {name: p" +
            std::to_string(i) + ", size_in: 1}\n";
  text += "connections:\n";
  for (int i = 0; i < 20000; ++i)
    text += "  - {pre: c" + std::to_string(i) + ", post: p" + std::to_string(i) + "}\n";
  const RunReport r = run_text(text);
  EXPECT_TRUE(r.ok()) << r.status;
  EXPECT_EQ(r.nodes.size(), 40000u);
}

TEST(Limits, AnMpcHorizonTooLongForDoublesIsRefusedAtTheHorizon) {
  const std::string e = error_of([] {
    parse_model_text(
        "nodes:\n  - {name: plant, model: {type: cart_pendulum, links: [{mass: 1, length: 2}]}}\n"
        "  - {name: mpc, model: {type: mpc, plant: plant, Q: [1, 1, 1.0e4, 1.0e3], R: 20, horizon: "
        "700}}\n",
        "m.yaml");
  });
  EXPECT_NE(e.find("m.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("horizon: node 'mpc': 700 samples of 0.01 s make the condensed QP singular in "
                   "double precision "
                   "(the open-loop plant grows by a factor of 3.32e+09 over it)"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find("check Q and R"), std::string::npos) << e;
}

// A mesh that does not lay out the chip's cores would give their spikes made-up hops.
TEST(Limits, AChipProfilesMeshMustHoldItsCores) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("nefsim_mesh_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "cores_per_chip: 128\ntiles_x: 8\ntiles_y: 3\n";
  const std::string e = error_of([&] { loihi::load_chip_profile(file.string()); });
  EXPECT_NE(e.find(":3:10: the mesh tiles_x x tiles_y x cores_per_tile = 8 x 3 x 4 = 96 cores must "
                   "equal cores_per_chip (128)"),
            std::string::npos)
      << e;
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace nefsim
