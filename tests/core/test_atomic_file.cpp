#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "es/core/atomic_file.hpp"

TEST(AtomicFile, ReplacesWholeAndLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "es_test_atomic";
  std::filesystem::remove_all(dir);
  const auto path = dir / "sub" / "out.txt";
  es::write_file_atomic(path, "first");
  es::write_file_atomic(path, "second");
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "second");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir / "sub")) ++files;
  EXPECT_EQ(files, 1);
}
