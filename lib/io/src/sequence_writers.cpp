// Writers of the ECD layout. Numbers are written in the shortest form that parses back to the same
// double (std::to_chars), times with 9 decimals, so that writing then reading is exact.
#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "es/core/atomic_file.hpp"
#include "es/core/atomic_file.hpp"
#include "es/io/events_text.hpp"
#include "es/io/sequence.hpp"

namespace es::io {
namespace {

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

}  // namespace

EventsWriter::EventsWriter(const std::filesystem::path& events_txt) : out_(std::make_unique<es::AtomicFile>(events_txt)) {}

EventsWriter::~EventsWriter() = default;

void EventsWriter::append(const Event* events, std::size_t count) {
  // Formatted in pieces of 2^18 events (~8 MB of text): 10^8 events are ~3 GB, too much to hold.
  constexpr std::size_t kChunk = 1 << 18;
  for (std::size_t begin = 0; begin < count; begin += kChunk) {
    append_events_text(buffer_, events + begin, std::min(kChunk, count - begin));
    if (buffer_.size() >= kChunk * 32) flush();
  }
  count_ += count;
}

void EventsWriter::flush() {
  out_->write(buffer_);
  buffer_.clear();
}

void EventsWriter::commit() {
  flush();
  out_->commit();
}

void write_events(const std::filesystem::path& events_txt, const Events& events) {
  EventsWriter out(events_txt);
  out.append(events.data(), events.size());
  out.commit();
}

void write_imu(const std::filesystem::path& imu_txt, const ImuSamples& imu) {
  std::string text;
  text.reserve(imu.size() * 128);
  for (const auto& s : imu) {
    text += format_seconds(s.t);
    for (int i = 0; i < 3; ++i) text.push_back(' '), append_number(text, s.acc[i]);
    for (int i = 0; i < 3; ++i) text.push_back(' '), append_number(text, s.gyr[i]);
    text.push_back('\n');
  }
  write_file_atomic(imu_txt, text);
}

void write_images_txt(const std::filesystem::path& images_txt, const std::vector<ImageEntry>& images,
                      const std::filesystem::path& sequence_dir) {
  std::string text;
  for (const auto& image : images) {
    const std::filesystem::path relative =
        image.path.is_absolute() ? image.path.lexically_relative(std::filesystem::absolute(sequence_dir)) : image.path;
    const std::string name = relative.generic_string();
    if (name.empty() || name.find_first_of(" \t\r\n,") != std::string::npos) {
      throw std::invalid_argument("image path '" + image.path.string() +
                                  "' cannot be written to images.txt (empty, or holds a separator)");
    }
    text += format_seconds(image.t);
    text.push_back(' ');
    text += name;
    text.push_back('\n');
  }
  write_file_atomic(images_txt, text);
}

void write_calib(const std::filesystem::path& calib_txt, const PinholeRadtan& camera) {
  std::string text;
  const double values[9] = {camera.fx, camera.fy, camera.cx, camera.cy, camera.k1,
                            camera.k2, camera.p1, camera.p2, camera.k3};
  for (int i = 0; i < 9; ++i) {
    if (i > 0) text.push_back(' ');
    append_number(text, values[i]);
  }
  text.push_back('\n');
  write_file_atomic(calib_txt, text);
}

}  // namespace es::io
