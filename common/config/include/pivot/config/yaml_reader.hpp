#pragma once
// Strict YAML reading: every error names the file and the key path, unknown keys are errors
// (a typo must not silently fall back to a default).
#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace pivot {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class YamlReader {
 public:
  // Parses `path`; throws ConfigError if it cannot be read or parsed.
  static YamlReader from_file(const std::string& path);
  static YamlReader from_string(const std::string& text, const std::string& origin);

  YamlReader(YAML::Node node, std::string origin, std::string path);

  bool has(const std::string& key) const;
  YamlReader child(const std::string& key) const;  // required map entry
  std::vector<std::string> keys() const;           // keys of a map node
  // Throws if the map holds a key not in `allowed`.
  void only_keys(const std::set<std::string>& allowed) const;

  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  long integer(const std::string& key, long fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  Eigen::VectorXd vector(const std::string& key, int size) const;
  Eigen::VectorXd vector(const std::string& key, const Eigen::VectorXd& fallback) const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // Runs config.validate(); its std::invalid_argument becomes a ConfigError naming this file.
  template <class Config>
  const Config& validated(const Config& config) const {
    try {
      config.validate();
    } catch (const std::invalid_argument& e) {
      throw ConfigError(origin_ + ": " + e.what());
    }
    return config;
  }
  const std::string& origin() const { return origin_; }
  const YAML::Node& node() const { return node_; }

 private:
  std::string where(const std::string& key) const;
  YAML::Node node_;
  std::string origin_;
  std::string path_;
};

// Directory of the project's configs: $PIVOT_CONFIG_DIR, else the source tree's deploy/config.
std::string config_dir();
// `name` if it is a path that exists, else config_dir()/name.
std::string resolve_config(const std::string& name);

}  // namespace pivot
