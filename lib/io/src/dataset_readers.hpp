#pragma once
// The readers of the archive forms behind open_dataset.
#include <filesystem>
#include <memory>

#include "es/io/dataset.hpp"

namespace es::io::detail {

std::unique_ptr<Dataset> open_zip_dataset(const std::filesystem::path& zip, ReaderThread reader_thread);
std::unique_ptr<Dataset> open_bag_dataset(const std::filesystem::path& bag, const BagTopics& topics);

}  // namespace es::io::detail
