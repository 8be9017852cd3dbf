// Synapses: the ZOH coefficients against their exponential formulas, the discrete step
// responses against the continuous ones sampled at the step ends, LinearFilter against Lowpass,
// Alpha and Nengo's own numbers, and Triangle against Nengo's definition.

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/synapse.hpp"

using namespace nefsim;

namespace {

// Output after each of `steps` steps of a unit step input applied from the first step.
std::vector<double> step_response(const Synapse& syn, double dt, int steps) {
  FilterState state(discretize(syn, dt), 1);
  std::vector<double> y(steps);
  const double one = 1.0;
  for (int k = 0; k < steps; ++k) state.step(&one, &y[k]);
  return y;
}

}  // namespace

TEST(Synapse, LowpassCoefficients) {
  const DiscreteFilter f = discretize(Synapse::lowpass(0.005), 0.001);
  EXPECT_EQ(f.order(), 1u);
  ASSERT_EQ(f.a.size(), 1u);
  ASSERT_EQ(f.b.size(), 1u);
  EXPECT_NEAR(f.a[0], std::exp(-0.2), 1e-15);
  EXPECT_NEAR(f.b[0], 1 - std::exp(-0.2), 1e-15);
  EXPECT_NEAR(f.b[0] / (1 - f.a[0]), 1.0, 1e-14);  // DC gain
}

TEST(Synapse, AlphaCoefficients) {
  const double tau = 0.01, dt = 0.001, a = std::exp(-dt / tau), r = dt / tau;
  const DiscreteFilter f = discretize(Synapse::alpha(tau), dt);
  EXPECT_EQ(f.order(), 2u);
  ASSERT_EQ(f.a.size(), 2u);
  ASSERT_EQ(f.b.size(), 2u);
  EXPECT_NEAR(f.a[0], 2 * a, 1e-15);
  EXPECT_NEAR(f.a[1], -a * a, 1e-15);
  EXPECT_NEAR(f.b[0], 1 - a - r * a, 1e-15);
  EXPECT_NEAR(f.b[1], a * (r - 1 + a), 1e-15);
  EXPECT_NEAR((f.b[0] + f.b[1]) / (1 - f.a[0] - f.a[1]), 1.0, 1e-12);  // DC gain
}

TEST(Synapse, LowpassStepResponseIsExactAtStepEnds) {
  // With the ZOH delay removed, the output after k steps (k = 1, 2, ...) is the continuous
  // response at t = k dt: y[k - 1] = 1 - exp(-k dt / tau).
  const double tau = 0.005, dt = 0.001;
  const auto y = step_response(Synapse::lowpass(tau), dt, 100);
  for (int k = 1; k <= 100; ++k) EXPECT_NEAR(y[k - 1], 1 - std::exp(-k * dt / tau), 1e-14) << k;
}

TEST(Synapse, AlphaStepResponseIsExactAtStepEnds) {
  const double tau = 0.01, dt = 0.001;
  const auto y = step_response(Synapse::alpha(tau), dt, 300);
  for (int k = 1; k <= 300; ++k) {
    const double t = k * dt;
    EXPECT_NEAR(y[k - 1], 1 - (1 + t / tau) * std::exp(-t / tau), 1e-13) << k;
  }
  // Also for a step 10^4 times smaller than tau. The double pole near 1 makes the
  // second-order recursion lose accuracy as ~eps / (dt/tau)^2, hence the looser bound.
  const auto fine = step_response(Synapse::alpha(0.1), 1e-5, 20000);
  for (int k : {1, 10, 1000, 20000}) {
    const double t = k * 1e-5;
    EXPECT_NEAR(fine[k - 1], 1 - (1 + t / 0.1) * std::exp(-t / 0.1), 1e-8) << k;
  }
}

TEST(Synapse, NoneIsIdentity) {
  const DiscreteFilter f = discretize(Synapse::none(), 0.001);
  EXPECT_EQ(f.order(), 0u);
  EXPECT_EQ(f, DiscreteFilter{});
  FilterState state(f, 3);
  const double x[3] = {1, -2, 3.5};
  double y[3];
  state.step(x, y);
  EXPECT_EQ(y[0], 1);
  EXPECT_EQ(y[1], -2);
  EXPECT_EQ(y[2], 3.5);
}

