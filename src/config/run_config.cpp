#include "config/run_config.hpp"

#include "config/binding.hpp"

namespace biped::config {

namespace {

const char* kHeader =
    "# biped run config, resolved: every key, as loaded or defaulted.\n"
    "# Units as commented; angles in degrees.\n";

RunConfig load(Document doc, const std::vector<std::string>& overrides, std::string source_path) {
  RunConfig c;
  try {
    apply_overrides(doc, overrides);
    read_yaml(doc, c);
  } catch (const YAML::Exception& e) {
    // Not expected (the reader checks every node before use); a config error all the same.
    throw ConfigError(doc.origin.file.empty() ? "<config>" : doc.origin.file, "",
                      std::string("YAML error: ") + e.what());
  }
  // gait: exactly two of step_length, step_time and push_off_speed for each leg (App. B
  // reconstructs the third)
  for (int side = 0; side < 2; ++side) {
    const gait::LegDescriptors& d = c.gait.leg[side];
    const int given = (d.step_length_m ? 1 : 0) + (d.step_time_s ? 1 : 0) + (d.push_off_speed_m_per_s ? 1 : 0);
    if (given != 2) {
      throw ConfigError(doc.origin.file.empty() ? "<config>" : doc.origin.file,
                        side == 0 ? "gait.right" : "gait.left",
                        "got " + std::to_string(given) +
                            " of step_length, step_time, push_off_speed; expected exactly two (the "
                            "third is reconstructed, App. B; set the unwanted one to ~)");
    }
  }
  c.source_path = std::move(source_path);
  c.resolved_yaml = kHeader + run_config_yaml(c);
  return c;
}

}  // namespace

RunConfig default_run_config() { return load(parse_yaml_text("", "<defaults>"), {}, ""); }

RunConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return load(parse_yaml_text("", "<defaults>"), overrides, "");
  return load(parse_yaml_file(path), overrides, path);
}

RunConfig load_run_config_text(const std::string& yaml, const std::string& source_name,
                               const std::vector<std::string>& overrides) {
  return load(parse_yaml_text(yaml, source_name), overrides, source_name);
}

std::string run_config_yaml(const RunConfig& c, bool with_docs) { return write_yaml(c, with_docs); }

std::vector<KeyDoc> run_config_keys() { return list_keys(default_run_config()); }

}  // namespace biped::config
