#pragma once
// Errors in configuration files name the file, the key and the problem.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace aramis::model {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The root of the shipped data (models/, shaders/): $ARAMIS_DATA_DIR if set,
// else the source tree the binary was built from, else <exe>/../share/aramis.
std::filesystem::path dataDir();

// Resolves a model reference: an existing path is used as is; a bare name
// ("melfa6sl") is looked up as <dataDir>/models/<kind>/<name>.json.
std::filesystem::path resolveModel(const std::string& kind, const std::string& name_or_path);

}  // namespace aramis::model
