#include "core/config.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>
#include <toml++/toml.h>

namespace beatfield {
namespace {

const char* type_name(const SettingValue& v) {
  switch (v.index()) {
  case 0:
    return "boolean";
  case 1:
    return "integer";
  case 2:
    return "number";
  default:
    return "string";
  }
}

std::string show(const SettingValue& v) {
  std::ostringstream s;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>)
          s << (x ? "true" : "false");
        else if constexpr (std::is_same_v<T, std::string>) {
          s << '"';
          for (char ch : x)
            s << (ch == '"' || ch == '\\' ? "\\" : "") << ch; // TOML basic-string escapes
          s << '"';
        } else if constexpr (std::is_same_v<T, double>) {
          char buf[32];
          std::string t(buf, std::to_chars(buf, buf + sizeof buf, x).ptr); // shortest exact form
          if (t.find_first_of(".eEn") == std::string::npos) t += ".0";     // stays a TOML float
          s << t;
        } else
          s << x;
      },
      v);
  return s.str();
}

std::string allowed(const SettingSpec& spec) {
  std::ostringstream s;
  s << type_name(spec.default_value);
  if (!spec.unit.empty()) s << " [" << spec.unit << "]";
  if (!spec.choices.empty()) {
    s << " one of";
    for (const auto& c : spec.choices) s << " " << c;
  } else if (spec.default_value.index() == 1 || spec.default_value.index() == 2) {
    if (spec.min > -1e300 || spec.max < 1e300) s << " in [" << spec.min << ", " << spec.max << "]";
  }
  return s.str();
}

// Checks a candidate value against its spec (integers are accepted where numbers are expected).
SettingValue checked(const SettingSpec& spec, SettingValue v, const std::string& where) {
  if (spec.default_value.index() == 2 && v.index() == 1)
    v = static_cast<double>(std::get<long long>(v));
  if (v.index() != spec.default_value.index())
    throw Error(where + ": key '" + spec.key + "' must be " + allowed(spec) + ", got " +
                type_name(v) + " " + show(v));
  if (v.index() == 1 || v.index() == 2) {
    const double x =
        v.index() == 1 ? static_cast<double>(std::get<long long>(v)) : std::get<double>(v);
    if (!(x >= spec.min && x <= spec.max))
      throw Error(where + ": key '" + spec.key + "' = " + show(v) +
                  " is out of range; allowed: " + allowed(spec));
  }
  if (v.index() == 3 && !spec.choices.empty() &&
      std::find(spec.choices.begin(), spec.choices.end(), std::get<std::string>(v)) ==
          spec.choices.end())
    throw Error(where + ": key '" + spec.key + "' = " + show(v) +
                " is not allowed; allowed: " + allowed(spec));
  return v;
}

const SettingSpec& known(const Schema& schema, const std::string& key, const std::string& where) {
  if (const SettingSpec* s = schema.find(key)) return *s;
  std::string section = key.substr(0, key.find('.')), near;
  for (const auto& s : schema.specs())
    if (s.key.rfind(section + ".", 0) == 0) near += (near.empty() ? "" : ", ") + s.key;
  throw Error(where + ": unknown key '" + key + "'" +
              (near.empty() ? " (see `beatfield config --explain`)"
                            : " (keys of [" + section + "]: " + near + ")"));
}

void read_table(const Schema& schema, const toml::table& table, const std::string& prefix,
                const std::string& where, std::map<std::string, SettingValue>& values) {
  for (const auto& [k, node] : table) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      read_table(schema, *sub, key, where, values);
      continue;
    }
    const SettingSpec& spec = known(schema, key, where);
    SettingValue v;
    if (auto b = node.value_exact<bool>())
      v = *b;
    else if (auto i = node.value_exact<int64_t>())
      v = static_cast<long long>(*i);
    else if (auto d = node.value_exact<double>())
      v = *d;
    else if (auto s = node.value_exact<std::string>())
      v = *s;
    else
      throw Error(where + ": key '" + key + "' must be " + allowed(spec) +
                  " (arrays and dates are not settings)");
    values[key] = checked(spec, v, where);
  }
}

