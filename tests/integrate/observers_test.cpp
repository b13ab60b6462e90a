// Unit tests of integrate/observers.hpp: the in-memory trajectory, the CSV writer (header,
// rows, bit-exact round trip of %.17g, bad streams), the energy monitor against hand energies,
// and the fan-out observer (order, references).

#include "nsts/integrate/observers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "integrate_test_support.hpp"
#include "nsts/integrate/integrate_const.hpp"
#include "nsts/model/constraints/linear_constraints.hpp"
#include "nsts/model/force/linear_force.hpp"
#include "nsts/model/inertia/constant_inertia.hpp"
#include "nsts/model/mechanical_system.hpp"

namespace {

using nsts::state;
using nsts::vector;
using nsts_test::throws_with;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> split(const std::string& line, char sep = ',') {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) out.push_back(field);
  return out;
}

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// ---------------------------------------------------------------------------------------------
// trajectory

TEST(Trajectory, RecordsEveryState) {
  nsts::trajectory<2> traj;
  EXPECT_EQ(traj.size(), 0u);
  traj(state<2>{0.0, vector<2>(1.0, 2.0), vector<2>(3.0, 4.0)});
  traj(state<2>{0.5, vector<2>(5.0, 6.0), vector<2>(7.0, 8.0)});
  traj(state<2>{1.0, vector<2>(9.0, 10.0), vector<2>(11.0, 12.0)});
  ASSERT_EQ(traj.size(), 3u);
  EXPECT_EQ(traj.times(), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(traj.positions()[1], vector<2>(5.0, 6.0));
  EXPECT_EQ(traj.velocities()[2], vector<2>(11.0, 12.0));
  EXPECT_EQ(traj.q(0), (std::vector<double>{1.0, 5.0, 9.0}));
  EXPECT_EQ(traj.q(1), (std::vector<double>{2.0, 6.0, 10.0}));
  EXPECT_EQ(traj.v(0), (std::vector<double>{3.0, 7.0, 11.0}));
  EXPECT_EQ(traj.v(1), (std::vector<double>{4.0, 8.0, 12.0}));
}

TEST(Trajectory, DefaultComponentAndDynamicSize) {
  nsts::trajectory<nsts::dynamic> traj;
  traj(state<nsts::dynamic>{0.25, Eigen::VectorXd::Constant(3, 1.5), Eigen::VectorXd::Zero(3)});
  EXPECT_EQ(traj.q(), std::vector<double>{1.5});
  EXPECT_EQ(traj.v(), std::vector<double>{0.0});
  EXPECT_EQ(traj.positions()[0].size(), 3);
}

TEST(Trajectory, AsObserverOfALoop) {
  nsts_test::stub_stepper s;
  auto x = nsts_test::initial_state(0.0);
  nsts::trajectory<1> traj;
  const auto r = nsts::integrate_const(s, x, 0.4, 0.1, traj);
  ASSERT_EQ(traj.size(), static_cast<std::size_t>(r.steps + 1));
  EXPECT_EQ(traj.times().front(), 0.0);
  EXPECT_EQ(traj.times().back(), 0.4);
  EXPECT_EQ(traj.v(), (std::vector<double>{0.0, 1.0, 2.0, 3.0, 4.0}));  // the stub's counts
}

// ---------------------------------------------------------------------------------------------
// csv_writer

TEST(CsvWriter, HeaderForOneDof) {
  std::ostringstream os;
  nsts::csv_writer csv(os);
  EXPECT_EQ(os.str(), "");  // the header comes with the first row
  csv(state<1>{0.0, vector<1>(1.0), vector<1>(-2.0)});
  csv(state<1>{0.5, vector<1>(0.75), vector<1>(-3.0)});
  EXPECT_EQ(os.str(), "t,q,v\n0,1,-2\n0.5,0.75,-3\n");
}

TEST(CsvWriter, HeaderForTwoAndThreeDofs) {
  std::ostringstream os2;
  nsts::csv_writer csv2(os2);
  csv2(state<2>{1.0, vector<2>(2.0, 3.0), vector<2>(4.0, 5.0)});
  EXPECT_EQ(os2.str(), "t,q0,q1,v0,v1\n1,2,3,4,5\n");
  std::ostringstream os3;
  nsts::csv_writer csv3(os3);
  csv3(state<nsts::dynamic>{0.0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)});
  csv3(state<nsts::dynamic>{1.0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)});
  const auto lines = lines_of(os3.str());
  ASSERT_EQ(lines.size(), 3u);  // header once
  EXPECT_EQ(lines[0], "t,q0,q1,q2,v0,v1,v2");
  EXPECT_EQ(lines[2], "1,1,2,3,4,5,6");
}