TEST(Synapse, ElementsAreIndependentAndInPlaceWorks) {
  FilterState state(discretize(Synapse::alpha(0.005), 0.001), 2);
  FilterState single(discretize(Synapse::alpha(0.005), 0.001), 1);
  EXPECT_EQ(state.size(), 2u);
  for (int k = 0; k < 50; ++k) {
    double xy[2] = {std::sin(0.3 * k), 1.0};  // filtered in place
    const double x0 = xy[0];
    double y0;
    state.step(xy, xy);
    single.step(&x0, &y0);
    EXPECT_EQ(xy[0], y0);
  }
}

TEST(Synapse, FirstOrderFilterWithB1RunsAsGeneral) {
  DiscreteFilter f{{0.5}, {0.25, 0.25}};
  FilterState state(f, 1);
  const double xs[] = {1, 0, 0};
  const double expected[] = {0.25, 0.125 + 0.25, 0.1875};
  for (int k = 0; k < 3; ++k) {
    double y;
    state.step(&xs[k], &y);
    EXPECT_DOUBLE_EQ(y, expected[k]) << k;
  }
}

namespace {

std::vector<double> filter(const DiscreteFilter& f, const std::vector<double>& x) {
  FilterState state(f, 1);
  std::vector<double> y(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) state.step(&x[k], &y[k]);
  return y;
}

std::vector<double> ones(std::size_t n) { return std::vector<double>(n, 1.0); }

// The input of the Nengo comparisons: sin(0.05 k) + (k % 7 == 0), k = 0..29.
std::vector<double> nengo_input() {
  std::vector<double> x(30);
  for (int k = 0; k < 30; ++k) x[k] = std::sin(0.05 * k) + (k % 7 == 0 ? 1.0 : 0.0);
  return x;
}

void expect_near(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], tol) << "index " << i;
}

}  // namespace

TEST(Synapse, LowpassAndAlphaOfZeroPassThrough) {
  // Nengo's Lowpass(0) (den [0, 1], normalised to [1]) does not filter; it is still a synapse,
  // which the simulator reads a step late, unlike none.
  for (const Synapse& s : {Synapse::lowpass(0), Synapse::alpha(0), Synapse::lowpass(-0.0)}) {
    EXPECT_FALSE(s.is_none());
    EXPECT_EQ(discretize(s, 0.001), DiscreteFilter{});
    EXPECT_EQ(filter(discretize(s, 0.001), nengo_input()), nengo_input());
  }
  EXPECT_EQ(Synapse::lowpass(-0.0).describe(), "Lowpass(0)");
  EXPECT_EQ(Synapse::alpha(0).describe(), "Alpha(0)");
  EXPECT_NE(Synapse::lowpass(0), Synapse::none());
}

TEST(Synapse, FirstOrderLinearFilterIsLowpassBitForBit) {
  for (double tau : {0.005, 0.01, 0.0123, 0.1})
    for (double dt : {0.001, 0.0005, 1e-4}) {
      const DiscreteFilter lowpass = discretize(Synapse::lowpass(tau), dt);
      EXPECT_EQ(discretize(Synapse::linear_filter({1}, {tau, 1}), dt), lowpass) << tau << " " << dt;
      EXPECT_EQ(discretize(Synapse::linear_filter({2}, {2 * tau, 2}), dt), lowpass);
      EXPECT_EQ(filter(discretize(Synapse::linear_filter({1}, {tau, 1}), dt), ones(300)),
                filter(lowpass, ones(300)));
    }
  // An integrator 1 / (2 s): y[k] = y[k-1] + dt / 2 x[k].
  EXPECT_EQ(discretize(Synapse::linear_filter({1}, {2, 0}), 0.001),
            (DiscreteFilter{{1.0}, {0.0005}}));
  // A gain and a time constant: 3 / (tau s + 1) is 3 Lowpass(tau).
  const DiscreteFilter g = discretize(Synapse::linear_filter({3}, {0.01, 1}), 0.001);
  const DiscreteFilter l = discretize(Synapse::lowpass(0.01), 0.001);
  EXPECT_EQ(g.a, l.a);
  EXPECT_NEAR(g.b[0], 3 * l.b[0], 1e-16);
}

