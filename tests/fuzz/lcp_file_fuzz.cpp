// libFuzzer target: the LCP text format (nsts/lcp/lcp_file.hpp) on arbitrary bytes.
//
// - read_lcp either throws nsts::invalid_argument (any other exception, a crash or a sanitizer
//   report is a failure) or returns a problem with a square M of the stated size
//   1 ≤ n ≤ lcp_file_max_dimension, q of size n, every entry finite;
// - what it returns survives the round trip: read_lcp(write_lcp(p)) equals p bit for bit, and
//   writing that again gives the same text.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <nsts/lcp/lcp_file.hpp>

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "lcp_file_fuzz: %s\n", what);
  std::abort();
}

bool same_bits(const nsts::lcp_problem<>& a, const nsts::lcp_problem<>& b) {
  if (a.M.rows() != b.M.rows() || a.M.cols() != b.M.cols() || a.q.size() != b.q.size()) {
    return false;
  }
  return std::memcmp(a.M.data(), b.M.data(), sizeof(double) * static_cast<std::size_t>(a.M.size())) == 0 &&
         std::memcmp(a.q.data(), b.q.data(), sizeof(double) * static_cast<std::size_t>(a.q.size())) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  nsts::lcp_problem<> p;
  try {
    p = nsts::read_lcp(in, "input");
  } catch (const nsts::invalid_argument& e) {
    if (std::strncmp(e.what(), "input: ", 7) != 0) fail("a message that does not name the source");
    return 0;
  }
  const Eigen::Index n = p.q.size();
  if (n < 1 || n > nsts::lcp_file_max_dimension) fail("a dimension outside [1, max]");
  if (p.M.rows() != n || p.M.cols() != n) fail("M is not n x n");
  if (!p.M.allFinite() || !p.q.allFinite()) fail("a non-finite entry accepted");

  std::ostringstream out;
  nsts::write_lcp(out, p);
  if (!out) fail("write_lcp failed on a string stream");
  std::istringstream back(out.str());
  const nsts::lcp_problem<> again = nsts::read_lcp(back, "round trip");
  if (!same_bits(p, again)) fail("read_lcp(write_lcp(p)) differs from p");
  std::ostringstream out2;
  nsts::write_lcp(out2, again);
  if (out2.str() != out.str()) fail("writing the re-read problem gives another text");
  return 0;
}
