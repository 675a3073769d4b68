#pragma once
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

namespace beatfield {

using SettingValue = std::variant<bool, long long, double, std::string>;

// One study-file key ("section.name"): type (from the default's alternative), unit, allowed range
// or choices, and what it means.
struct SettingSpec {
  std::string key;
  SettingValue default_value;
  std::string unit;
  std::string help;
  double min = -1e300, max = 1e300; // numbers: inclusive range
  std::vector<std::string> choices; // strings: allowed values (empty: any)
};

// Builders that keep schema tables short and readable.
SettingSpec number_setting(std::string key, double value, std::string unit, double min, double max,
                           std::string help);
SettingSpec integer_setting(std::string key, long long value, long long min, long long max,
                            std::string help);
SettingSpec choice_setting(std::string key, std::string value, std::vector<std::string> choices,
                           std::string help);
SettingSpec flag_setting(std::string key, bool value, std::string help);
SettingSpec text_setting(std::string key, std::string value, std::string unit, std::string help);

class Schema {
public:
  Schema& add(SettingSpec spec);
  const SettingSpec* find(const std::string& key) const;
  const std::vector<SettingSpec>& specs() const { return specs_; }
  // Every key with type, unit, default, range and meaning, for `beatfield config --explain`.
  std::string explain() const;

private:
  std::vector<SettingSpec> specs_;
};

// Resolved settings: defaults, then the study file (TOML), then `--set section.key=value`
// overrides. Unknown keys, wrong types and out-of-range values throw Error naming the file (or
// "--set"), the key and what is allowed.
class Config {
public:
  static Config resolve(const Schema& schema, const std::filesystem::path& study_file,
                        const std::vector<std::string>& overrides);
  bool get_bool(const std::string& key) const;
  long long get_int(const std::string& key) const;
  double get_double(const std::string& key) const;
  const std::string& get_string(const std::string& key) const;
  nlohmann::json to_json() const; // nested by section, for the manifest
  std::string to_toml() const;    // a study file that reproduces this configuration

private:
  const SettingValue& at(const std::string& key) const;
  std::map<std::string, SettingValue> values_;
};

} // namespace beatfield