TEST(Synapse, SecondOrderLinearFilterIsAlpha) {
  // 1 / (tau s + 1)^2 through the general zero-order hold against Alpha's closed form.
  for (double tau : {0.005, 0.01, 0.05}) {
    const double dt = 0.001;
    const DiscreteFilter alpha = discretize(Synapse::alpha(tau), dt);
    const DiscreteFilter f = discretize(Synapse::linear_filter({1}, {tau * tau, 2 * tau, 1}), dt);
    ASSERT_EQ(f.a.size(), 2u);
    ASSERT_EQ(f.b.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR(f.a[i], alpha.a[i], 4e-16) << tau << " a" << i;
      EXPECT_NEAR(f.b[i], alpha.b[i], 1e-16 + 1e-14 * std::abs(alpha.b[i])) << tau << " b" << i;
    }
    expect_near(filter(f, ones(500)), filter(alpha, ones(500)), 1e-13);
  }
}

TEST(Synapse, UnderdampedSecondOrderMatchesItsZeroOrderHoldAndNengo) {
  // w^2 / (s^2 + 2 z w s + w^2), w = 2 pi 40, z = 0.3, written as Nengo would be given it.
  const double w = 251.32741228718345, z = 0.3, dt = 0.001;
  const Synapse s = Synapse::linear_filter({1}, {1.5831434944115278e-05, 0.00238732414637843, 1});
  const DiscreteFilter f = discretize(s, dt);
  // Poles -sigma +- i wd: the discrete denominator z^2 - 2 e cos(wd dt) z + e^2, e = exp(-sigma
  // dt); the step response s(t) = 1 - exp(-sigma t) (cos wd t + sigma / wd sin wd t), sampled
  // at the step ends, gives the numerator.
  const double sigma = z * w, wd = w * std::sqrt(1 - z * z);
  const auto step = [&](double t) {
    return 1 - std::exp(-sigma * t) * (std::cos(wd * t) + sigma / wd * std::sin(wd * t));
  };
  const double e = std::exp(-sigma * dt);
  ASSERT_EQ(f.a.size(), 2u);
  ASSERT_EQ(f.b.size(), 2u);
  EXPECT_NEAR(f.a[0], 2 * e * std::cos(wd * dt), 1e-15);
  EXPECT_NEAR(f.a[1], -e * e, 1e-15);
  EXPECT_NEAR(f.b[0], step(dt), 1e-15);
  EXPECT_NEAR(f.b[1], step(2 * dt) - f.a[0] * step(dt) - f.b[0], 1e-15);
  const auto y = filter(f, ones(200));
  for (int k = 1; k <= 200; ++k) EXPECT_NEAR(y[k - 1], step(k * dt), 1e-13) << k;
  // nengo.LinearFilter([1], den).filt(x, dt=0.001), Nengo 4.0.
  expect_near(filter(f, nengo_input()),
              {0.029897043538681858, 0.08378827001823887, 0.1296545065239117,  0.1688442123016694,
               0.20288824517698462,  0.23337783794388822, 0.26185619752239553, 0.3196252039430886,
               0.4004847045859307,   0.4707419873434931,  0.5304073853614857,  0.5800408308456991,
               0.620635873270019,    0.6534948241559921,  0.7100006118248281,  0.7843074454051313,
               0.8432926349797641,   0.8876901429782655,  0.9188749161011955,  0.9386881621212756,
               0.9492601687102182,   0.9827383974123022,  1.033944301054854,   1.0703017931836436,
               1.092957832520151,    1.1035634694727712,  1.1041043502266576,  1.0967357736690146,
               1.1135283335418007,   1.149145821588682},
              1e-13);
}

