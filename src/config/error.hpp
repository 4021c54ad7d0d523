#pragma once
// The one exception of the config layer: a user-facing error that says where, which key,
// what was given and what was expected.
//
//   configs/bad.yaml:7:14: joints.left_knee.stiffness: got "-5"; expected a number ≥ 0 (N m/rad)
//   --set body.mas=70: body.mas: unknown key; did you mean "mass"?
//   configs/missing.yaml: cannot read the config file (No such file or directory)
//
// `where` is `file:line:column` (1-based), `file` alone when no position applies, or
// `--set <argument>` for a command-line override. `key` is the dotted key (empty when the
// error is about the whole file). The library throws it; only the app turns it into an exit
// code (app::kExitBadInput).
#include <stdexcept>
#include <string>

namespace biped::config {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string where, std::string key, std::string problem);

  const std::string& where() const { return where_; }      // "file:line:col", "file" or "--set k=v"
  const std::string& key() const { return key_; }          // dotted key, may be empty
  const std::string& problem() const { return problem_; }  // "got ...; expected ..."

 private:
  std::string where_;
  std::string key_;
  std::string problem_;
};

}  // namespace biped::config
