#pragma once
// The record framing of a ROS 1 bag (v2.0), checked before the storage library reads it: that
// library's header parser (ros::Header::parse) trusts each field's length and copies that many
// bytes past the end of a damaged header.
#include <filesystem>

namespace es::io::detail {

/// Walks the bag's records (and the records inside its uncompressed chunks): every record's header
/// length, each header field's length (in a connection record's data too, itself a header) and
/// every data length must lie within what encloses it, and the offsets the library seeks to (the
/// index position, each chunk's position, an uncompressed chunk's index entries) must start a
/// record. Throws InputError naming the bag and the byte offset
/// of the first record that fails. The records inside a compressed chunk are left to the library.
void check_bag_records(const std::filesystem::path& bag);

}  // namespace es::io::detail
