// The sampled_signal node: its rows at their sample times, the repeat, and its errors.

#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/models/node_model_types.hpp"
#include "nefsim/models/sampled_signal.hpp"

namespace nefsim::models {
namespace {

std::vector<double> output_at(NodeModel& m, double t) {
  std::vector<double> out(m.size_out());
  m.output(t, {}, out);
  return out;
}

TEST(SampledSignal, GivesRowKAtItsSampleTimeAndRepeats) {
  Eigen::MatrixXd values(3, 2);
  values << 1, -1, 2, -2, 3, -3;
  auto m = sampled_signal_node(values, 0.001)->clone();
  EXPECT_EQ(m->size_in(), 0u);
  EXPECT_EQ(m->size_out(), 2u);
  EXPECT_FALSE(m->direct_feedthrough());
  // Step k of a 1 ms run ends at t = k dt, up to the rounding of k * dt.
  for (int k = 1; k <= 7; ++k) {
    const double t = k * 0.001;
    const auto row = static_cast<Eigen::Index>((k - 1) % 3);
    EXPECT_EQ(output_at(*m, t), (std::vector<double>{values(row, 0), values(row, 1)})) << k;
  }
  EXPECT_EQ(output_at(*m, 0.0029999999), (std::vector<double>{3, -3}));  // the nearest sample
}

TEST(SampledSignal, RefusesAnEmptyOrNonFiniteTableAndABadDt) {
  EXPECT_THROW(sampled_signal_node(Eigen::MatrixXd(0, 1), 0.001), ValidationError);
  Eigen::MatrixXd nan(1, 1);
  nan << std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sampled_signal_node(nan, 0.001), ValidationError);
  EXPECT_THROW(sampled_signal_node(Eigen::MatrixXd::Ones(2, 1), 0.0), ValidationError);
}

TEST(SampledSignal, IsShippedWithItsSchema) {
  const NodeModelType* type = shipped_node_models().find_node_model("sampled_signal");
  ASSERT_NE(type, nullptr);
  ParamValues p("stim");
  p.set("values", Eigen::MatrixXd(Eigen::MatrixXd::Constant(2, 1, 0.5)));
  p.set("dt", 0.01);
  const NodeModelPtr m = type->make(p.with_schema(type->schema), nullptr);
  EXPECT_EQ(m->size_out(), 1u);
  ParamValues bad("stim");
  bad.set("values", Eigen::MatrixXd(Eigen::MatrixXd::Ones(2, 1)));
  bad.set("dt", -1.0);
  try {
    type->make(bad.with_schema(type->schema), nullptr);
    ADD_FAILURE() << "a negative dt was accepted";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("dt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nefsim::models
