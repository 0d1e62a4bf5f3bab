#pragma once
// SHA-256 (FIPS 180-4) for run keys: a run is identified by a hash of its inputs, its resolved
// settings and the es version, so a sweep started again recognises the runs it has finished.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace es::sweep {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view bytes);
  /// The digest of everything updated so far; the object must not be updated afterwards.
  std::array<std::uint8_t, 32> finish();

 private:
  void compress(const std::uint8_t* block);

  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

/// Lower-case hex digest of `bytes`.
std::string sha256_hex(std::string_view bytes);
/// Lower-case hex of a digest.
std::string to_hex(const std::array<std::uint8_t, 32>& digest);

}  // namespace es::sweep
