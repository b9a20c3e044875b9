// Reading TOML configuration with the checks a user deserves: every key is
// read through a typed getter with its default and its allowed range, so an
// unknown key, a wrong type or an out-of-range value is an Error that names
// the file, the section, the key and the value; and the values actually
// used (defaults included) can be written back out (the resolved config).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace rockdem {

// Allowed range of a number: lo <(=) x <(=) hi.
struct Range {
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false;
  static Range any() { return {}; }
  static Range positive() { return {0.0, 1e308, true, false}; }
  static Range non_negative() { return {0.0, 1e308, false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open_closed(double a, double b) { return {a, b, true, false}; }
  static Range open(double a, double b) { return {a, b, true, true}; }
  static Range at_least(double a) { return {a, 1e308, false, false}; }
  bool contains(double x) const;
  std::string describe() const;
};

class Config {
 public:
  // Parses the file, then applies overrides "section.key=value" (the value
  // in TOML syntax; anything that does not parse is taken as a string).
  static Config load(const std::string& path, const std::vector<std::string>& overrides = {});
  static Config parse(std::string_view text, const std::string& source,
                      const std::vector<std::string>& overrides = {});

  double number(std::string_view section, std::string_view key, double fallback, const Range& r);
  std::optional<double> optional_number(std::string_view section, std::string_view key,
                                        const Range& r);
  std::int64_t integer(std::string_view section, std::string_view key, std::int64_t fallback,
                       const Range& r);
  std::string text(std::string_view section, std::string_view key, std::string_view fallback,
                   const std::vector<std::string>& allowed = {});
  bool flag(std::string_view section, std::string_view key, bool fallback);
  // A file's path (default ""): a relative one given in the config file is
  // taken from that file's folder (as calibrate's base from its targets
  // file), unless it is found only from the working directory (as earlier
  // builds read it); one given by --set from the working directory. The
  // resolved config records the path used.
  std::string path(std::string_view section, std::string_view key);
  std::vector<double> numbers(std::string_view section, std::string_view key,
                              const std::vector<double>& fallback, const Range& r);
  bool has(std::string_view section, std::string_view key) const;

  // Throws on any key or section no getter asked for.
  void reject_unknown() const;

  // The resolved configuration (every key read, with the value used) as TOML.
  std::string resolved_toml() const;
  // ... and as a JSON object.
  std::string resolved_json() const;
  // ... and as "section.key = value" entries, in the same order.
  std::vector<std::string> resolved_entries() const;

  const std::string& source() const { return source_; }
  // An Error message prefix that says where (section, key) came from.
  std::string where(std::string_view section, std::string_view key) const;

 private:
  const toml::node* find(std::string_view section, std::string_view key) const;
  void remember(std::string_view section, std::string_view key, std::string toml_value,
                std::string json_value);
  [[noreturn]] void fail(std::string_view section, std::string_view key, const toml::node& n,
                         std::string_view problem) const;

  toml::table table_;
  std::string source_;
  std::set<std::pair<std::string, std::string>> overridden_;
  std::set<std::pair<std::string, std::string>> known_;
  // section -> ordered (key, toml value, json value)
  std::vector<std::string> section_order_;
  std::map<std::string, std::vector<std::vector<std::string>>> resolved_;
};

// A resolved config's text without its comment lines: what two runs compare
// to know they ran the same config (a run's config.toml names in a comment
// the thread count, which does not change its results).
std::string without_comment_lines(const std::string& toml);

// The entries of `after` whose value is not that of `before` (or that only
// one of them has), as "section.key: old -> new", for resolved_entries()
// lists; keys starting with a prefix of `ignore` ("output.", or a whole key)
// are not compared.
std::vector<std::string> changed_entries(const std::vector<std::string>& before,
                                         const std::vector<std::string>& after,
                                         const std::vector<std::string>& ignore);

}  // namespace rockdem
