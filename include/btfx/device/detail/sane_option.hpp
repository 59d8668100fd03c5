#pragma once
/// \file
/// \brief SANE option descriptors copied out of the backend, and typed values converted on the descriptor's type.
#ifndef BTFX_SANE_SCANNER_INCLUDED
#error "include <btfx/device/sane_scanner.hpp>, not its detail headers"
#endif

#include <btfx/core/json_writer.hpp>
#include <btfx/device/detail/sane_status.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <variant>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// An option value: BOOL → bool, INT → int, FIXED → double, STRING → std::string.
using sane_value = std::variant<bool, int, double, std::string>;

/// \brief One option of a SANE device, copied from its descriptor (the backend's pointers go stale after
/// SANE_INFO_RELOAD_OPTIONS).
struct sane_option {
  int index = 0;
  std::string name, title;
  SANE_Value_Type type = SANE_TYPE_INT;
  SANE_Unit unit = SANE_UNIT_NONE;
  int size = 0;  ///< bytes of the value (strings: including the terminating 0)
  int cap = 0;
  double min = 0, max = 0, quant = 0;  ///< range constraint, in the option's unit (FIXED unfixed)
  bool has_range = false;
  std::vector<double> word_list;         ///< word-list constraint
  std::vector<std::string> string_list;  ///< string-list constraint

  bool active() const noexcept { return SANE_OPTION_IS_ACTIVE(cap); }
  bool settable() const noexcept { return SANE_OPTION_IS_SETTABLE(cap); }
  bool readable() const noexcept { return (cap & SANE_CAP_SOFT_DETECT) != 0; }
  /// True for the scalar types this client reads and writes (not BUTTON, GROUP or arrays).
  bool scalar() const noexcept {
    return type == SANE_TYPE_STRING || ((type == SANE_TYPE_INT || type == SANE_TYPE_FIXED || type == SANE_TYPE_BOOL) &&
                                        size == int(sizeof(SANE_Word)));
  }
};

/// The value as JSON text.
inline std::string sane_value_json(const sane_value& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const int* i = std::get_if<int>(&v)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&v)) {
    if (!std::isfinite(*d)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", *d);
    return buf;
  }
  return json_writer::quoted(std::get<std::string>(v));
}

namespace detail {

inline double sane_word_value(SANE_Value_Type type, SANE_Word w) {
  return type == SANE_TYPE_FIXED ? SANE_UNFIX(w) : double(w);
}

/// Copies descriptor `index` of `h`; the caller holds the SANE mutex.
inline sane_option read_sane_option(SANE_Handle h, int index) {
  sane_option o;
  o.index = index;
  const SANE_Option_Descriptor* d = sane_get_option_descriptor(h, index);
  if (!d) return o;
  o.name = d->name ? d->name : "";
  o.title = d->title ? d->title : "";
  o.type = d->type;
  o.unit = d->unit;
  o.size = d->size;
  o.cap = d->cap;
  if (d->constraint_type == SANE_CONSTRAINT_RANGE && d->constraint.range) {
    o.has_range = true;
    o.min = sane_word_value(d->type, d->constraint.range->min);
    o.max = sane_word_value(d->type, d->constraint.range->max);
    o.quant = sane_word_value(d->type, d->constraint.range->quant);
  } else if (d->constraint_type == SANE_CONSTRAINT_WORD_LIST && d->constraint.word_list) {
    for (SANE_Int k = 1; k <= d->constraint.word_list[0]; ++k)
      o.word_list.push_back(sane_word_value(d->type, d->constraint.word_list[k]));
  } else if (d->constraint_type == SANE_CONSTRAINT_STRING_LIST && d->constraint.string_list) {
    for (const SANE_String_Const* s = d->constraint.string_list; *s; ++s) o.string_list.emplace_back(*s);
  }
  return o;
}

/// A FIXED word from a value, rounded to nearest; checked against the 16.16 range.
inline SANE_Word sane_fixed(double v, const std::string& device, const std::string& option) {
  if (!std::isfinite(v) || std::abs(v) >= 32767.0)
    fail(errc::invalid_argument, "SANE device '", device, "': option ", option, " = ", v,
         " does not fit SANE's fixed-point range (-32767, 32767)");
  return SANE_Word(std::lround(v * 65536.0));
}

/// Encodes `v` into `buffer` (sized for the option) on the descriptor's type; a wrong type is an error.
inline void encode_sane_value(const sane_option& o, const sane_value& v, std::vector<char>& buffer,
                              const std::string& device) {
  auto wrong = [&](const char* expected) {
    fail(errc::invalid_argument, "SANE device '", device, "': option ", o.name, " takes ", expected, ", got ",
         sane_value_json(v));
  };
  buffer.assign(size_t(std::max(o.size, int(sizeof(SANE_Word)))), 0);
  SANE_Word w = 0;
  switch (o.type) {
    case SANE_TYPE_BOOL:
      if (!std::holds_alternative<bool>(v)) wrong("a bool");
      w = std::get<bool>(v) ? SANE_TRUE : SANE_FALSE;
      break;
    case SANE_TYPE_INT: {
      if (std::holds_alternative<int>(v)) {
        w = std::get<int>(v);
      } else if (const double* d = std::get_if<double>(&v); d && std::isfinite(*d) && std::abs(*d) < 2e9) {
        w = SANE_Word(std::lround(*d));  // e.g. a dpi given as 300.0 to a backend whose resolution is INT
      } else {
        wrong("an integer");
      }
      break;
    }
    case SANE_TYPE_FIXED:
      if (std::holds_alternative<int>(v)) w = sane_fixed(double(std::get<int>(v)), device, o.name);
      else if (std::holds_alternative<double>(v)) w = sane_fixed(std::get<double>(v), device, o.name);
      else wrong("a number");
      break;
    case SANE_TYPE_STRING: {
      if (!std::holds_alternative<std::string>(v)) wrong("a string");
      const std::string& s = std::get<std::string>(v);
      if (!o.string_list.empty()) {
        bool listed = false;
        std::string allowed;
        for (const auto& a : o.string_list) {
          listed = listed || a == s;
          allowed += (allowed.empty() ? "" : "|") + a;
        }
        if (!listed)
          fail(errc::invalid_argument, "SANE device '", device, "': option ", o.name, " cannot be '", s,
               "'; the device offers ", allowed);
      }
      // Backends may write the value back into this buffer, so it has the descriptor's size (SANE.md pitfall 3).
      if (s.size() + 1 > buffer.size())
        fail(errc::invalid_argument, "SANE device '", device, "': option ", o.name, " holds at most ",
             buffer.size() - 1, " characters, got ", s.size());
      std::memcpy(buffer.data(), s.c_str(), s.size() + 1);
      return;
    }
    default: wrong("nothing (it is a button or group)");
  }
  std::memcpy(buffer.data(), &w, sizeof w);
}

/// Decodes a value the backend wrote into `buffer`.
inline sane_value decode_sane_value(const sane_option& o, const std::vector<char>& buffer) {
  if (o.type == SANE_TYPE_STRING) return std::string(buffer.data(), strnlen(buffer.data(), buffer.size()));
  SANE_Word w = 0;
  std::memcpy(&w, buffer.data(), sizeof w);
  if (o.type == SANE_TYPE_BOOL) return sane_value(w != SANE_FALSE);
  if (o.type == SANE_TYPE_FIXED) return sane_value(SANE_UNFIX(w));
  return sane_value(int(w));
}

}  // namespace detail
BTFX_END_NAMESPACE