TEST(Synapse, ThirdOrderMatchesNengo) {
  // Lowpass(0.002) in series with Alpha(0.005): den = polymul([0.002, 1], [0.005^2, 0.01, 1]).
  const Synapse s = Synapse::linear_filter({1}, {5.0000000000000004e-08, 4.5e-05, 0.012, 1});
  const DiscreteFilter f = discretize(s, 0.001);
  EXPECT_EQ(f.order(), 3u);
  EXPECT_EQ(f.b.size(), 3u);  // the leading zero of the discrete numerator dropped
  double gain = 0, den = 1;
  for (double b : f.b) gain += b;
  for (double a : f.a) den -= a;
  EXPECT_NEAR(gain / den, 1.0, 1e-12);  // unit DC gain
  // The discrete poles are the continuous ones through exp: exp(-dt / 0.002) and the double
  // exp(-dt / 0.005), so the denominator is (z - p1)(z - p2)^2.
  const double p1 = std::exp(-0.5), p2 = std::exp(-0.2);
  EXPECT_NEAR(f.a[0], p1 + 2 * p2, 1e-15);
  EXPECT_NEAR(f.a[1], -(2 * p1 * p2 + p2 * p2), 1e-15);
  EXPECT_NEAR(f.a[2], p1 * p2 * p2, 1e-15);
  // nengo.LinearFilter([1], den).filt(x, dt=0.001), Nengo 4.0.
  expect_near(
      filter(f, nengo_input()),
      {0.0026701485028457154, 0.014681273181400124, 0.030899738649324333, 0.0473405087785694,
       0.06277831965834807,   0.07730132661951569,  0.09152378061681564,  0.10884783092102718,
       0.13646594535564588,   0.16915173800451913,  0.2024843343181834,   0.2347120632995209,
       0.2654292986836794,    0.294840918784036,    0.3260380447140995,   0.3659956769895861,
       0.40935066014309746,   0.4516108057672019,   0.4910038336446234,   0.5271412361637133,
       0.5602719588342777,    0.5935495382623615,   0.6340230942594645,   0.6764103071374641,
       0.71630290463802,      0.752013037458482,    0.7832354062733101,   0.8102998318909285,
       0.8364377474117483,    0.8687728805746702},
      1e-13);
}

TEST(Synapse, BiproperFilterKeepsItsFeedthrough) {
  // tau s / (tau s + 1) = 1 - Lowpass(tau) has D = 1, so Nengo's General stepper keeps the
  // delay-free path: the step response is exp(-k dt / tau) from k = 0.
  const double tau = 0.01, dt = 0.001;
  const DiscreteFilter f = discretize(Synapse::linear_filter({tau, 0}, {tau, 1}), dt);
  EXPECT_EQ(f.b.size(), 2u);
  const auto y = filter(f, ones(100));
  EXPECT_EQ(y[0], 1.0);
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(y[k], std::exp(-k * dt / tau), 1e-14) << k;
  // A constant transfer function is a gain.
  EXPECT_EQ(discretize(Synapse::linear_filter({3}, {2}), dt), (DiscreteFilter{{}, {1.5}}));
}

TEST(Synapse, DiscreteLinearFilter) {
  const auto d = [](std::vector<double> num, std::vector<double> den) {
    return discretize(Synapse::linear_filter(std::move(num), std::move(den), false), 0.001);
  };
  // 0.1 / (z - 0.9): strictly proper, so as in Nengo y[k] = 0.9 y[k-1] + 0.1 x[k].
  EXPECT_EQ(d({0.1}, {1, -0.9}), (DiscreteFilter{{0.9}, {0.1}}));
  EXPECT_EQ(d({0.2}, {2, -1.8}), (DiscreteFilter{{0.9}, {0.1}}));  // normalised by den[0]
  // z / (z - 0.9): direct feedthrough, y[k] = 0.9 y[k-1] + x[k].
  EXPECT_EQ(d({1, 0}, {1, -0.9}), (DiscreteFilter{{0.9}, {1, 0}}));
  // 1 / z^2: y[k] = x[k-1] once the leading zero is dropped.
  const DiscreteFilter delay = d({1}, {1, 0, 0});
  EXPECT_EQ(filter(delay, {1, 2, 3, 4}), (std::vector<double>{0, 1, 2, 3}));
  // A numerator coefficient within 1e-14 of 0 is dropped, as Nengo's normalize does.
  EXPECT_EQ(d({1e-15, 0.1}, {1, -0.9}), (DiscreteFilter{{0.9}, {0.1}}));
  // The dt does not matter.
  EXPECT_EQ(discretize(Synapse::linear_filter({0.1}, {1, -0.9}, false), 0.1),
            (DiscreteFilter{{0.9}, {0.1}}));
}

