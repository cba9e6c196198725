#include "pivot/config/yaml_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#ifndef PIVOT_DEFAULT_CONFIG_DIR
#define PIVOT_DEFAULT_CONFIG_DIR "deploy/config"
#endif

namespace pivot {

YamlReader YamlReader::from_file(const std::string& path) {
  try {
    return YamlReader(YAML::LoadFile(path), path, "");
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

YamlReader YamlReader::from_string(const std::string& text, const std::string& origin) {
  try {
    return YamlReader(YAML::Load(text), origin, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

YamlReader::YamlReader(YAML::Node node, std::string origin, std::string path)
    : node_(std::move(node)), origin_(std::move(origin)), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    throw ConfigError(origin_ + ": '" + (path_.empty() ? "<top>" : path_) + "' must be a map");
}

std::string YamlReader::where(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void YamlReader::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(origin_ + ": '" + where(key) + "' " + what);
}

bool YamlReader::has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }

YamlReader YamlReader::child(const std::string& key) const {
  if (!has(key)) fail(key, "is missing");
  return YamlReader(node_[key], origin_, where(key));
}

std::vector<std::string> YamlReader::keys() const {
  std::vector<std::string> out;
  if (node_ && node_.IsMap())
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar())  // `? {a: 1}: x`, `[a, b]: x`: YAML allows them, no config has them
        throw ConfigError(origin_ + ": '" + (path_.empty() ? "<top>" : path_) + "' has a key that is not plain text (a list or a map)");
      out.push_back(kv.first.as<std::string>());
    }
  return out;
}

void YamlReader::only_keys(const std::set<std::string>& allowed) const {
  for (const std::string& k : keys())
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(k, "is not a known key (known: " + list + ")");
    }
}

double YamlReader::number(const std::string& key) const {
  if (!has(key)) fail(key, "is missing");
  double v;
  try {
    v = node_[key].as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a number");
  }
  if (!std::isfinite(v)) fail(key, "must be finite");
  return v;
}
double YamlReader::number(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }

long YamlReader::integer(const std::string& key, long fallback) const {
  if (!has(key)) return fallback;
  try {
    return node_[key].as<long>();
  } catch (const YAML::Exception&) {
    fail(key, "must be an integer");
  }
}

bool YamlReader::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false");
  }
}

std::string YamlReader::text(const std::string& key) const {
  if (!has(key)) fail(key, "is missing");
  if (!node_[key].IsScalar()) fail(key, "must be a string");
  return node_[key].as<std::string>();
}
std::string YamlReader::text(const std::string& key, const std::string& fallback) const { return has(key) ? text(key) : fallback; }

Eigen::VectorXd YamlReader::vector(const std::string& key, int size) const {
  if (!has(key)) fail(key, "is missing");
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || static_cast<int>(n.size()) != size) fail(key, "must be a list of " + std::to_string(size) + " numbers");
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) {
    try {
      v(i) = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "must be a list of " + std::to_string(size) + " numbers");
    }
    if (!std::isfinite(v(i))) fail(key, "must hold finite numbers");
  }
  return v;
}
Eigen::VectorXd YamlReader::vector(const std::string& key, const Eigen::VectorXd& fallback) const {
  return has(key) ? vector(key, static_cast<int>(fallback.size())) : fallback;
}

std::string config_dir() {
  if (const char* d = std::getenv("PIVOT_CONFIG_DIR"); d && *d) return d;
  return PIVOT_DEFAULT_CONFIG_DIR;
}

std::string resolve_config(const std::string& name) {
  if (std::filesystem::exists(name)) return name;
  return (std::filesystem::path(config_dir()) / name).string();
}

}  // namespace pivot
