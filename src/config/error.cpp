#include "config/error.hpp"

#include <utility>

namespace biped::config {

ConfigError::ConfigError(std::string where, std::string key, std::string problem)
    : std::runtime_error(where + ": " + (key.empty() ? std::string() : key + ": ") + problem),
      where_(std::move(where)),
      key_(std::move(key)),
      problem_(std::move(problem)) {}

}  // namespace biped::config