TEST(Synapse, TriangleIsNengosFir) {
  // n = round(t / dt) + 1 taps (n, n-1, ..., 1) / sum, numpy's round: 2.5 -> 2, 3.5 -> 4.
  EXPECT_EQ(discretize(Synapse::triangle(0.003), 0.001),
            (DiscreteFilter{{}, {4.0 / 10, 3.0 / 10, 2.0 / 10, 1.0 / 10}}));
  EXPECT_EQ(discretize(Synapse::triangle(0.0025), 0.001).b.size(), 3u);
  EXPECT_EQ(discretize(Synapse::triangle(0.0035), 0.001).b.size(), 5u);
  EXPECT_EQ(discretize(Synapse::triangle(0), 0.001), DiscreteFilter{});  // passthrough
  // The impulse response is the taps, then nothing: Triangle(0.02) at dt 0.001 has 21 taps
  // (21 - k) / 231.
  std::vector<double> impulse(40, 0.0);
  impulse[0] = 1;
  const auto y = filter(discretize(Synapse::triangle(0.02), 0.001), impulse);
  for (int k = 0; k < 40; ++k) EXPECT_EQ(y[k], k < 21 ? (21.0 - k) / 231.0 : 0.0) << k;
  // Its step response rises linearly in the taps' running sum to 1.
  const auto s = filter(discretize(Synapse::triangle(0.02), 0.001), ones(30));
  EXPECT_NEAR(s[29], 1.0, 1e-15);
  EXPECT_THROW(discretize(Synapse::triangle(10), 1e-6), ValidationError);  // 10^7 taps
}

