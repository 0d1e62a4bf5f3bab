// Run keys that cannot go stale: a key changes with the resolved settings (the catalog's estimator
// block included), with the content of every input file (even rewritten at the same size and
// mtime), and with the code identity; with nothing changed, nothing reruns.
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/sweep/content_hash.hpp"
#include "es/sweep/executor.hpp"
#include "es/sweep/fake_run.hpp"
#include "es/sweep/grid.hpp"
#include "es/sweep/plan.hpp"
#include "sweep_fixture.hpp"

namespace es::sweep {
namespace {

using namespace testing_support;

std::vector<std::string> keys_of(const Plan& plan) {
  std::vector<std::string> keys;
  for (const auto& run : plan.runs) keys.push_back(run.key);
  return keys;
}

std::string grid_text(const std::filesystem::path& data_root) {
  return "sequences: [poster_6dof]\nsource: data\ndata_root: " + data_root.string() +
         "\naxes: {accumulator.event_contribution: [0.2, 0.33]}\n";
}

/// A copy of the repository's catalog with `from` replaced by `to` (which must occur).
io::Catalog edited_catalog(const std::filesystem::path& dir, const std::string& from, const std::string& to) {
  std::string text = read_text(default_sequences_yaml());
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  // sim_twin paths are relative to the catalog: keep them valid by writing beside configs/.
  return io::Catalog::load(write_text(dir / "sequences.yaml", text));
}

class RunKeys : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fresh_dir("keys_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    seq_ = dir_ / "data" / "poster_6dof";
    write_text(seq_ / "events.txt", "0.001 1 2 1\n0.002 3 4 0\n");
    write_text(seq_ / "imu.txt", "0.001 0 0 9.81 0 0 0\n");
    write_text(seq_ / "groundtruth.txt", "0.001 0 0 0 0 0 0 1\n");
    grid_file_ = write_text(dir_ / "grid.yaml", grid_text(dir_ / "data"));
  }
  Plan plan(const io::Catalog& c = catalog(), const std::string& version = "v") const {
    return make_plan(load_grid(grid_file_, c), c, "fake", version);
  }
  std::filesystem::path dir_, seq_, grid_file_;
};

TEST_F(RunKeys, NothingChangedNothingReruns) {
  const Plan first = plan();
  EXPECT_EQ(keys_of(first), keys_of(plan()));
  const ExecuteSummary ran = execute(dir_ / "sweep", first, fake_run);
  EXPECT_EQ(ran.ran, 2u);
  const ExecuteSummary again = execute(dir_ / "sweep", plan(), fake_run);
  EXPECT_EQ(again.ran, 0u);
  EXPECT_EQ(again.skipped, 2u);
}

TEST_F(RunKeys, ACatalogEstimatorValueChangesEveryKey) {
  const Plan before = plan();
  execute(dir_ / "sweep", before, fake_run);
  const io::Catalog c = edited_catalog(dir_, "max_num_iterations: ", "max_num_iterations: 1");
  const Plan after = plan(c);
  for (std::size_t i = 0; i < before.runs.size(); ++i) EXPECT_NE(before.runs[i].key, after.runs[i].key);
  EXPECT_EQ(execute(dir_ / "sweep", after, fake_run).ran, 2u);
  // The manifest records the resolved value.
  EXPECT_NE(after.runs[0].settings.at("resolved").at("vio").at("max_num_iterations"),
            before.runs[0].settings.at("resolved").at("vio").at("max_num_iterations"));
}

TEST_F(RunKeys, ACatalogSensorValueChangesEveryKey) {
  const Plan before = plan();
  const io::Catalog c = edited_catalog(dir_, "fx: 200.9354865692783", "fx: 201.0");
  EXPECT_NE(before.runs[0].key, plan(c).runs[0].key);
}

TEST_F(RunKeys, AnInputRewrittenAtTheSameSizeAndMtimeChangesTheKey) {
  const std::string before = plan().runs[0].key;
  const auto mtime = std::filesystem::last_write_time(seq_ / "events.txt");
  write_text(seq_ / "events.txt", "0.001 1 2 1\n0.002 3 5 0\n");  // same size, one byte differs
  std::filesystem::last_write_time(seq_ / "events.txt", mtime);
  EXPECT_NE(before, plan().runs[0].key);
}

TEST_F(RunKeys, ADifferentBuildChangesEveryKey) {
  EXPECT_NE(keys_of(plan(catalog(), "v")), keys_of(plan(catalog(), "w")));
  // What make_plan's default version holds: the code identity, which ES_CODE_IDENTITY stands in for.
  ::setenv("ES_CODE_IDENTITY", "build-a", 1);
  const std::string a = es_version();
  ::setenv("ES_CODE_IDENTITY", "build-b", 1);
  const std::string b = es_version();
  ::unsetenv("ES_CODE_IDENTITY");
  EXPECT_NE(a, b);
  EXPECT_NE(a.find("build-a"), std::string::npos);
  // Without the override it is the hash of this test binary: 16 hex digits, stable within a build.
  EXPECT_EQ(code_identity().size(), 16u);
  EXPECT_EQ(code_identity(), code_identity());
}

TEST_F(RunKeys, ContentHashesAreCachedAndRecomputedOnAnyWrite) {
  const std::filesystem::path cache = dir_ / "hashes";
  const std::filesystem::path file = write_text(dir_ / "f.txt", "abc");
  // SHA-256("abc"), FIPS 180-2 appendix B.1.
  EXPECT_EQ(file_content_hash(file, cache), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(cache), {}), 1);
  EXPECT_EQ(file_content_hash(file, cache), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  write_text(file, "abd");
  EXPECT_NE(file_content_hash(file, cache), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_THROW(file_content_hash(dir_ / "missing.txt", cache), InputError);
}

TEST(PlanValidation, ABadAxisValueIsAnErrorAtPlanTimeNamingGridAxisAndValue) {
  const std::filesystem::path dir = fresh_dir("plan_bad_value");
  const std::filesystem::path file = write_text(
      dir / "grid.yaml", "sequences: [poster_6dof]\naxes:\n  accumulator.polarity: [rectify, bogus]\n");
  try {
    make_plan(load_grid(file, catalog()), catalog(), "fake", "v");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string() + ":3"), std::string::npos) << message;
    EXPECT_NE(message.find("accumulator.polarity"), std::string::npos) << message;
    EXPECT_NE(message.find("bogus"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace es::sweep