TEST(CsvWriter, RoundTripIsBitExact) {
  const double values[] = {0.1,
                           1.0 / 3.0,
                           3.141592653589793,
                           1e-300,
                           -2.5e300,
                           5e-324,
                           -0.0,
                           123456789.123456789,
                           2.0 / 3.0 * 1e-7,
                           std::numeric_limits<double>::max(),
                           std::nextafter(1.0, 2.0)};
  std::ostringstream os;
  nsts::csv_writer csv(os);
  std::vector<state<2>> written;
  for (double a : values) {
    const state<2> x{a, vector<2>(-a, a * 0.5), vector<2>(std::sqrt(std::abs(a)), a / 3.0)};
    written.push_back(x);
    csv(x);
  }
  const auto lines = lines_of(os.str());
  ASSERT_EQ(lines.size(), written.size() + 1);
  for (std::size_t k = 0; k < written.size(); ++k) {
    const auto fields = split(lines[k + 1]);
    ASSERT_EQ(fields.size(), 5u) << lines[k + 1];
    const state<2>& x = written[k];
    const double expected[5] = {x.t, x.q(0), x.q(1), x.v(0), x.v(1)};
    for (std::size_t i = 0; i < 5; ++i) {
      char* end = nullptr;
      const double back = std::strtod(fields[i].c_str(), &end);
      EXPECT_EQ(*end, '\0') << fields[i];
      EXPECT_EQ(bits(back), bits(expected[i])) << fields[i] << " vs " << expected[i];
    }
  }
}

TEST(CsvWriter, NonFiniteValuesAreWritten) {
  std::ostringstream os;
  nsts::csv_writer csv(os);
  csv(state<1>{0.0, vector<1>(std::numeric_limits<double>::infinity()),
               vector<1>(std::numeric_limits<double>::quiet_NaN())});
  const auto fields = split(lines_of(os.str()).at(1));
  ASSERT_EQ(fields.size(), 3u);
  EXPECT_TRUE(std::isinf(std::strtod(fields[1].c_str(), nullptr))) << fields[1];
  EXPECT_TRUE(std::isnan(std::strtod(fields[2].c_str(), nullptr))) << fields[2];
}

TEST(CsvWriter, BadStreamThrows) {
  std::ostringstream bad;
  bad.setstate(std::ios::badbit);
  EXPECT_TRUE(throws_with([&] { nsts::csv_writer csv(bad); }, {"csv stream", "not writable"}));
  std::ostringstream failed;
  failed.setstate(std::ios::failbit);
  EXPECT_TRUE(throws_with([&] { nsts::csv_writer csv(failed); }, {"csv stream"}));
}

TEST(CsvWriter, OneRowPerObservationOfALoop) {
  nsts_test::stub_stepper s;
  auto x = nsts_test::initial_state(0.0);
  std::ostringstream os;
  nsts::csv_writer csv(os);
  const auto r = nsts::integrate_const(s, x, 1.0, 0.1, csv);
  const auto lines = lines_of(os.str());
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(r.steps + 2));  // header + n + 1 rows
  EXPECT_EQ(lines.front(), "t,q,v");
  EXPECT_EQ(split(lines.back()).at(0), "1");
  EXPECT_EQ(split(lines[4]).at(0), "0.30000000000000004");  // t₃ = 3·0.1, all 17 digits
}

// ---------------------------------------------------------------------------------------------
// energy_monitor

// m v' = f − k q on q ≥ 0 with m = 2, k = 3, f = 1:  E = ½·2·v² + ½·3·q² − q = v² + 1.5q² − q.
auto oscillator() {
  return nsts::make_system(
      nsts::constant_inertia<1>(2.0),
      nsts::make_linear_force<1>(vector<1>(1.0), nsts::matrix<1, 1>(0.0), nsts::matrix<1, 1>(3.0)),
      nsts::linear_constraints<1, 1>(nsts::matrix<1, 1>(1.0), vector<1>(0.0)),
      nsts::newton_impact_law<1>(1, 0.5));
}

