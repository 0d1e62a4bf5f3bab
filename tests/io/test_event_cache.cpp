// The binary event cache: hits, invalidation when events.txt changes, a read-only dataset
// directory, recovery from damaged cache files, and its bound (least recently used removed first).
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "es/io/event_cache.hpp"
#include "es/io/events_text.hpp"
#include "es/io/sequence.hpp"
#include "test_io_fixture.hpp"

namespace es::io {
namespace {

class EventCache : public testing::ScratchDir {
 protected:
  void SetUp() override {
    ScratchDir::SetUp();
    options_.cache_dir = dir() / "cache";
    std::filesystem::create_directories(dir() / "seq");
    events_txt_ = dir() / "seq" / "events.txt";
  }
  std::filesystem::path cache_file() const {
    return event_cache_file(options_.cache_dir, event_cache_key(events_txt_, options_.width, options_.height));
  }
  ReadOptions options_;
  std::filesystem::path events_txt_;
};

bool same(const Events& a, const Events& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].t != b[i].t || a[i].x != b[i].x || a[i].y != b[i].y || a[i].polarity != b[i].polarity) return false;
  }
  return true;
}

TEST_F(EventCache, WrittenOnFirstReadAndUsedOnTheSecond) {
  write("seq/events.txt", "0.1 1 2 1\n0.2 3 4 0\n");
  const Events first = read_events(events_txt_, options_);
  ASSERT_TRUE(std::filesystem::exists(cache_file()));
  EXPECT_EQ(cache_file().parent_path(), options_.cache_dir);
  // The cache, not the text, answers the second read: proven by a cache that holds other events
  // for the same key.
  const Events other = {{5, 6, 7, 1}};
  write_event_cache(cache_file(), event_cache_key(events_txt_, 240, 180), other);
  EXPECT_TRUE(same(read_events(events_txt_, options_), other));
  EXPECT_TRUE(same(first, parse_events_text("0.1 1 2 1\n0.2 3 4 0\n", "x", 240, 180)));
}

TEST_F(EventCache, NoCacheNeitherReadsNorWrites) {
  write("seq/events.txt", "0.1 1 2 1\n");
  options_.use_cache = false;
  EXPECT_EQ(read_events(events_txt_, options_).size(), 1u);
  EXPECT_FALSE(std::filesystem::exists(options_.cache_dir));
}

TEST_F(EventCache, InvalidatedWhenTheSizeChanges) {
  write("seq/events.txt", "0.1 1 2 1\n");
  EXPECT_EQ(read_events(events_txt_, options_).size(), 1u);
  write("seq/events.txt", "0.1 1 2 1\n0.2 1 2 1\n");
  EXPECT_EQ(read_events(events_txt_, options_).size(), 2u);
}

TEST_F(EventCache, InvalidatedWhenOnlyTheMtimeChanges) {
  write("seq/events.txt", "0.1 1 2 1\n");
  EXPECT_EQ(read_events(events_txt_, options_).front().x, 1);
  write("seq/events.txt", "0.1 9 2 1\n");  // same size
  const auto later = std::filesystem::last_write_time(events_txt_) + std::chrono::seconds(2);
  std::filesystem::last_write_time(events_txt_, later);
  EXPECT_EQ(read_events(events_txt_, options_).front().x, 9);
}

TEST_F(EventCache, KeyedBySensorSize) {
  write("seq/events.txt", "0.1 300 2 1\n");
  options_.width = 346;
  options_.height = 260;
  EXPECT_EQ(read_events(events_txt_, options_).size(), 1u);
  options_.width = 240;
  options_.height = 180;
  testing::expect_input_error([&] { read_events(events_txt_, options_); }, 1, "[0, 240)");
}

TEST_F(EventCache, ReadOnlyDatasetDirectory) {
  write("seq/events.txt", "0.1 1 2 1\n0.2 3 4 0\n");
  std::filesystem::permissions(dir() / "seq", std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  EXPECT_EQ(read_events(events_txt_, options_).size(), 2u);
  EXPECT_EQ(read_events(events_txt_, options_).size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(cache_file()));
  std::size_t in_dataset = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir() / "seq")) in_dataset += entry.is_regular_file();
  EXPECT_EQ(in_dataset, 1u) << "nothing may be written beside events.txt";
}

