// Any form of a sequence to the ECD text layout.
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "es/core/atomic_file.hpp"
#include "es/core/error.hpp"
#include "es/io/convert.hpp"
#include "es/io/tum.hpp"

namespace es::io {

void write_text_layout(const Dataset& in, int width, int height, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  if (in.has_events()) {
    EventsWriter writer(dir / "events.txt");
    const std::unique_ptr<EventStream> events = in.events(width, height, {});
    Events batch;
    while (events->next(batch)) writer.append(batch.data(), batch.size());
    writer.commit();
  }
  if (in.has_imu()) write_imu(dir / "imu.txt", in.imu());
  if (in.has_groundtruth()) write_tum(dir / "groundtruth.txt", in.groundtruth(false), true);
  if (in.has_calib()) write_calib(dir / "calib.txt", in.calib(width, height));
  if (in.has_images()) {
    std::vector<ImageEntry> images = in.images();
    std::vector<ImageEntry> written;
    written.reserve(images.size());
    std::filesystem::create_directories(dir / "images");
    cv::Mat gray;
    std::vector<unsigned char> png;
    for (std::size_t i = 0; i < images.size(); ++i) {
      load_image_gray(images[i], gray);
      char name[40];
      std::snprintf(name, sizeof name, "images/frame_%08zu.png", i);
      if (!cv::imencode(".png", gray, png)) throw std::runtime_error(std::string("cannot encode ") + name);
      write_file_atomic(dir / name, std::string(png.begin(), png.end()));
      written.emplace_back(images[i].t, name);
    }
    write_images_txt(dir / "images.txt", written, dir);
  }
}

}  // namespace es::io
