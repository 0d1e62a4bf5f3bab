// es-convert IN OUT: a sequence from one form to another. IN is a directory of the ECD layout, a
// .zip of one, or a ROS bag; OUT ending in .bag is written as a ROS 1 bag (the ECD's topics and
// message types, for VINS-Mono, ESVO, EVO), anything else as an ECD-layout directory. Events are
// streamed; every stamp, event, IMU sample and pose reads back the same, to the nanosecond.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "es/core/cli.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/io/convert.hpp"
#include "es/io/dataset.hpp"
#include "es/io/sequence_sensor.hpp"

int main(int argc, char** argv) {
  return es::run_tool("es-convert", [&] {
    CLI::App app{"Convert a sequence between an ECD-layout directory, a .zip of one, and a ROS bag"};
    std::filesystem::path in, out;
    std::filesystem::path sequences_yaml = es::default_sequences_yaml();
    std::optional<int> width, height;
    es::io::BagWriteOptions bag;
    double message_ms = 10;
    app.add_option("IN", in, "sequence: directory, .zip or .bag")->required();
    app.add_option("OUT", out, "OUT.bag: a ROS bag; else an ECD-layout directory (created)")->required();
    app.add_option("--width", width, "sensor width (default: the catalog sensor of IN's name, else 240)");
    app.add_option("--height", height, "sensor height (default: the catalog sensor of IN's name, else 180)");
    es::add_catalog_flag(app, sequences_yaml)->capture_default_str();
    app.add_option("--compression", bag.compression, "bag chunks: none, bz2 or lz4")->capture_default_str();
    app.add_option("--event-message-ms", message_ms, "time spanned by one dvs_msgs/EventArray")->capture_default_str();
    app.add_option("--max-events-per-message", bag.max_events_per_message, "events in one EventArray at most")
        ->capture_default_str();
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    if (!(message_ms > 0)) throw es::InputError("--event-message-ms", "expected a positive time in ms");
    if (bag.max_events_per_message == 0) throw es::InputError("--max-events-per-message", "expected a positive count");
    bag.event_message_span = static_cast<es::Nanoseconds>(message_ms * 1e6);

    const es::io::Catalog catalog = es::io::Catalog::load(sequences_yaml);
    const es::io::SensorSize size = es::io::sensor_size_for(in, catalog, width, height);
    bag.topics = size.topics;
    const std::unique_ptr<es::io::Dataset> dataset = es::io::open_dataset(in, size.topics);
    std::error_code ec;
    if (std::filesystem::exists(out) && std::filesystem::equivalent(in, out, ec)) {
      throw es::InputError(out.string(), "the output is the input: expected another path");
    }
    const bool to_bag = out.extension() == ".bag";
    if (to_bag) {
      es::io::write_bag(*dataset, size.width, size.height, out, bag);
    } else {
      es::io::write_text_layout(*dataset, size.width, size.height, out);
    }
    std::printf("%s (%s) -> %s (%s)\n", in.string().c_str(), es::io::format_name(dataset->format()), out.string().c_str(),
                to_bag ? "bag" : "directory");
    return 0;
  });
}
