#include "wiresculpt/route/weights.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "wiresculpt/core/error.h"

namespace ws {
namespace {

TEST(Weights, LogisticHasDocumentedRange) {
  const double l = 0.01;
  for (double a : {0.0, 0.5, 1.8, 2.0}) {
    EXPECT_NEAR(logistic_weight(0.0, a, 0.5, l), 1.0 - a / 2.0, 1e-15);
    EXPECT_NEAR(logistic_weight(1e6 * l, a, 0.5, l), 1.0, 1e-12);
    // Monotone increasing in x for b > 0 and a > 0.
    double prev = -1.0;
    for (int k = 0; k < 50; ++k) {
      const double w = logistic_weight(k * l, a, 0.5, l);
      if (a > 0.0) EXPECT_GT(w, prev);
      prev = w;
    }
  }
}

TEST(Weights, SteepnessIsRelativeToMeanEdgeLength) {
  // The same x measured in edge lengths gives the same weight whatever the mesh scale.
  EXPECT_NEAR(logistic_weight(3.0, 1.8, 0.5, 1.0), logistic_weight(0.03, 1.8, 0.5, 0.01), 1e-14);
  // b = 0: constant weight, so warped shortest paths are geodesics.
  EXPECT_NEAR(logistic_weight(123.0, 1.8, 0.0, 1.0), 1.0 - 0.9, 1e-15);
}

TEST(Weights, InfiniteDistanceIsUnwarped) {
  Eigen::VectorXd d(2);
  d << std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd w = logistic_weights(d, 1.8, 0.5, 1.0);
  EXPECT_EQ(w[0], 1.0);
  EXPECT_EQ(w[1], 1.0);
}

TEST(Weights, WarpedLengthFormula) {
  EXPECT_DOUBLE_EQ(warped_length(2.0, 0.1, 0.3, 1.0, 1.0), 0.4);
  EXPECT_DOUBLE_EQ(warped_length(2.0, 1.0, 1.0, 0.5, 0.5), 4.0);
}

TEST(Weights, OptionsAreValidatedAndNamedByTheirKeys) {
  AttractionOptions o;
  EXPECT_NO_THROW(o.validate());
  o.a = 2.5;
  EXPECT_THROW(o.validate(), OptionError);
  o = {};
  o.b = -1.0;
  EXPECT_THROW(o.validate(), OptionError);
  RepulsionOptions r;
  EXPECT_NO_THROW(r.validate());
  r.a_star = 2.0;  // must be < 2: w* = 0 on the path would make warped lengths infinite
  try {
    r.validate();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "a-star");
    EXPECT_EQ(std::string(e.what()).rfind("a-star must be in [0, 2)", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace ws
