// The main() of every es test binary. CTest runs each test case in its own process, two at a time
// (-j2), and many tests write scratch files under temp_directory_path(); so each process gets a
// private TMPDIR, made fresh here and removed at exit (kept when ES_KEEP_TEST_TMP is set, for
// looking at what a failing test wrote). Child processes (the tools under test) inherit it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const char* base = std::getenv("TMPDIR");
  std::string templ = std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/es-test-XXXXXX";
  if (mkdtemp(templ.data()) == nullptr) {
    std::cerr << "test_main: cannot create a private temporary directory under " << templ << "\n";
    return 1;
  }
  setenv("TMPDIR", templ.c_str(), 1);
  const int status = RUN_ALL_TESTS();
  if (std::getenv("ES_KEEP_TEST_TMP") == nullptr) {
    std::error_code ec;
    std::filesystem::remove_all(templ, ec);
  } else {
    std::cerr << "test_main: scratch files kept in " << templ << "\n";
  }
  return status;
}
