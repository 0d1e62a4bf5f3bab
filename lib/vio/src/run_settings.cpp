#include "es/vio/run_settings.hpp"

#include "es/core/error.hpp"
#include "es/io/sequence_sensor.hpp"

namespace es::vio {

namespace {
/// The sensor of data the catalog does not name: the DAVIS240C of every ECD sequence.
constexpr const char* kDefaultSensor = "DAVIS240C";
}  // namespace

FrameKind parse_frame_kind(const std::string& text, const std::string& where) {
  if (text == "events") return FrameKind::events;
  if (text == "images") return FrameKind::images;
  throw InputError(where, "frames: expected events or images, got '" + text + "'");
}

std::string to_string(FrameKind kind) { return kind == FrameKind::events ? "events" : "images"; }

RunOverrides overrides_from_files(FrameKind frames, const std::string& settings_file, const std::string& vio_file) {
  RunOverrides overrides;
  overrides.frames = frames;
  if (!settings_file.empty()) overrides.accumulator = accumulator::read_settings_file(settings_file);
  overrides.accumulator_file = settings_file;
  overrides.vio = read_vio_overrides(vio_file);
  overrides.vio_file = vio_file;
  return overrides;
}

std::string sequence_for_directory(const io::Catalog& catalog, const std::filesystem::path& dir) {
  const io::SequenceEntry* entry = io::catalog_entry_for(dir, catalog);
  return entry ? entry->name : std::string();
}

RunSettings resolve(const io::Catalog& catalog, const std::string& sequence, const RunOverrides& overrides) {
  RunSettings settings;
  const io::SequenceEntry* entry = sequence.empty() ? nullptr : catalog.find(sequence);
  if (entry) settings.sequence = entry->name;
  settings.sensor = catalog.sensor(!overrides.sensor.empty() ? overrides.sensor : entry ? entry->sensor : kDefaultSensor);
  settings.frames = overrides.frames;
  const accumulator::AccumulatorSettings base = entry ? accumulator::settings_for_sequence(catalog, entry->name)
                                                      : accumulator::settings_for_unknown_sequence(catalog);
  settings.accumulator = overrides.accumulator && !overrides.accumulator.IsNull()
                             ? accumulator::settings_from_yaml(overrides.accumulator, overrides.accumulator_file, base)
                             : base;
  settings.vio = make_vio_config(catalog, settings.sensor.name, overrides.vio, overrides.vio_file, to_string(settings.frames));
  // Compensation moves a slice's events before they are drawn; the other decays draw older slices
  // too, which a slice's own turn does not fit. Asked for in the caller's file, that is an error;
  // from the catalog's events: map (set for the Table 2 frames, all step decay), a sweep over the
  // decay functions takes their frames as they are, and the resolved settings and the note say so.
  if (settings.frames == FrameKind::events && settings.vio.compensate_rotation &&
      settings.accumulator.decay_function != accumulator::DecayFunction::step) {
    const bool asked = overrides.vio && overrides.vio.IsMap() && overrides.vio["compensate_rotation"];
    if (asked) {
      const std::string file = !overrides.accumulator_file.empty() ? overrides.accumulator_file : overrides.vio_file;
      throw InputError(file, "compensate_rotation: true needs decay_function: step (the frame shows its slice alone)");
    }
    settings.vio.compensate_rotation = false;
    settings.notes.push_back("compensate_rotation is off: the catalog turns it on for step decay, and decay_function is " +
                             accumulator::to_string(settings.accumulator.decay_function));
  }
  return settings;
}

YAML::Node to_yaml(const RunSettings& settings) {
  YAML::Node n;
  n["sequence"] = settings.sequence;
  n["sensor"] = settings.sensor.name;
  n["width"] = settings.sensor.width;
  n["height"] = settings.sensor.height;
  n["frames"] = to_string(settings.frames);
  n["accumulator"] = accumulator::to_yaml(settings.accumulator);
  n["vio"] = to_yaml(settings.vio);
  return n;
}

}  // namespace es::vio