TEST(EnergyMonitor, EnergiesAndLargestIncrease) {
  const auto model = oscillator();
  nsts::energy_monitor<decltype(model)> mon(model);
  EXPECT_TRUE(mon.energies().empty());
  EXPECT_EQ(mon.max_increase(), -std::numeric_limits<double>::infinity());
  // (q, v) → E: (0, 2) → 4, (0, 1) → 1, (1, 1) → 1.5, (0, 0) → 0.
  mon(state<1>{0.0, vector<1>(0.0), vector<1>(2.0)});
  EXPECT_EQ(mon.max_increase(), -std::numeric_limits<double>::infinity());  // one state
  mon(state<1>{0.1, vector<1>(0.0), vector<1>(1.0)});
  mon(state<1>{0.2, vector<1>(1.0), vector<1>(1.0)});
  mon(state<1>{0.3, vector<1>(0.0), vector<1>(0.0)});
  EXPECT_EQ(mon.energies(), (std::vector<double>{4.0, 1.0, 1.5, 0.0}));
  EXPECT_EQ(mon.max_increase(), 0.5);  // increments −3, +0.5, −1.5
}

TEST(EnergyMonitor, DecreasingEnergyHasNegativeLargestIncrease) {
  const auto model = oscillator();
  nsts::energy_monitor<decltype(model)> mon(model);
  for (double v : {3.0, 2.0, 1.5}) mon(state<1>{0.0, vector<1>(0.0), vector<1>(v)});
  EXPECT_EQ(mon.max_increase(), 2.25 - 4.0);  // −1.75, the smaller of the two decreases
  EXPECT_LT(mon.max_increase(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// observe_all

struct tagged_log {
  std::vector<std::string>* log;
  const char* tag;
  void operator()(const state<1>& x) {
    log->push_back(std::string(tag) + "@" + std::to_string(static_cast<int>(x.v(0))));
  }
};

TEST(ObserveAll, FansOutInOrder) {
  std::vector<std::string> log;
  tagged_log a{&log, "a"}, b{&log, "b"};
  auto both = nsts::observe_all(a, b);
  both(state<1>{0.0, vector<1>(0.0), vector<1>(1.0)});
  both(state<1>{0.1, vector<1>(0.0), vector<1>(2.0)});
  EXPECT_EQ(log, (std::vector<std::string>{"a@1", "b@1", "a@2", "b@2"}));
  std::vector<std::string> log2;
  tagged_log c{&log2, "c"}, d{&log2, "d"}, e{&log2, "e"};
  auto three = nsts::observe_all(e, c, d);  // the order given, not any other
  three(state<1>{0.0, vector<1>(0.0), vector<1>(7.0)});
  EXPECT_EQ(log2, (std::vector<std::string>{"e@7", "c@7", "d@7"}));
}

// observe_all ends the run when one of its observers returns false, after calling every one.
TEST(ObserveAll, StopsWhenOneObserverSaysSoAfterCallingEveryOne) {
  nsts_test::stub_stepper s;
  auto x = nsts_test::initial_state(0.0);
  nsts::trajectory<1> traj;
  const auto stop_at_two_tenths = [](const state<1>& y) { return y.t < 0.2 - 1e-12; };
  const auto r =
      nsts::integrate_const(s, x, 1.0, 0.1, nsts::observe_all(stop_at_two_tenths, traj));
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.stopped_by_observer);
  EXPECT_EQ(r.steps, 2);
  EXPECT_EQ(traj.size(), 3u);  // t = 0, 0.1 and the stopping state 0.2, recorded all the same
  EXPECT_DOUBLE_EQ(traj.times().back(), 0.2);
}

TEST(ObserveAll, HoldsReferencesToTheObservers) {
  nsts_test::stub_stepper s;
  auto x = nsts_test::initial_state(0.0);
  nsts::trajectory<1> traj;
  std::ostringstream os;
  nsts::csv_writer csv(os);
  const auto r = nsts::integrate_const(s, x, 0.5, 0.1, nsts::observe_all(traj, csv));
  // The originals received every observation (no copies were filled instead).
  EXPECT_EQ(traj.size(), static_cast<std::size_t>(r.steps + 1));
  EXPECT_EQ(lines_of(os.str()).size(), static_cast<std::size_t>(r.steps + 2));
  EXPECT_EQ(traj.times().back(), 0.5);
}

}  // namespace