TEST_F(EventCache, UnwritableCacheDirectoryStillReads) {
  write("seq/events.txt", "0.1 1 2 1\n");
  write("cache", "a file where the cache directory should be");
  EXPECT_EQ(read_events(events_txt_, options_).size(), 1u);
}

TEST_F(EventCache, DamagedCacheFilesAreReparsed) {
  write("seq/events.txt", "0.1 1 2 1\n0.2 3 4 0\n0.3 5 6 1\n");
  const Events expected = read_events(events_txt_, options_);
  std::string good;
  {
    std::ifstream in(cache_file(), std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto damaged_read = [&](const std::string& bytes) {
    std::ofstream(cache_file(), std::ios::binary | std::ios::trunc) << bytes;
    return read_events(events_txt_, options_);
  };
  EXPECT_TRUE(same(damaged_read(good.substr(0, good.size() - 5)), expected)) << "truncated payload";
  EXPECT_TRUE(same(damaged_read(good + "extra"), expected)) << "overlong";
  EXPECT_TRUE(same(damaged_read(good.substr(0, 10)), expected)) << "truncated header";
  EXPECT_TRUE(same(damaged_read(""), expected)) << "empty";
  std::string bad_magic = good;
  bad_magic[0] = 'X';
  EXPECT_TRUE(same(damaged_read(bad_magic), expected)) << "magic";
  std::string bad_count = good;
  bad_count[16] ^= 0x40;  // the count field: the checksum and the size check catch it
  EXPECT_TRUE(same(damaged_read(bad_count), expected)) << "count";
  std::string bad_version = good;
  bad_version[8] ^= 1;
  EXPECT_TRUE(same(damaged_read(bad_version), expected)) << "version";
  // Each failed load re-parsed and rewrote the cache: it is whole again.
  EXPECT_TRUE(load_event_cache(cache_file(), event_cache_key(events_txt_, 240, 180)).has_value());
}

TEST_F(EventCache, BadTextIsReportedNotCached) {
  write("seq/events.txt", "0.1 1 2 1\n0.2 3 4 5\n");
  testing::expect_input_error([&] { read_events(events_txt_, options_); }, 2, "polarity");
  EXPECT_FALSE(std::filesystem::exists(cache_file()));
  testing::expect_input_error([&] { read_events(events_txt_, options_); }, 2, "polarity");
}

// Sets an environment variable for one test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }

 private:
  const char* name_;
};

// A cache file of `bytes` bytes last written `age_s` seconds ago.
void cache_entry(const std::filesystem::path& file, std::size_t bytes, int age_s) {
  std::ofstream(file, std::ios::binary) << std::string(bytes, 'x');
  std::filesystem::last_write_time(file, std::filesystem::file_time_type::clock::now() - std::chrono::seconds(age_s));
}

TEST_F(EventCache, PruneRemovesTheLeastRecentlyUsedUntilUnderTheBound) {
  const std::filesystem::path cache = options_.cache_dir;
  std::filesystem::create_directories(cache);
  cache_entry(cache / "a.events", 100, 40);  // the oldest, but the one kept
  cache_entry(cache / "b.events", 100, 30);
  cache_entry(cache / "c.events", 100, 20);
  cache_entry(cache / "d.events", 100, 10);
  cache_entry(cache / "notes.txt", 1000, 50);  // not a cache file: neither counted nor removed
  // 400 bytes of cache files against a bound of 250: b then c go (oldest first, a is kept).
  EXPECT_EQ(prune_event_cache(cache, 250, cache / "a.events"), 2u);
  EXPECT_TRUE(std::filesystem::exists(cache / "a.events"));
  EXPECT_FALSE(std::filesystem::exists(cache / "b.events"));
  EXPECT_FALSE(std::filesystem::exists(cache / "c.events"));
  EXPECT_TRUE(std::filesystem::exists(cache / "d.events"));
  EXPECT_TRUE(std::filesystem::exists(cache / "notes.txt"));
  EXPECT_EQ(prune_event_cache(cache, 250, cache / "a.events"), 0u);  // already under it
  EXPECT_EQ(prune_event_cache(cache, 0, cache / "a.events"), 1u);    // never the kept one
  EXPECT_TRUE(std::filesystem::exists(cache / "a.events"));
  EXPECT_EQ(prune_event_cache(dir() / "absent", 0, {}), 0u);
}

TEST_F(EventCache, ReadingKeepsTheCacheWithinItsBoundAndAHitRefreshesAFile) {
  write("seq/events.txt", "0.1 1 2 1\n0.2 3 4 0\n");
  std::filesystem::create_directories(dir() / "seq2");
  write("seq2/events.txt", "0.1 5 6 1\n");
  std::filesystem::create_directories(dir() / "seq3");
  write("seq3/events.txt", "0.3 7 8 0\n");
  auto file_of = [&](const std::string& seq) {
    return event_cache_file(options_.cache_dir, event_cache_key(dir() / seq / "events.txt", options_.width, options_.height));
  };
  read_events(dir() / "seq/events.txt", options_);
  read_events(dir() / "seq2/events.txt", options_);
  ASSERT_TRUE(std::filesystem::exists(file_of("seq")));
  ASSERT_TRUE(std::filesystem::exists(file_of("seq2")));
  // Both made old, then seq read again: the hit makes its file the newest.
  for (const char* seq : {"seq", "seq2"}) {
    std::filesystem::last_write_time(file_of(seq), std::filesystem::file_time_type::clock::now() - std::chrono::hours(1));
  }
  read_events(dir() / "seq/events.txt", options_);
  // A bound that holds two of the three files: publishing seq3's removes seq2's, the least recently used.
  const std::uintmax_t two = std::filesystem::file_size(file_of("seq")) + std::filesystem::file_size(file_of("seq2"));
  char gib[64];
  std::snprintf(gib, sizeof gib, "%.17g", static_cast<double>(two) / (1024.0 * 1024.0 * 1024.0));
  const ScopedEnv bound("ES_EVENT_CACHE_MAX_GB", gib);
  ASSERT_LE(event_cache_max_bytes(), two);
  ASSERT_GT(event_cache_max_bytes(), two - 16);
  const Events third = read_events(dir() / "seq3/events.txt", options_);
  EXPECT_EQ(third.size(), 1u);
  EXPECT_TRUE(std::filesystem::exists(file_of("seq3")));
  EXPECT_TRUE(std::filesystem::exists(file_of("seq")));
  EXPECT_FALSE(std::filesystem::exists(file_of("seq2")));
}

TEST(EventCacheBound, ReadFromTheEnvironment) {
  constexpr std::uint64_t kGiB = 1024ull * 1024ull * 1024ull;
  ::unsetenv("ES_EVENT_CACHE_MAX_GB");
  EXPECT_EQ(event_cache_max_bytes(), 16 * kGiB);
  {
    const ScopedEnv env("ES_EVENT_CACHE_MAX_GB", "2.5");
    EXPECT_EQ(event_cache_max_bytes(), 5 * kGiB / 2);
  }
  for (const char* bad : {"abc", "0", "-1", "2GB", "nan"}) {
    const ScopedEnv env("ES_EVENT_CACHE_MAX_GB", bad);
    EXPECT_THROW(event_cache_max_bytes(), InputError) << bad;
  }
}

TEST_F(EventCache, ABadBoundIsAnInputErrorWhenTheStreamOpens) {
  write("seq/events.txt", "0.1 1 2 1\n");
  read_events(events_txt_, options_);  // cached
  const ScopedEnv env("ES_EVENT_CACHE_MAX_GB", "lots");
  EXPECT_THROW(read_events(events_txt_, options_), InputError);  // a hit too
  std::filesystem::remove(cache_file());
  EXPECT_THROW(read_events(events_txt_, options_), InputError);  // a miss
  EXPECT_FALSE(std::filesystem::exists(cache_file()));
}

}  // namespace
}  // namespace es::io
