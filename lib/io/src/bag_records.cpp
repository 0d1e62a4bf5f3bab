#include "bag_records.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "es/core/error.hpp"

namespace es::io::detail {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::uint64_t kMagicSize = sizeof(kMagic) - 1;
constexpr std::uint8_t kOpChunk = 0x05;

constexpr std::uint8_t kOpFileHeader = 0x03;
constexpr std::uint8_t kOpIndexData = 0x04;
constexpr std::uint8_t kOpChunkInfo = 0x06;
constexpr std::uint8_t kOpConnection = 0x07;

class RecordWalker {
 public:
  explicit RecordWalker(const std::filesystem::path& bag) : bag_(bag), in_(bag, std::ios::binary) {}

  void walk_file() {
    if (!in_) throw InputError(bag_.string(), "cannot open the bag");
    in_.seekg(0, std::ios::end);
    const std::uint64_t size = static_cast<std::uint64_t>(in_.tellg());
    std::string magic(kMagicSize, '\0');
    if (size < kMagicSize || !read_at(0, magic.data(), kMagicSize) || magic != kMagic) {
      throw InputError(bag_.string(), "not a readable ROS bag: it does not start with #ROSBAG V2.0 (expected a "
                                      "complete, indexed ROS 1 bag, v2.0)");
    }
    walk(kMagicSize, size, true);
    // The library seeks to these offsets and parses a header there: each must start a record.
    for (const auto& [from, to] : positions_) {
      if (!top_records_.count(to)) bad(from, "it points at byte " + std::to_string(to) + ", where no record starts");
    }
  }

 private:
  struct Fields {
    int op = -1;
    std::string compression;
    std::optional<std::uint64_t> index_pos, chunk_pos;
    std::uint64_t size = 0;  // a chunk's uncompressed size
  };

  // The records in [begin, end): each a 4-byte header length, the header, a 4-byte data length,
  // the data. `top`: the file's own records (chunks are looked into; a chunk's records are not).
  void walk(std::uint64_t begin, std::uint64_t end, bool top) {
    std::uint64_t at = begin;
    std::set<std::uint64_t> chunk_records;  // offsets within the last uncompressed chunk's data
    bool chunk_uncompressed = false;
    std::uint64_t chunk_size = 0;
    while (at < end) {
      if (top) top_records_.insert(at);
      const std::uint64_t header_at = at + 4;
      const std::uint64_t header_size = length_at(at, end, "record header");
      const std::uint64_t data_at = header_at + header_size + 4;
      if (data_at > end) bad(at, "its header of " + std::to_string(header_size) + " bytes runs past the end");
      const Fields fields = read_fields(at, header_at, header_size);
      const std::uint64_t data_size = length_at(header_at + header_size, end, "record data");
      if (data_size > end - data_at) bad(at, "its data of " + std::to_string(data_size) + " bytes runs past the end");
      // A connection record's data is a header too (topic, type, md5sum, message definition).
      if (fields.op == kOpConnection) read_fields(at, data_at, data_size);
      if (top && fields.op == kOpFileHeader && fields.index_pos && *fields.index_pos != 0) {
        positions_.emplace_back(at, *fields.index_pos);
      }
      if (top && fields.op == kOpChunkInfo && fields.chunk_pos) positions_.emplace_back(at, *fields.chunk_pos);
      if (top && fields.op == kOpChunk) {
        chunk_uncompressed = fields.compression == "none";
        chunk_size = fields.size;
        chunk_records.clear();
        if (chunk_uncompressed) {
          records_ = &chunk_records;
          walk(data_at, data_at + data_size, false);
          records_ = nullptr;
        }
      }
      if (top && fields.op == kOpIndexData) check_index(at, data_at, data_size, chunk_uncompressed, chunk_size, chunk_records);
      if (!top && records_ != nullptr) records_->insert(at - begin);
      at = data_at + data_size;
    }
  }

