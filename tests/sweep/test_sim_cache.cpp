// The bound of the sweep's rendered twins (prune_sim_cache) and the LRU rule under it and the event
// cache (io::prune_least_recently_used), against hand-made caches.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "es/core/error.hpp"
#include "es/io/cache_bound.hpp"
#include "es/sweep/pipeline.hpp"
#include "sweep_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using es::sweep::testing_support::fresh_dir;
using es::sweep::testing_support::write_text;

// A twin as materialize_sim_twin leaves it: its lock, `bytes` of output and, once complete, its
// `rendered` marker dated `age_s` seconds ago.
void make_twin(const fs::path& dir, int bytes, int age_s, bool complete = true) {
  write_text(dir / "lock", "");
  write_text(dir / "events.txt", std::string(static_cast<std::size_t>(bytes), 'e'));
  if (!complete) return;
  write_text(dir / "rendered", "config.yaml\n");
  fs::last_write_time(dir / "rendered", fs::file_time_type::clock::now() - std::chrono::seconds(age_s));
}

TEST(SimCache, RemovesTheLeastRecentlyUsedTwinsUntilUnderTheBound) {
  const fs::path cache = fresh_dir("sim_cache");
  make_twin(cache / "a", 1000, 40);
  make_twin(cache / "b", 1000, 30);
  make_twin(cache / "c", 1000, 20);
  make_twin(cache / "d", 1000, 10);
  // Each twin is 1000 bytes of output plus its marker (12 bytes): 4048 in all. Room for two.
  EXPECT_EQ(es::sweep::prune_sim_cache(cache, cache / "d", 2100), 2u);
  EXPECT_FALSE(fs::exists(cache / "a"));
  EXPECT_FALSE(fs::exists(cache / "b"));
  EXPECT_TRUE(fs::exists(cache / "c"));
  EXPECT_TRUE(fs::exists(cache / "d"));
  EXPECT_EQ(es::sweep::prune_sim_cache(cache, cache / "d", 0), 1u);  // never `keep`
  EXPECT_TRUE(fs::exists(cache / "d"));
  EXPECT_EQ(es::sweep::prune_sim_cache(cache / "absent", {}, 0), 0u);
  fs::remove_all(cache);
}

TEST(SimCache, NeverTakesATwinBeingRenderedOrLockedByAnotherWorker) {
  const fs::path cache = fresh_dir("sim_cache_locked");
  make_twin(cache / "old_locked", 1000, 50);
  make_twin(cache / "rendering", 1000, 0, false);
  make_twin(cache / "new", 1000, 10);
  const int fd = ::open((cache / "old_locked" / "lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);  // a worker holds it (flock locks are per open file)
  EXPECT_EQ(es::sweep::prune_sim_cache(cache, {}, 0), 1u);
  EXPECT_TRUE(fs::exists(cache / "old_locked"));
  EXPECT_TRUE(fs::exists(cache / "rendering"));
  EXPECT_FALSE(fs::exists(cache / "new"));
  ::close(fd);
  EXPECT_EQ(es::sweep::prune_sim_cache(cache, {}, 0), 1u);  // released: now it goes
  EXPECT_FALSE(fs::exists(cache / "old_locked"));
  fs::remove_all(cache);
}

TEST(CacheBound, LeastRecentlyUsedFirstByNameOnTiesAndWhatStaysIsCounted) {
  const auto t0 = fs::file_time_type::clock::now();
  std::vector<es::io::CacheEntry> entries = {{"/c/z", t0, 10}, {"/c/y", t0, 10}, {"/c/old", t0 - std::chrono::hours(1), 10},
                                             {"/c/held", t0 - std::chrono::hours(2), 10}};
  std::vector<std::string> removed;
  const auto remove = [&](const es::io::CacheEntry& e) {
    if (e.path.filename() == "held") return false;  // another process holds it
    removed.push_back(e.path.filename().string());
    return true;
  };
  // 40 bytes, bound 15: "held" stays (and is counted), then "old", then "y" before "z" by name.
  EXPECT_EQ(es::io::prune_least_recently_used(entries, 15, {}, remove), 3u);
  EXPECT_EQ(removed, (std::vector<std::string>{"old", "y", "z"}));
  removed.clear();
  EXPECT_EQ(es::io::prune_least_recently_used(entries, 15, "/c/y", remove), 2u);
  EXPECT_EQ(removed, (std::vector<std::string>{"old", "z"}));
}

TEST(CacheBound, ReadFromTheEnvironmentOrAnInputErrorNamingTheVariable) {
  ::unsetenv("ES_TEST_CACHE_MAX_GB");
  EXPECT_EQ(es::io::cache_max_bytes_from_environment("ES_TEST_CACHE_MAX_GB", 2), 2ull << 30);
  ::setenv("ES_TEST_CACHE_MAX_GB", "0.5", 1);
  EXPECT_EQ(es::io::cache_max_bytes_from_environment("ES_TEST_CACHE_MAX_GB", 2), 1ull << 29);
  for (const char* bad : {"0", "-1", "lots", "1e9"}) {
    ::setenv("ES_TEST_CACHE_MAX_GB", bad, 1);
    try {
      es::io::cache_max_bytes_from_environment("ES_TEST_CACHE_MAX_GB", 2);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const es::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("ES_TEST_CACHE_MAX_GB"), std::string::npos) << e.what();
    }
  }
  ::unsetenv("ES_TEST_CACHE_MAX_GB");
}

}  // namespace
