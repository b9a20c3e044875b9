#include "io/config.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/json.hpp"

namespace rockdem {

namespace fs = std::filesystem;

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = lo > -1e307, has_hi = hi < 1e307;
  if (has_lo && has_hi)
    return fmt::format("in {}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  if (has_lo) return fmt::format("{} {:g}", lo_open ? ">" : ">=", lo);
  if (has_hi) return fmt::format("{} {:g}", hi_open ? "<" : "<=", hi);
  return "finite";
}

namespace {

std::string node_text(const toml::node& n) {
  std::ostringstream s;
  if (auto v = n.as_string()) return JsonWriter::quote(v->get());
  // The shortest text that reads back as the value: 0.7, not toml++'s
  // 0.69999999999999996.
  if (auto f = n.as_floating_point()) {
    std::string t = fmt::format("{}", f->get());
    // A float stays one in the message (fmt writes 10000 for 1e4).
    if (t.find_first_of(".eEni") == std::string::npos) t += ".0";
    return t;
  }
  n.visit([&](auto&& x) { s << x; });
  return s.str();
}

// Copies a parsed value into a table under key.
void assign(toml::table& t, const std::string& key, const toml::node& n) {
  if (auto v = n.as_integer())
    t.insert_or_assign(key, v->get());
  else if (auto f = n.as_floating_point())
    t.insert_or_assign(key, f->get());
  else if (auto b = n.as_boolean())
    t.insert_or_assign(key, b->get());
  else if (auto s = n.as_string())
    t.insert_or_assign(key, s->get());
  else if (auto a = n.as_array())
    t.insert_or_assign(key, *a);
  else if (auto tb = n.as_table())
    t.insert_or_assign(key, *tb);
}

}  // namespace

Config Config::load(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("cannot open config file '{}': {}", path, std::strerror(errno)));
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path, overrides);
}

Config Config::parse(std::string_view text, const std::string& source,
                     const std::vector<std::string>& overrides) {
  Config c;
  c.source_ = source;
  // TOML allows no control characters but tab, LF and CR; refusing them here
  // also keeps them from toml++ 3.3, which asserts on a NUL inside a key
  // (found by fuzz/fuzz_config.cpp).
  std::size_t line = 1, column = 1;
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if ((u < 0x20 && u != '\t' && u != '\n' && u != '\r') || u == 0x7f)
      throw Error(fmt::format("{}:{}:{}: control character 0x{:02x} is not allowed in TOML", source,
                              line, column, u));
    if (ch == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  try {
    c.table_ = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}:{}:{}: {}", source, e.source().begin.line, e.source().begin.column,
                            e.description()));
  }
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    const auto dot = o.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
        dot + 1 == eq)
      throw Error(fmt::format("--set '{}': expected section.key=value", o));
    const std::string section = o.substr(0, dot), key = o.substr(dot + 1, eq - dot - 1);
    const std::string value = o.substr(eq + 1);
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      parsed.insert_or_assign("v", value);  // a bare word: a string
    }
    toml::node* existing = c.table_.get(section);
    if (existing && !existing->is_table())
      throw Error(fmt::format("--set '{}': '{}' is not a section", o, section));
    if (!existing) c.table_.insert_or_assign(section, toml::table{});
    assign(*c.table_.get(section)->as_table(), key, *parsed.get("v"));
    c.overridden_.insert({section, key});
  }
  return c;
}

std::string Config::where(std::string_view section, std::string_view key) const {
  if (overridden_.count({std::string(section), std::string(key)}))
    return fmt::format("--set {}.{}", section, key);
  return fmt::format("{}: [{}] {}", source_, section, key);
}

const toml::node* Config::find(std::string_view section, std::string_view key) const {
  const toml::node* s = table_.get(section);
  if (!s || !s->is_table()) return nullptr;
  return s->as_table()->get(key);
}

bool Config::has(std::string_view section, std::string_view key) const {
  return find(section, key) != nullptr;
}

void Config::fail(std::string_view section, std::string_view key, const toml::node& n,
                  std::string_view problem) const {
  throw Error(fmt::format("{} = {}: {}", where(section, key), node_text(n), problem));
}