  // An index data record (version 1): (u32 sec, u32 nsec, u32 offset) per message, offsets into
  // the (uncompressed) data of the chunk before it: where a record of that chunk starts, or for a
  // compressed chunk, whose records are not walked, at least room for a record's two lengths.
  void check_index(std::uint64_t at, std::uint64_t data_at, std::uint64_t data_size, bool chunk_uncompressed,
                   std::uint64_t chunk_size, const std::set<std::uint64_t>& chunk_records) {
    std::vector<char> data(data_size);
    if (!read_at(data_at, data.data(), data_size)) bad(at, "its data cannot be read");
    for (std::uint64_t p = 0; p + 12 <= data_size; p += 12) {
      std::uint32_t offset = 0;
      std::memcpy(&offset, data.data() + p + 8, 4);
      const bool fits = chunk_uncompressed ? chunk_records.count(offset) != 0 : offset + 8 <= chunk_size;
      if (!fits) {
        bad(at, "an index entry points at byte " + std::to_string(offset) + " of its chunk, where no record starts");
      }
    }
  }

  // Each field: a 4-byte length, then that many bytes NAME=VALUE, all within the header.
  Fields read_fields(std::uint64_t record_at, std::uint64_t header_at, std::uint64_t header_size) {
    header_.resize(header_size);
    if (!read_at(header_at, header_.data(), header_size)) bad(record_at, "its header cannot be read");
    Fields fields;
    std::uint64_t p = 0;
    while (p < header_size) {
      if (header_size - p < 4) bad(record_at, "a header field's length is cut off");
      std::uint32_t field_size = 0;
      std::memcpy(&field_size, header_.data() + p, 4);  // little-endian, as the format and x86
      p += 4;
      if (field_size > header_size - p) {
        bad(record_at, "a header field of " + std::to_string(field_size) + " bytes runs past its header");
      }
      const std::string field(header_.data() + p, field_size);
      const std::size_t equals = field.find('=');
      if (equals == std::string::npos) bad(record_at, "a header field without '='");
      const std::string name = field.substr(0, equals), value = field.substr(equals + 1);
      if (name == "op" && value.size() == 1) fields.op = static_cast<std::uint8_t>(value[0]);
      if (name == "compression") fields.compression = value;
      if (name == "size" && value.size() == 4) {
        std::uint32_t size = 0;
        std::memcpy(&size, value.data(), 4);
        fields.size = size;
      }
      if ((name == "index_pos" || name == "chunk_pos") && value.size() == 8) {
        std::uint64_t pos = 0;
        std::memcpy(&pos, value.data(), 8);
        (name == "index_pos" ? fields.index_pos : fields.chunk_pos) = pos;
      }
      p += field_size;
    }
    return fields;
  }

  std::uint64_t length_at(std::uint64_t at, std::uint64_t end, const char* what) {
    if (end - at < 4) bad(at, std::string("the length of its ") + what + " is cut off");
    std::uint32_t length = 0;
    if (!read_at(at, reinterpret_cast<char*>(&length), 4)) bad(at, "it cannot be read");
    return length;
  }

  bool read_at(std::uint64_t at, char* out, std::uint64_t n) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(out, static_cast<std::streamsize>(n));
    return static_cast<std::uint64_t>(in_.gcount()) == n;
  }

  [[noreturn]] void bad(std::uint64_t at, const std::string& what) const {
    // Worded as the library's own refusals are (dataset_bag.cpp): a cut-short bag is the usual cause.
    throw InputError(bag_.string(), "not a readable ROS bag: a damaged record at byte " + std::to_string(at) + ": " +
                                        what + " (expected a complete, indexed ROS 1 bag, v2.0; a bag cut short "
                                        "needs 'rosbag reindex')");
  }

  std::filesystem::path bag_;
  std::ifstream in_;
  std::vector<char> header_;
  std::set<std::uint64_t> top_records_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> positions_;  // (record, the offset it names)
  std::set<std::uint64_t>* records_ = nullptr;  // where a chunk's walk notes its records
};

}  // namespace

void check_bag_records(const std::filesystem::path& bag) { RecordWalker(bag).walk_file(); }

}  // namespace es::io::detail
