// Tests of the external body force: pulses, ramps, a tabulated force, their breakpoints and
// the per-segment evaluation the simulator relies on (jumps take their right limit at the
// segment start, never at its end).

#include "airsusp/physics/body_force.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "airsusp/physics/road_profiles.hpp"

namespace airsusp::physics {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// Walks every segment between consecutive breakpoints (and before the first / after the
/// last) and checks force_in_segment_N against force_N: equal at the start and inside, and
/// at the end the left limit of force_N (no jump seen at a segment's end point).
void expect_segment_contract(const BodyForce& force, double t_begin, double t_end) {
  std::vector<double> edges = {t_begin};
  for (double t : force.breakpoints_s()) {
    if (t > t_begin && t < t_end) edges.push_back(t);
  }
  edges.push_back(t_end);
  for (std::size_t s = 0; s + 1 < edges.size(); ++s) {
    const double start = edges[s];
    const double end = edges[s + 1];
    EXPECT_DOUBLE_EQ(force.force_in_segment_N(start, start), force.force_N(start)) << start;
    for (int i = 1; i < 10; ++i) {
      const double t = start + (end - start) * i / 10.0;
      EXPECT_NEAR(force.force_in_segment_N(t, start), force.force_N(t), 1e-9) << t;
    }
    const double eps = 1e-9 * (end - start);
    EXPECT_NEAR(force.force_in_segment_N(end, start), force.force_N(end - eps), 1e-5)
        << "segment " << start << "–" << end;
  }
}

// ---------------------------------------------------------------------------------------------
// Pulses (the thesis' bend load, unchanged behaviour)
// ---------------------------------------------------------------------------------------------

TEST(BodyForceTest, PulseHoldsOnHalfOpenIntervalAndSegmentsSeeTheirStartState) {
  const BodyForce force({{1.0, 4.0, -1920.0}});
  EXPECT_FALSE(force.empty());
  EXPECT_EQ(force.force_N(0.999), 0.0);
  EXPECT_EQ(force.force_N(1.0), -1920.0);
  EXPECT_EQ(force.force_N(3.999), -1920.0);
  EXPECT_EQ(force.force_N(4.0), 0.0);
  // The segment [0, 1] ends where the pulse starts: its end point sees the force off.
  EXPECT_EQ(force.force_in_segment_N(1.0, 0.0), 0.0);
  EXPECT_EQ(force.force_in_segment_N(1.0, 1.0), -1920.0);
  EXPECT_EQ(force.force_in_segment_N(4.0, 1.0), -1920.0);
  EXPECT_EQ(force.force_in_segment_N(4.0, 4.0), 0.0);
  EXPECT_EQ(force.breakpoints_s(), (std::vector<double>{1.0, 4.0}));
  EXPECT_TRUE(BodyForce().empty());
  EXPECT_TRUE(BodyForce().breakpoints_s().empty());
  expect_segment_contract(force, 0.0, 5.0);
}

TEST(BodyForceTest, OverlappingPulsesAddAndAddPulseValidates) {
  BodyForce force;
  force.add_pulse({1.0, 3.0, 100.0});
  force.add_pulse({2.0, 4.0, 50.0});
  EXPECT_EQ(force.force_N(2.5), 150.0);
  EXPECT_EQ(force.breakpoints_s(), (std::vector<double>{1.0, 2.0, 3.0, 4.0}));
  EXPECT_THROW(force.add_pulse({2.0, 1.0, 5.0}), std::invalid_argument);
  EXPECT_THROW(force.add_pulse({0.0, 1.0, std::nan("")}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Ramps
// ---------------------------------------------------------------------------------------------

TEST(BodyForceTest, HeldRampRisesLinearlyAndHolds) {
  BodyForce force;
  force.add_ramp({1.0, 3.0, 0.0, -1000.0, true});
  EXPECT_FALSE(force.empty());
  EXPECT_EQ(force.force_N(0.5), 0.0);
  EXPECT_EQ(force.force_N(1.0), 0.0);
  EXPECT_DOUBLE_EQ(force.force_N(1.5), -250.0);
  EXPECT_DOUBLE_EQ(force.force_N(2.0), -500.0);
  EXPECT_EQ(force.force_N(3.0), -1000.0);
  EXPECT_EQ(force.force_N(100.0), -1000.0);
  // Continuous at both corners; its slope (−500 N/s) jumps there: both are breakpoints.
  EXPECT_NEAR(force.force_N(std::nextafter(3.0, 0.0)), -1000.0, 1e-9);
  EXPECT_EQ(force.breakpoints_s(), (std::vector<double>{1.0, 3.0}));
  expect_segment_contract(force, 0.0, 5.0);
}

TEST(BodyForceTest, UnheldRampDropsToZeroAtItsEndAndSegmentsDoNotSeeTheDrop) {
  BodyForce force;
  force.add_ramp({1.0, 2.0, 200.0, 600.0, false});
  // Jumps to F0 at the start and back to 0 at the end.
  EXPECT_EQ(force.force_N(std::nextafter(1.0, 0.0)), 0.0);
  EXPECT_EQ(force.force_N(1.0), 200.0);
  EXPECT_DOUBLE_EQ(force.force_N(1.75), 500.0);
  EXPECT_EQ(force.force_N(2.0), 0.0);
  // The segment ending at a jump sees the left limit at its end point; the next segment
  // starts from the right limit.
  EXPECT_EQ(force.force_in_segment_N(1.0, 0.0), 0.0);
  EXPECT_EQ(force.force_in_segment_N(1.0, 1.0), 200.0);
  EXPECT_DOUBLE_EQ(force.force_in_segment_N(2.0, 1.0), 600.0);
  EXPECT_EQ(force.force_in_segment_N(2.0, 2.0), 0.0);
  EXPECT_EQ(force.force_in_segment_N(2.5, 2.0), 0.0);
  EXPECT_EQ(force.breakpoints_s(), (std::vector<double>{1.0, 2.0}));
  expect_segment_contract(force, 0.0, 3.0);
}

TEST(BodyForceTest, ZeroLengthRampIsAStep) {
  BodyForce force;
  force.add_ramp({1.0, 1.0, 0.0, 300.0, true});
  EXPECT_EQ(force.force_N(std::nextafter(1.0, 0.0)), 0.0);
  EXPECT_EQ(force.force_N(1.0), 300.0);
  EXPECT_EQ(force.force_in_segment_N(1.0, 0.0), 0.0);
  EXPECT_EQ(force.force_in_segment_N(1.0, 1.0), 300.0);
  EXPECT_EQ(force.breakpoints_s(), (std::vector<double>{1.0}));
}

TEST(BodyForceTest, RampsAreValidated) {
  BodyForce force;
  try {
    force.add_ramp({2.0, 1.0, 0.0, 1.0, true});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(contains(error.what(), "ForceRamp.end_s = 1 s is before start_s = 2 s"))
        << error.what();
  }
  try {
    force.add_ramp({0.0, 1.0, 0.0, INFINITY, true});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(contains(error.what(), "ForceRamp.to_N = inf is not finite")) << error.what();
  }
  EXPECT_TRUE(force.empty());
}

// ---------------------------------------------------------------------------------------------
// Tabulated force
// ---------------------------------------------------------------------------------------------

TEST(BodyForceTest, TableIsTheSameMonotoneCubicAsATabulatedRoad) {
  const std::vector<double> t = {0.5, 1.0, 1.2, 2.0, 3.0};
  const std::vector<double> f = {0.0, -500.0, -1800.0, -1900.0, 0.0};
  BodyForce force;
  force.set_table(t, f);
  EXPECT_FALSE(force.empty());
  ASSERT_TRUE(force.table().has_value());
  const TabulatedRoad same_shape(t, f);
  for (int i = 0; i <= 400; ++i) {
    const double time = 0.01 * i;
    EXPECT_EQ(force.force_N(time), same_shape.height_m(time)) << time;
  }
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_DOUBLE_EQ(force.force_N(t[k]), f[k]);
  EXPECT_EQ(force.force_N(0.0), 0.0);  // first value before the table
  EXPECT_EQ(force.force_N(9.0), 0.0);  // last value after
  // No overshoot below the lowest sample between the two lowest samples.
  for (int i = 0; i <= 100; ++i) EXPECT_GE(force.force_N(1.2 + 0.008 * i), -1900.0 - 1e-9);
  EXPECT_EQ(force.breakpoints_s(), (std::vector<double>{0.5, 3.0}));
  expect_segment_contract(force, 0.0, 4.0);
  force.clear_table();
  EXPECT_TRUE(force.empty());
}

TEST(BodyForceTest, BadTablesAreRejectedNamingIndexAndValues) {
  BodyForce force;
  try {
    force.set_table({0.0, 1.0, 1.0}, {0.0, 1.0, 2.0});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(contains(error.what(), "BodyForce table")) << error.what();
    EXPECT_TRUE(contains(error.what(), "t_s[2] = 1 is not after t_s[1] = 1")) << error.what();
  }
  try {
    force.set_table({0.0, 1.0}, {0.0, NAN});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(contains(error.what(), "force_N[1] = nan is not finite")) << error.what();
  }
  EXPECT_THROW(force.set_table({0.0, 1.0}, {0.0}), std::invalid_argument);
  EXPECT_THROW(force.set_table({0.0}, {0.0}), std::invalid_argument);
  EXPECT_TRUE(force.empty());
}

// ---------------------------------------------------------------------------------------------
// Everything together
// ---------------------------------------------------------------------------------------------

TEST(BodyForceTest, PartsAddAndBreakpointsAreTheirUnion) {
  BodyForce force({{1.0, 4.0, -1920.0}});
  force.add_ramp({0.5, 1.5, 0.0, 300.0, true});
  force.add_ramp({2.0, 2.5, 100.0, 50.0, false});
  force.set_table({3.0, 3.5, 6.0}, {0.0, 40.0, 0.0});
  EXPECT_DOUBLE_EQ(force.force_N(0.75), 75.0);
  EXPECT_DOUBLE_EQ(force.force_N(2.25), -1920.0 + 300.0 + 75.0);
  EXPECT_DOUBLE_EQ(force.force_N(3.5), -1920.0 + 300.0 + 40.0);
  EXPECT_DOUBLE_EQ(force.force_N(5.0), 300.0 + force.table()->value(5.0));
  EXPECT_EQ(force.breakpoints_s(), (std::vector<double>{0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0}));
  expect_segment_contract(force, 0.0, 7.0);
}

}  // namespace
}  // namespace airsusp::physics
