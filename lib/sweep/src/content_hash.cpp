#include "es/sweep/content_hash.hpp"

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "es/core/atomic_file.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/sweep/sha256.hpp"

namespace es::sweep {
namespace {

std::string hash_stream(std::istream& in) {
  Sha256 sha;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    sha.update(std::string_view(buffer.data(), static_cast<std::size_t>(in.gcount())));
  }
  return to_hex(sha.finish());
}

}  // namespace

std::string file_content_hash(const std::filesystem::path& file, const std::filesystem::path& cache_dir) {
  const std::filesystem::path path = std::filesystem::absolute(file).lexically_normal();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path.string(), "cannot open file (missing or unreadable)");
  std::ostringstream stamp;
  stamp << path.string() << ' ' << st.st_size << ' ' << st.st_ino << ' ' << st.st_mtim.tv_sec << '.'
        << st.st_mtim.tv_nsec << ' ' << st.st_ctim.tv_sec << '.' << st.st_ctim.tv_nsec;
  const std::filesystem::path side =
      (cache_dir.empty() ? user_cache_dir() / "hashes" : cache_dir) / sha256_hex(path.string());
  {
    std::ifstream cached(side);
    std::string cached_stamp, digest;
    if (cached && std::getline(cached, cached_stamp) && std::getline(cached, digest) && cached_stamp == stamp.str() &&
        digest.size() == 64)
      return digest;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open file (missing or unreadable)");
  const std::string digest = hash_stream(in);
  try {
    write_file_atomic(side, stamp.str() + "\n" + digest + "\n");
  } catch (const std::exception&) {
    // A read-only cache only costs time: the digest is still right.
  }
  return digest;
}

std::string code_identity() {
  if (const char* forced = std::getenv("ES_CODE_IDENTITY"); forced && *forced) return forced;
  static const std::string identity = [] {
    std::ifstream exe("/proc/self/exe", std::ios::binary);
    if (!exe) throw std::runtime_error("cannot read /proc/self/exe for the code identity");
    return hash_stream(exe).substr(0, 16);
  }();
  return identity;
}

}  // namespace es::sweep