// Parses the text of `--set key=value` as the spec's type.
SettingValue parse_override(const SettingSpec& spec, const std::string& text) {
  const std::string where = "--set " + spec.key + "=" + text;
  auto number = [&]<class T>(T) -> T {
    T x{};
    auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (ec != std::errc() || p != text.data() + text.size())
      throw Error(where + ": key '" + spec.key + "' must be " + allowed(spec) + ", got '" + text +
                  "'");
    return x;
  };
  switch (spec.default_value.index()) {
  case 0:
    if (text == "true" || text == "false") return text == "true";
    throw Error(where + ": key '" + spec.key + "' must be true or false, got '" + text + "'");
  case 1:
    return number(0LL);
  case 2:
    return number(0.0);
  default:
    return text;
  }
}

} // namespace

SettingSpec number_setting(std::string key, double value, std::string unit, double min, double max,
                           std::string help) {
  return {std::move(key), value, std::move(unit), std::move(help), min, max, {}};
}
SettingSpec integer_setting(std::string key, long long value, long long min, long long max,
                            std::string help) {
  return {std::move(key),           value, "", std::move(help), static_cast<double>(min),
          static_cast<double>(max), {}};
}
SettingSpec choice_setting(std::string key, std::string value, std::vector<std::string> choices,
                           std::string help) {
  return {std::move(key), std::move(value), "", std::move(help), -1e300, 1e300, std::move(choices)};
}
SettingSpec flag_setting(std::string key, bool value, std::string help) {
  return {std::move(key), value, "", std::move(help), -1e300, 1e300, {}};
}

SettingSpec text_setting(std::string key, std::string value, std::string unit, std::string help) {
  return {std::move(key), std::move(value), std::move(unit), std::move(help), -1e300, 1e300, {}};
}

Schema& Schema::add(SettingSpec spec) {
  if (find(spec.key)) throw Error("schema: key '" + spec.key + "' is defined twice");
  specs_.push_back(std::move(spec));
  return *this;
}

const SettingSpec* Schema::find(const std::string& key) const {
  for (const auto& s : specs_)
    if (s.key == key) return &s;
  return nullptr;
}

std::string Schema::explain() const {
  std::ostringstream s;
  std::string section;
  for (const auto& spec : specs_) {
    const std::string sec = spec.key.substr(0, spec.key.find('.'));
    if (sec != section) s << (section.empty() ? "" : "\n") << "[" << sec << "]\n", section = sec;
    s << "  " << spec.key << " = " << show(spec.default_value) << "\n      " << allowed(spec)
      << ". " << spec.help << "\n";
  }
  return s.str();
}

Config Config::resolve(const Schema& schema, const std::filesystem::path& study_file,
                       const std::vector<std::string>& overrides) {
  Config c;
  for (const auto& spec : schema.specs()) c.values_[spec.key] = spec.default_value;
  if (!study_file.empty()) {
    toml::table table;
    try {
      table = toml::parse_file(study_file.string());
    } catch (const toml::parse_error& e) {
      std::ostringstream s;
      s << study_file.string() << ":" << e.source().begin.line << ": " << e.description();
      throw Error(s.str());
    }
    read_table(schema, table, "", study_file.string(), c.values_);
  }
  for (const auto& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error("--set " + o + ": expected section.key=value");
    const std::string key = o.substr(0, eq);
    const SettingSpec& spec = known(schema, key, "--set " + o);
    c.values_[key] = checked(spec, parse_override(spec, o.substr(eq + 1)), "--set " + o);
  }
  return c;
}

const SettingValue& Config::at(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw Error("internal: setting '" + key + "' is not in the schema");
  return it->second;
}

bool Config::get_bool(const std::string& key) const {
  return std::get<bool>(at(key));
}
long long Config::get_int(const std::string& key) const {
  return std::get<long long>(at(key));
}
double Config::get_double(const std::string& key) const {
  return std::get<double>(at(key));
}
const std::string& Config::get_string(const std::string& key) const {
  return std::get<std::string>(at(key));
}

nlohmann::json Config::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, v] : values_) {
    nlohmann::json* node = &j;
    std::string rest = key;
    for (size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1))
      node = &(*node)[rest.substr(0, dot)];
    std::visit([&](const auto& x) { (*node)[rest] = x; }, v);
  }
  return j;
}

std::string Config::to_toml() const {
  std::ostringstream s;
  std::string section;
  for (const auto& [key, v] : values_) {
    const size_t dot = key.rfind('.');
    const std::string sec = key.substr(0, dot);
    if (sec != section) s << (section.empty() ? "" : "\n") << "[" << sec << "]\n", section = sec;
    s << key.substr(dot + 1) << " = " << show(v) << "\n";
  }
  return s.str();
}

} // namespace beatfield
