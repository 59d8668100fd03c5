#pragma once
/// \file
/// \brief `json_writer`: a small streaming JSON writer for run reports (parameters, timings, results).

#include <btfx/core/error.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Writes JSON objects and arrays with proper string escaping; non-finite numbers become null.
class json_writer {
 public:
  json_writer& begin_object(const std::string& key = {}) { return open(key, '{', '}'); }
  json_writer& begin_array(const std::string& key = {}) { return open(key, '[', ']'); }
  json_writer& end() {
    if (stack_.empty()) detail::fail(errc::invalid_argument, "json_writer: end() without begin");
    const char close = stack_.back();
    stack_.pop_back();
    first_.pop_back();
    out_ << '\n' << std::string(2 * stack_.size(), ' ') << close;
    return *this;
  }
  json_writer& value(const std::string& key, const std::string& v) { return item(key) << quoted(v), *this; }
  json_writer& value(const std::string& key, const char* v) { return value(key, std::string(v)); }
  json_writer& value(const std::string& key, bool v) { return item(key) << (v ? "true" : "false"), *this; }
  json_writer& value(const std::string& key, double v) { return item(key) << number(v), *this; }
  json_writer& value(const std::string& key, long long v) { return item(key) << v, *this; }
  json_writer& value(const std::string& key, long v) { return value(key, (long long)v); }
  json_writer& value(const std::string& key, int v) { return value(key, (long long)v); }
  json_writer& value(const std::string& key, unsigned v) { return value(key, (long long)v); }
  template <class T>
  json_writer& values(const std::string& key, const std::vector<T>& vs) {
    begin_array(key);
    for (const T& v : vs) value({}, v);
    return end();
  }

  /// The document; every begin must have been ended.
  std::string str() const {
    if (!stack_.empty()) detail::fail(errc::invalid_argument, "json_writer: ", stack_.size(), " unclosed scopes");
    return out_.str() + "\n";
  }

  static std::string quoted(const std::string& s) {
    std::string r = "\"";
    for (const char c : s) {
      const auto ch = static_cast<unsigned char>(c);
      switch (ch) {
        case '"': r += "\\\""; break;
        case '\\': r += "\\\\"; break;
        case '\n': r += "\\n"; break;
        case '\t': r += "\\t"; break;
        case '\r': r += "\\r"; break;
        default:
          if (ch < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", ch);
            r += buf;
          } else {
            r += char(ch);
          }
      }
    }
    return r + "\"";
  }

 private:
  static std::string number(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    // The shortest of 15 or 17 digits that reads back as the same double.
    std::snprintf(buf, sizeof buf, "%.15g", v);
    if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }
  std::ostringstream& item(const std::string& key) {
    if (!stack_.empty()) {
      if (!first_.back()) out_ << ',';
      first_.back() = false;
      out_ << '\n' << std::string(2 * stack_.size(), ' ');
      if (stack_.back() == '}') out_ << quoted(key) << ": ";
    }
    return out_;
  }
  json_writer& open(const std::string& key, char o, char c) {
    item(key) << o;
    stack_.push_back(c);
    first_.push_back(true);
    return *this;
  }
  std::ostringstream out_;
  std::vector<char> stack_;
  std::vector<bool> first_;
};

BTFX_END_NAMESPACE
