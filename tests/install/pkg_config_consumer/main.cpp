// A consumer built without CMake: one compiler call with `pkg-config --cflags nsts` (the
// install's include directory and, through `Requires: eigen3`, Eigen's); see run_step.cmake,
// step pkg_config. Small on purpose: it checks the flags, install.find_package checks the headers.
#include <nsts/core/types.hpp>
#include <nsts/version.hpp>

#include <cstdio>
#include <cstring>

int main() {
  if (std::strcmp(nsts::version_string, EXPECTED_NSTS_VERSION) != 0) {
    std::printf("nsts::version_string is %s, pkg-config says %s\n", nsts::version_string,
                EXPECTED_NSTS_VERSION);
    return 1;
  }
  const nsts::vector<3> ones = nsts::vector<3>::Ones();  // Eigen, found through eigen3.pc
  if (ones.sum() != 3.0) {
    std::printf("unexpected arithmetic: %g\n", ones.sum());
    return 1;
  }
  std::printf("nsts %s used through pkg-config\n", nsts::version_string);
  return 0;
}