TEST(Synapse, GeneralFiltersRunInPlaceElementwiseWithoutAllocating) {
  for (const Synapse& syn :
       {Synapse::linear_filter({1}, {5e-8, 4.5e-05, 0.012, 1}), Synapse::triangle(0.005),
        Synapse::linear_filter({1, 2, 3}, {1, 0.5, 0.25}, false)}) {
    const DiscreteFilter f = discretize(syn, 0.001);
    FilterState state(f, 3);
    FilterState single(f, 1);
    // The recursion written out, as a check of the ring of past values.
    std::vector<double> xs, ys;
    for (int k = 0; k < 40; ++k) {
      double xy[3] = {std::sin(0.3 * k), 1.0, -2.0};
      const double x0 = xy[0];
      double y0;
      state.step(xy, xy);
      single.step(&x0, &y0);
      EXPECT_EQ(xy[0], y0) << syn.describe() << " " << k;
      xs.insert(xs.begin(), x0);
      double expected = 0;
      for (std::size_t j = 0; j < f.b.size() && j < xs.size(); ++j) expected += f.b[j] * xs[j];
      for (std::size_t i = 0; i < f.a.size() && i < ys.size(); ++i) expected += f.a[i] * ys[i];
      ys.insert(ys.begin(), expected);
      EXPECT_NEAR(y0, expected, 1e-13) << syn.describe() << " " << k;
    }
  }
  // The steps themselves allocate nothing.
  FilterState state(discretize(Synapse::linear_filter({1}, {5e-8, 4.5e-05, 0.012, 1}), 0.001), 8);
  double x[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  const long before = test::allocations();
  for (int k = 0; k < 100; ++k) state.step(x, x);
  EXPECT_EQ(test::allocations(), before);
}

TEST(Synapse, ValidationAndDescribe) {
  try {
    Synapse::lowpass(-0.005);
    FAIL() << "tau < 0 accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.object(), "synapse");
    EXPECT_EQ(e.attr(), "tau");
    EXPECT_EQ(e.message(),
              "must be >= 0 (got -0.005); 0 does not filter but still delays by one step, and "
              "no synapse (none) connects directly");
  }
  EXPECT_THROW(Synapse::alpha(-1), ValidationError);
  EXPECT_THROW(Synapse::alpha(NAN), ValidationError);
  EXPECT_THROW(Synapse::lowpass(INFINITY), ValidationError);
  EXPECT_THROW(discretize(Synapse::lowpass(0.005), 0), ValidationError);
  const auto refusal = [](auto make) -> std::pair<std::string, std::string> {
    try {
      make();
    } catch (const ValidationError& e) {
      EXPECT_EQ(e.object(), "synapse");
      return {e.attr(), e.message()};
    }
    ADD_FAILURE() << "accepted";
    return {};
  };
  using P = std::pair<std::string, std::string>;
  EXPECT_EQ(refusal([] { Synapse::linear_filter({1}, {}); }),
            (P{"den", "must have at least one coefficient"}));
  EXPECT_EQ(
      refusal([] { Synapse::linear_filter({}, {1}); }),
      (P{"num", "must have at least one coefficient (use [0] for a filter whose output is 0)"}));
  EXPECT_EQ(
      refusal([] {
        Synapse::linear_filter({1}, {0, 1});
      }),
      (P{"den", "its leading coefficient must be non-zero (got [0, 1]); drop the leading zeros"}));
  EXPECT_EQ(refusal([] {
              Synapse::linear_filter({1, 0, 0}, {1, 1});
            }),
            (P{"num",
               "has 3 coefficients, more than den's 2 (got [1, 0, 0] / [1, 1]): the filter must "
               "be proper, len(num) <= len(den)"}));
  EXPECT_EQ(refusal([] {
              Synapse::linear_filter({1}, {1, NAN});
            }),
            (P{"den", "must be finite (got nan at index 1 of [1, nan])"}));
  EXPECT_EQ(refusal([] { Synapse::linear_filter({INFINITY}, {1, 1}); }).first, "num");
  EXPECT_EQ(refusal([] { Synapse::triangle(-0.01); }).first, "t");
  EXPECT_EQ(refusal([] {
              discretize(Synapse::linear_filter({1}, {1e-6, -1}), 0.001);
            }).first,
            "den");  // an unstable pole, exp(1000): the discrete form is not finite
  EXPECT_EQ(refusal([] {
              discretize(Synapse::linear_filter({1}, {1e-6, -1, 1}), 0.1);
            }).first,
            "den");
  EXPECT_EQ(Synapse::none().describe(), "none");
  EXPECT_EQ(Synapse::lowpass(0.005).describe(), "Lowpass(0.005)");
  EXPECT_EQ(Synapse::alpha(0.01).describe(), "Alpha(0.01)");
  EXPECT_EQ(Synapse::triangle(0.01).describe(), "Triangle(0.01)");
  EXPECT_EQ(Synapse::linear_filter({1}, {0.005, 1}).describe(), "LinearFilter([1], [0.005, 1])");
  EXPECT_EQ(Synapse::linear_filter({0.1}, {1, -0.9}, false).describe(),
            "LinearFilter([0.1], [1, -0.9], analog=False)");
  EXPECT_TRUE(Synapse::none().is_none());
  EXPECT_EQ(Synapse::lowpass(0.005), Synapse::lowpass(0.005));
  EXPECT_NE(Synapse::lowpass(0.005), Synapse::alpha(0.005));
  EXPECT_NE(Synapse::lowpass(0.005), Synapse::linear_filter({1}, {0.005, 1}));
  EXPECT_NE(Synapse::linear_filter({1}, {1, 1}), Synapse::linear_filter({1}, {1, 1}, false));
}
