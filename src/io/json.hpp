// A small JSON writer: enough for summaries and fits, with correct string
// escaping and non-finite numbers written as null.
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

namespace rockdem {

class JsonWriter {
 public:
  JsonWriter& begin_object() { return open('{'); }
  JsonWriter& end_object() { return close('}'); }
  JsonWriter& begin_array() { return open('['); }
  JsonWriter& end_array() { return close(']'); }

  JsonWriter& key(std::string_view k) {
    separator();
    out_ += quote(k);
    out_ += ": ";
    after_key_ = true;
    return *this;
  }
  // The shortest text that reads back as the same double: a value taken
  // from summary.json (gamma_int, say) reproduces the run exactly.
  JsonWriter& value(double v) {
    return raw(std::isfinite(v) ? fmt::format("{}", v) : std::string("null"));
  }
  JsonWriter& value(int v) { return raw(std::to_string(v)); }
  JsonWriter& value(long v) { return raw(std::to_string(v)); }
  JsonWriter& value(long long v) { return raw(std::to_string(v)); }
  JsonWriter& value(unsigned long v) { return raw(std::to_string(v)); }
  JsonWriter& value(unsigned long long v) { return raw(std::to_string(v)); }
  JsonWriter& value(bool v) { return raw(v ? "true" : "false"); }
  JsonWriter& value(std::string_view s) { return raw(quote(s)); }
  JsonWriter& value(const char* s) { return raw(quote(s)); }
  // Inserts already-formatted JSON.
  JsonWriter& raw(std::string_view json) {
    separator();
    out_ += json;
    return *this;
  }
  template <class T>
  JsonWriter& field(std::string_view k, const T& v) {
    key(k);
    return value(v);
  }

  const std::string& str() const { return out_; }

  static std::string quote(std::string_view s) {
    std::string q = "\"";
    for (char c : s) {
      switch (c) {
        case '"':
          q += "\\\"";
          break;
        case '\\':
          q += "\\\\";
          break;
        case '\n':
          q += "\\n";
          break;
        case '\t':
          q += "\\t";
          break;
        case '\r':
          q += "\\r";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20)
            q += fmt::format("\\u{:04x}", c);
          else
            q += c;
      }
    }
    return q + "\"";
  }

 private:
  JsonWriter& open(char c) {
    separator();
    out_ += c;
    first_.push_back(true);
    newline();
    return *this;
  }
  JsonWriter& close(char c) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty)
      newline();
    else
      out_.erase(out_.find_last_not_of(" \n") + 1);
    out_ += c;
    return *this;
  }
  void separator() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (first_.empty()) return;
    if (!first_.back()) {
      out_ += ',';
      newline();
    }
    first_.back() = false;
  }
  void newline() {
    out_ += '\n';
    out_.append(2 * first_.size(), ' ');
  }

  std::string out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

}  // namespace rockdem