void Config::remember(std::string_view section, std::string_view key, std::string toml_value,
                      std::string json_value) {
  known_.insert({std::string(section), std::string(key)});
  auto& rows = resolved_[std::string(section)];
  if (rows.empty())
    if (std::find(section_order_.begin(), section_order_.end(), section) == section_order_.end())
      section_order_.emplace_back(section);
  for (auto& r : rows)
    if (r[0] == key) {
      r[1] = std::move(toml_value);
      r[2] = std::move(json_value);
      return;
    }
  rows.push_back({std::string(key), std::move(toml_value), std::move(json_value)});
}

double Config::number(std::string_view section, std::string_view key, double fallback,
                      const Range& r) {
  const auto v = optional_number(section, key, r);
  const double x = v ? *v : fallback;
  if (!v) remember(section, key, fmt::format("{:.12g}", x), fmt::format("{:.12g}", x));
  return x;
}

std::optional<double> Config::optional_number(std::string_view section, std::string_view key,
                                              const Range& r) {
  known_.insert({std::string(section), std::string(key)});
  const toml::node* n = find(section, key);
  if (!n) return std::nullopt;
  double x;
  if (auto i = n->as_integer())
    x = static_cast<double>(i->get());
  else if (auto f = n->as_floating_point())
    x = f->get();
  else
    fail(section, key, *n, "must be a number");
  if (!r.contains(x)) fail(section, key, *n, "must be " + r.describe());
  remember(section, key, fmt::format("{:.12g}", x), fmt::format("{:.12g}", x));
  return x;
}

std::int64_t Config::integer(std::string_view section, std::string_view key, std::int64_t fallback,
                             const Range& r) {
  const toml::node* n = find(section, key);
  std::int64_t x = fallback;
  if (n) {
    if (auto i = n->as_integer())
      x = i->get();
    else if (auto f = n->as_floating_point();
             f && std::isfinite(f->get()) && f->get() == std::floor(f->get()))
      fail(section, key, *n,
           fmt::format("must be an integer: write {:.0f} (TOML reads a number with a decimal "
                       "point or an exponent, 1e4 too, as a float)",
                       f->get()));
    else
      fail(section, key, *n, "must be an integer");
    if (!r.contains(static_cast<double>(x))) fail(section, key, *n, "must be " + r.describe());
  }
  remember(section, key, std::to_string(x), std::to_string(x));
  return x;
}

std::string Config::text(std::string_view section, std::string_view key, std::string_view fallback,
                         const std::vector<std::string>& allowed) {
  const toml::node* n = find(section, key);
  std::string x(fallback);
  if (n) {
    if (auto s = n->as_string())
      x = s->get();
    else
      fail(section, key, *n, "must be a string");
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), x) == allowed.end())
      fail(section, key, *n, fmt::format("must be one of {}", fmt::join(allowed, ", ")));
  }
  remember(section, key, JsonWriter::quote(x), JsonWriter::quote(x));
  return x;
}

std::string Config::path(std::string_view section, std::string_view key) {
  std::string given = text(section, key, "");
  const fs::path folder = fs::path(source_).parent_path();
  if (given.empty() || fs::path(given).is_absolute() || folder.empty() ||
      overridden_.count({std::string(section), std::string(key)}))
    return given;
  const fs::path beside = folder / given;
  if (!fs::exists(beside) && fs::exists(given)) return given;
  std::string used = fs::absolute(beside).lexically_normal().string();
  remember(section, key, JsonWriter::quote(used), JsonWriter::quote(used));
  return used;
}

bool Config::flag(std::string_view section, std::string_view key, bool fallback) {
  const toml::node* n = find(section, key);
  bool x = fallback;
  if (n) {
    if (auto b = n->as_boolean())
      x = b->get();
    else
      fail(section, key, *n, "must be true or false");
  }
  remember(section, key, x ? "true" : "false", x ? "true" : "false");
  return x;
}

std::vector<double> Config::numbers(std::string_view section, std::string_view key,
                                    const std::vector<double>& fallback, const Range& r) {
  const toml::node* n = find(section, key);
  std::vector<double> x = fallback;
  if (n) {
    const toml::array* a = n->as_array();
    if (!a) fail(section, key, *n, "must be an array of numbers");
    x.clear();
    for (const toml::node& e : *a) {
      double v;
      if (auto i = e.as_integer())
        v = static_cast<double>(i->get());
      else if (auto f = e.as_floating_point())
        v = f->get();
      else
        fail(section, key, *n, "must be an array of numbers");
      if (!r.contains(v))
        fail(section, key, *n, fmt::format("every value must be {}", r.describe()));
      x.push_back(v);
    }
  }
  std::vector<std::string> items;
  items.reserve(x.size());
  for (double v : x) items.push_back(fmt::format("{:.12g}", v));
  const std::string list = fmt::format("[{}]", fmt::join(items, ", "));
  remember(section, key, list, list);
  return x;
}

