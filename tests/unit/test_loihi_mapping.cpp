// Loihi mapping (backends/loihi/mapping.hpp): splitting and validation of models built with
// the C++ API, and chip profiles (chip_profile.hpp).

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "loihi/chip_profile.hpp"
#include "loihi/mapping.hpp"
#include "nefsim/backends/backend.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/frontend/builder.hpp"

namespace nefsim::loihi {
namespace {

using frontend::Network;
using frontend::Transform;
using test::error_of;

BuiltModel one_ensemble(int n) {
  Network net(1);
  net.ensemble("big", n, 1);
  return frontend::build(net, {0.001});
}

TEST(LoihiMapping, ThousandTwentyFourNeuronsFitOneCore) {
  const Mapping m = map_model(one_ensemble(1024), ChipProfile{});
  ASSERT_EQ(m.pieces.size(), 1u);
  EXPECT_EQ(m.pieces[0].count, 1024u);
  EXPECT_EQ(m.pieces[0].of, 1u);
  EXPECT_EQ(m.cores, 1u);
  EXPECT_EQ(m.chips, 1u);
  EXPECT_EQ(m.pieces[0].resources.compartments, 1024u);
  EXPECT_EQ(m.pieces[0].resources.input_axons, 0u);
  EXPECT_DOUBLE_EQ(m.utilization(), 1.0);
  EXPECT_EQ(m.describe_piece(0), "ensemble 'big'");
}

TEST(LoihiMapping, ThousandTwentyFiveNeuronsTakeTwoPieces) {
  // ceil(1025 / 1024) = 2 pieces of ceil(1025 / 2) = 513: 513 and 512.
  const Mapping m = map_model(one_ensemble(1025), ChipProfile{});
  ASSERT_EQ(m.pieces.size(), 2u);
  EXPECT_EQ(m.pieces[0].first, 0u);
  EXPECT_EQ(m.pieces[0].count, 513u);
  EXPECT_EQ(m.pieces[1].first, 513u);
  EXPECT_EQ(m.pieces[1].count, 512u);
  EXPECT_EQ(m.pieces[1].index, 1u);
  EXPECT_EQ(m.pieces[1].of, 2u);
  EXPECT_EQ(m.block_first_piece, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(m.cores, 2u);
  EXPECT_EQ(m.compartments(), 1025u);
  ASSERT_EQ(m.pieces.size(), 2u);
  EXPECT_EQ(m.pieces[0].discrete.bias.size(), 513u);
  EXPECT_EQ(m.pieces[1].discrete.bias.size(), 512u);
  EXPECT_EQ(m.describe_piece(1), "ensemble 'big' piece 2/2");
}

TEST(LoihiMapping, FanInAboveFourThousandNinetySixAxonsIsABuildErrorNamingThePost) {
  // 4100 pre neurons straight into 3 post neurons: each post piece receives 4100 input axons,
  // which splitting cannot reduce.
  Network net(1);
  const auto& pre = net.ensemble("pre", 4100, 1);
  const auto& post = net.ensemble("post", 3, 1);
  net.connect(pre.neurons(), post.neurons())
      .transform(Transform::matrix(Eigen::MatrixXd::Constant(3, 4100, 1e-3)));
  const BuiltModel model = frontend::build(net, {0.001});
  EXPECT_THROW(map_model(model, ChipProfile{}), BuildError);
  const std::string msg = error_of([&] { map_model(model, ChipProfile{}); });
  EXPECT_NE(msg.find("input axons"), std::string::npos) << msg;
  EXPECT_NE(msg.find("4100 exceed 4096"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ensemble 'post'"), std::string::npos) << msg;
  // The backend reports the same.
  const std::string via_backend = error_of([&] { backend("loihi").compile(model); });
  EXPECT_NE(via_backend.find("ensemble 'post'"), std::string::npos) << via_backend;
  EXPECT_NE(via_backend.find("exceed 4096"), std::string::npos) << via_backend;
}

TEST(LoihiMapping, FanInOfExactlyFourThousandNinetySixFits) {
  // 4096 axons into 3 compartments: 4096 x synapse_bits_per_axon(3) = 4096 x 64 bits, a
  // quarter of the synapse memory. The 4096-neuron pre takes 4 pieces of 1024.
  Network net(1);
  const auto& pre = net.ensemble("pre", 4096, 1);
  const auto& post = net.ensemble("post", 3, 1);
  net.connect(pre.neurons(), post.neurons())
      .transform(Transform::matrix(Eigen::MatrixXd::Constant(3, 4096, 1e-3)));
  const Mapping m = map_model(frontend::build(net, {0.001}), ChipProfile{});
  ASSERT_EQ(m.pieces.size(), 5u);
  EXPECT_EQ(m.pieces[4].resources.input_axons, 4096u);
  EXPECT_EQ(m.pieces[4].resources.synapse_bits, 4096u * 64u);
  for (std::size_t p = 0; p < 4; ++p) {
    EXPECT_EQ(m.pieces[p].count, 1024u);
    EXPECT_EQ(m.pieces[p].resources.output_axon_slots, 1024u);  // one per neuron, one target piece
  }
}

// ---- Chip profiles --------------------------------------------------------------------------

class LoihiChipProfile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / "nefsim_loihi_profile_XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) {
    std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(LoihiChipProfile, BuiltInLoihi1IsTheDefaults) {
  EXPECT_EQ(load_chip_profile("loihi1"), ChipProfile{});
}

TEST_F(LoihiChipProfile, ShippedYamlEqualsTheBuiltIn) {
  ChipProfile p =
      load_chip_profile(std::string(NEFSIM_SOURCE_DIR) + "/backends/loihi/profiles/loihi1.yaml");
  EXPECT_EQ(p.name, "loihi1");  // from its name key
  p.name = ChipProfile{}.name;
  EXPECT_EQ(p, ChipProfile{});
}

TEST_F(LoihiChipProfile, KeysOverrideAndOthersKeepLoihi1) {
  ChipProfile p =
      load_chip_profile(write("small.yaml", "compartments_per_core: 512\nsynaptic_op_pj: 10\n"));
  EXPECT_EQ(p.compartments_per_core, 512.0);
  EXPECT_EQ(p.synaptic_op_pj, 10.0);
  EXPECT_EQ(p.name, (dir_ / "small.yaml").string());
  p.name = "loihi1";
  p.compartments_per_core = 1024;
  p.synaptic_op_pj = 23.6;
  EXPECT_EQ(p, ChipProfile{});
}

TEST_F(LoihiChipProfile, UnknownKeyIsAModelFileErrorAtItsPosition) {
  const std::string path = write("bad.yaml", "compartments_per_core: 512\nbogus_key: 3\n");
  try {
    load_chip_profile(path);
    FAIL() << "no error";
  } catch (const ModelFileError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.col(), 1);
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bogus_key"), std::string::npos) << msg;
    EXPECT_NE(msg.find(path + ":2:1:"), std::string::npos) << msg;
  }
}

TEST_F(LoihiChipProfile, NegativeValueIsAModelFileErrorAtTheValue) {
  // "tiles_x: -2" on line 2: the value starts at column 10.
  const std::string path = write("neg.yaml", "name: mine\ntiles_x: -2\n");
  try {
    load_chip_profile(path);
    FAIL() << "no error";
  } catch (const ModelFileError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.col(), 10);
    const std::string msg = e.what();
    EXPECT_NE(msg.find("tiles_x"), std::string::npos) << msg;
    EXPECT_NE(msg.find("-2"), std::string::npos) << msg;
  }
  EXPECT_THROW(load_chip_profile(write("zero.yaml", "cores_per_chip: 0\n")), ModelFileError);
  EXPECT_THROW(load_chip_profile(write("text.yaml", "cores_per_chip: many\n")), ModelFileError);
}

// Limits and mesh sizes are counts: a fraction would truncate to a zero divisor.
TEST_F(LoihiChipProfile, CountsMustBeWholeNumbers) {
  for (const char* text :
       {"cores_per_chip: 0.5\n", "compartments_per_core: 1.5\n", "tiles_x: 0.25\n"})
    EXPECT_THROW(load_chip_profile(write("frac.yaml", text)), ModelFileError) << text;
  EXPECT_EQ(load_chip_profile(write("energy.yaml", "synaptic_op_pj: 0.5\n")).synaptic_op_pj, 0.5);
}

}  // namespace
}  // namespace nefsim::loihi
