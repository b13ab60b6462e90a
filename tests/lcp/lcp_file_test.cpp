// The LCP text format (nsts/lcp/lcp_file.hpp): what read_lcp accepts and refuses (each refusal
// naming the source and the entry), and write_lcp's round trip. tests/fuzz/lcp_file_fuzz.cpp
// checks the same properties on arbitrary bytes.

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <sstream>
#include <string>

#include "nsts_test_support.hpp"

#include <nsts/lcp/lcp_file.hpp>

namespace {

using nsts_test::expect_invalid;

nsts::lcp_problem<> read_text(const std::string& text) {
  std::istringstream in(text);
  return nsts::read_lcp(in, "case.lcp");
}

std::string write_text(const nsts::lcp_problem<>& p) {
  std::ostringstream out;
  nsts::write_lcp(out, p);
  return out.str();
}

TEST(LcpFile, ReadsTheFormatLineBreaksAnywhere) {
  const nsts::lcp_problem<> p = read_text("2 2 1\n1\n 2 -1e0   -0.5\n");
  ASSERT_EQ(p.M.rows(), 2);
  ASSERT_EQ(p.M.cols(), 2);
  EXPECT_EQ(p.M(0, 0), 2.0);
  EXPECT_EQ(p.M(0, 1), 1.0);
  EXPECT_EQ(p.M(1, 0), 1.0);
  EXPECT_EQ(p.M(1, 1), 2.0);
  EXPECT_EQ(p.q(0), -1.0);
  EXPECT_EQ(p.q(1), -0.5);
}

TEST(LcpFile, RefusesEachMalformedInputNamingIt) {
  expect_invalid([] { read_text(""); }, "case.lcp: empty");
  expect_invalid([] { read_text("2 1 2 3 4 5"); }, "case.lcp: n = 2 needs 6 numbers");
  expect_invalid([] { read_text("2 1 2 3 4 5 6 7 8"); }, "non-square 3 x 2");
  expect_invalid([] { read_text("1 1 x"); }, "case.lcp: entry 2 is not a finite number: 'x'");
  expect_invalid([] { read_text("1 nan -1"); }, "entry 1 is not a finite number: 'nan'");
  expect_invalid([] { read_text("1 1e400 -1"); }, "entry 1 is not a finite number: '1e400'");
  expect_invalid([] { read_text("1 1, -1"); }, "entry 1 is not a finite number: '1,'");
  expect_invalid([] { read_text("0"); }, "the dimension n = 0 must be a positive integer");
  expect_invalid([] { read_text("2.5 1"); }, "n = 2.5 must be a positive integer");
  expect_invalid([] { read_text("1e9"); }, "n = 1000000000 is above the limit 100000");
}

TEST(LcpFile, WriteThenReadIsTheSameProblemBitForBit) {
  nsts::lcp_problem<> p;
  p.M.resize(3, 3);
  p.M << 1.0 / 3.0, -0.0, 1e-300, std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::max(), -2.0, 0.1, 7.0, -1e300;
  p.q = Eigen::Vector3d(-1.0 / 7.0, 0.0, std::numeric_limits<double>::min());
  const std::string text = write_text(p);
  const nsts::lcp_problem<> back = read_text(text);
  ASSERT_EQ(back.M.rows(), 3);
  ASSERT_EQ(back.q.size(), 3);
  EXPECT_EQ(std::memcmp(back.M.data(), p.M.data(), 9 * sizeof(double)), 0) << text;
  EXPECT_EQ(std::memcmp(back.q.data(), p.q.data(), 3 * sizeof(double)), 0) << text;
  EXPECT_EQ(write_text(back), text);
}

TEST(LcpFile, WriteRefusesWhatReadWouldRefuse) {
  nsts::lcp_problem<> p;
  p.M = Eigen::MatrixXd::Identity(2, 2);
  p.q = Eigen::VectorXd::Zero(3);
  expect_invalid([&] { write_text(p); }, "q has size 3, expected 2");
  p.q = Eigen::VectorXd::Zero(2);
  p.M(1, 0) = nsts_test::nan;
  expect_invalid([&] { write_text(p); }, "M(1, 0) = nan: must be finite");
  p.M(1, 0) = 0.0;
  p.q(1) = nsts_test::inf;
  expect_invalid([&] { write_text(p); }, "q[1] = inf: must be finite");
  p.M.resize(0, 0);
  p.q.resize(0);
  expect_invalid([&] { write_text(p); }, "n = 0");
}

}  // namespace