void Config::reject_unknown() const {
  for (auto&& [skey, snode] : table_) {
    const std::string section(skey.str());
    bool section_known = false;
    std::vector<std::string> keys;
    for (const auto& [s, k] : known_)
      if (s == section) {
        section_known = true;
        keys.push_back(k);
      }
    if (!section_known) {
      std::set<std::string> sections;
      for (const auto& [s, k] : known_) sections.insert(s);
      // Blame the --set argument that made the section, if one did.
      std::string origin = source_;
      if (snode.is_table())
        for (auto&& [k, v] : *snode.as_table())
          if (overridden_.count({section, std::string(k.str())})) {
            origin = fmt::format("--set {}.{}", section, k.str());
            break;
          }
      throw Error(fmt::format("{}: unknown section [{}] (known sections: {})", origin, section,
                              fmt::join(sections, ", ")));
    }
    if (!snode.is_table())
      throw Error(fmt::format("{}: '{}' must be a section [{}]", source_, section, section));
    for (auto&& [k, v] : *snode.as_table()) {
      const std::string key(k.str());
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
        const std::string origin = overridden_.count({section, key})
                                       ? fmt::format("--set {}.{}", section, key)
                                       : fmt::format("{}: [{}] {}", source_, section, key);
        throw Error(fmt::format("{}: unknown key (known keys of [{}]: {})", origin, section,
                                fmt::join(keys, ", ")));
      }
    }
  }
}

std::string Config::resolved_toml() const {
  std::string out;
  for (const std::string& s : section_order_) {
    out += fmt::format("[{}]\n", s);
    for (const auto& r : resolved_.at(s)) out += fmt::format("{} = {}\n", r[0], r[1]);
    out += "\n";
  }
  return out;
}

std::string Config::resolved_json() const {
  JsonWriter w;
  w.begin_object();
  for (const std::string& s : section_order_) {
    w.key(s).begin_object();
    for (const auto& r : resolved_.at(s)) w.key(r[0]).raw(r[2]);
    w.end_object();
  }
  w.end_object();
  return w.str();
}

std::vector<std::string> Config::resolved_entries() const {
  std::vector<std::string> out;
  for (const std::string& s : section_order_)
    for (const auto& r : resolved_.at(s)) out.push_back(fmt::format("{}.{} = {}", s, r[0], r[1]));
  return out;
}

std::vector<std::string> changed_entries(const std::vector<std::string>& before,
                                         const std::vector<std::string>& after,
                                         const std::vector<std::string>& ignore) {
  const auto split = [&](const std::vector<std::string>& entries) {
    std::map<std::string, std::string> values;
    for (const std::string& e : entries) {
      const std::size_t eq = e.find(" = ");
      const std::string key = e.substr(0, eq);
      if (std::none_of(ignore.begin(), ignore.end(),
                       [&](const std::string& p) { return key.rfind(p, 0) == 0; }))
        values[key] = eq == std::string::npos ? "" : e.substr(eq + 3);
    }
    return values;
  };
  const std::map<std::string, std::string> a = split(before), b = split(after);
  std::vector<std::string> out;
  for (const auto& [key, value] : b) {
    const auto old = a.find(key);
    if (old == a.end())
      out.push_back(fmt::format("{}: (not set) -> {}", key, value));
    else if (old->second != value)
      out.push_back(fmt::format("{}: {} -> {}", key, old->second, value));
  }
  for (const auto& [key, value] : a)
    if (b.find(key) == b.end()) out.push_back(fmt::format("{}: {} -> (not set)", key, value));
  return out;
}

std::string without_comment_lines(const std::string& toml) {
  std::string out;
  std::istringstream in(toml);
  for (std::string line; std::getline(in, line);)
    if (line.empty() || line[0] != '#') out += line + "\n";
  return out;
}

}  // namespace rockdem
