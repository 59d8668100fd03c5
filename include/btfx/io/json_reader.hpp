#pragma once
/// \file
/// \brief `parse_json` / `read_json_file`: a strict RFC 8259 JSON reader for calibration files and run reports.
///
/// Strict means: UTF-8 text only (a leading byte order mark is skipped), no comments, no trailing commas, no
/// NaN/Infinity, no duplicate object keys, numbers that fit a finite double, nesting at most
/// `json_max_depth` deep. Every error is a `btfx::error` (`errc::format`) that starts with
/// `'<source>':<line>:<column>:` (1-based; the column counts bytes). Values remember where they were read,
/// so a type mismatch or a missing key found later is reported at the right place as well.

#include <btfx/core/error.hpp>
#include <btfx/io/detail/file_bytes.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Deepest nesting of arrays and objects `parse_json` accepts (bounds its recursion).
inline constexpr int json_max_depth = 256;

/// \brief The six JSON value kinds.
enum class json_kind { null, boolean, number, string, array, object };

/// \brief Name of a kind, as used in error messages ("a number", "an object", ...).
inline const char* to_string(json_kind k) noexcept {
  switch (k) {
    case json_kind::null: return "null";
    case json_kind::boolean: return "a boolean";
    case json_kind::number: return "a number";
    case json_kind::string: return "a string";
    case json_kind::array: return "an array";
    case json_kind::object: return "an object";
  }
  return "a value";
}

class json_value;

/// \brief One member of an object as seen while iterating: `for (auto [key, value] : obj.members())`.
struct json_member {
  std::string_view key;
  const json_value& value;
};

namespace detail {
class json_parser;
}

/// \brief A parsed JSON value: null, boolean, finite number, UTF-8 string, array, or object with unique keys
/// kept in document order. The accessors throw a `btfx::error` (`errc::format`) naming the source, the line
/// and column of the value, and what was expected.
class json_value {
 public:
  /// A null value that was read from nowhere.
  json_value() = default;

  json_kind kind() const noexcept { return kind_; }
  bool is_null() const noexcept { return kind_ == json_kind::null; }
  bool is_bool() const noexcept { return kind_ == json_kind::boolean; }
  bool is_number() const noexcept { return kind_ == json_kind::number; }
  bool is_string() const noexcept { return kind_ == json_kind::string; }
  bool is_array() const noexcept { return kind_ == json_kind::array; }
  bool is_object() const noexcept { return kind_ == json_kind::object; }

  /// \brief The boolean; throws unless this is `true` or `false`.
  bool as_bool() const {
    expect(json_kind::boolean);
    return boolean_;
  }
  /// \brief The number, always finite; throws unless this is a number.
  double as_number() const {
    expect(json_kind::number);
    return number_;
  }
  /// \brief The string, decoded to UTF-8 (it may hold NUL bytes from `\u0000`); throws unless this is a string.
  const std::string& as_string() const {
    expect(json_kind::string);
    return string_;
  }

  /// \brief Number of elements of an array or members of an object; throws for other kinds.
  std::size_t size() const {
    if (kind_ != json_kind::array && kind_ != json_kind::object)
      fail_here("the value is ", to_string(kind_), ", expected an array or an object");
    return items_.size();
  }
  /// \brief Element `i` of an array; throws for other kinds and for `i >= size()`.
  const json_value& operator[](std::size_t i) const {
    expect(json_kind::array);
    if (i >= items_.size()) fail_here("the array has ", items_.size(), " elements, element ", i, " does not exist");
    return items_[i];
  }

  /// \brief The member named `key` of an object, or nullptr if it has none; throws if this is not an object.
  const json_value* find(std::string_view key) const {
    expect(json_kind::object);
    const auto it = std::lower_bound(sorted_.begin(), sorted_.end(), key,
                                     [this](std::uint32_t i, std::string_view k) { return keys_[i] < k; });
    return it != sorted_.end() && keys_[*it] == key ? &items_[*it] : nullptr;
  }
  /// \brief The member named `key` of an object; throws naming the key (and where the object is) if it is missing.
  const json_value& at(std::string_view key) const {
    if (const json_value* v = find(key)) return *v;
    fail_here("the object has no member \"", key, "\"");
  }

  /// \brief Iterable view of an object's members in document order; throws if this is not an object.
  class member_range {
   public:
    class iterator {
     public:
      using iterator_category = std::forward_iterator_tag;
      using value_type = json_member;
      using difference_type = std::ptrdiff_t;
      using pointer = void;
      using reference = json_member;
      iterator(const json_value* v, std::size_t i) : v_(v), i_(i) {}
      json_member operator*() const { return {v_->keys_[i_], v_->items_[i_]}; }
      iterator& operator++() { return ++i_, *this; }
      iterator operator++(int) { return {v_, i_++}; }
      bool operator==(const iterator& o) const { return i_ == o.i_; }
      bool operator!=(const iterator& o) const { return i_ != o.i_; }

     private:
      const json_value* v_;
      std::size_t i_;
    };
    explicit member_range(const json_value& v) : v_(&v) {}
    iterator begin() const { return {v_, 0}; }
    iterator end() const { return {v_, v_->items_.size()}; }

   private:
    const json_value* v_;
  };
  member_range members() const {
    expect(json_kind::object);
    return member_range(*this);
  }

  /// \brief `'<source>':<line>:<column>`, where this value starts; for a caller's own errors about it.
  std::string where() const {
    std::ostringstream s;
    s << "'" << (source_ ? *source_ : std::string("<json>")) << "':" << line_ << ':' << column_;
    return s.str();
  }
  std::uint32_t line() const noexcept { return line_; }
  std::uint32_t column() const noexcept { return column_; }

 private:
  friend class detail::json_parser;

  template <class... Parts>
  [[noreturn]] void fail_here(Parts&&... parts) const {
    detail::fail(errc::format, where(), ": ", std::forward<Parts>(parts)...);
  }
  void expect(json_kind k) const {
    if (kind_ != k) fail_here("the value is ", to_string(kind_), ", expected ", to_string(k));
  }

  json_kind kind_ = json_kind::null;
  bool boolean_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<json_value> items_;      // array elements or object values, in document order
  std::vector<std::string> keys_;      // object keys, parallel to items_
  std::vector<std::uint32_t> sorted_;  // object: indices into keys_ sorted by key, for find()
  std::shared_ptr<const std::string> source_;
  std::uint32_t line_ = 0, column_ = 0;
};

namespace detail {

/// \brief Recursive-descent parser over the text; one instance per document.
class json_parser {
 public:
  json_parser(std::string_view text, std::string_view source)
      : text_(text), source_(std::make_shared<const std::string>(source)) {}

  json_value document() {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") advance(3);  // a UTF-8 byte order mark (RFC 8259 §8.1 allows ignoring it)
    skip_space();
    if (at_end()) fail_at("expected a JSON value, found the end of the text (empty document?)");
    json_value v = value(0);
    skip_space();
    if (!at_end()) fail_at("unexpected ", describe(), " after the JSON value (only whitespace may follow it)");
    return v;
  }

 private:
  bool at_end() const noexcept { return pos_ >= text_.size(); }
  unsigned char peek() const noexcept { return static_cast<unsigned char>(text_[pos_]); }
  void advance(std::size_t n = 1) noexcept {
    for (std::size_t i = 0; i < n; ++i, ++pos_) {
      if (text_[pos_] == '\n') {
        ++line_;
        line_start_ = pos_ + 1;
      }
    }
  }
  std::uint32_t column() const noexcept { return static_cast<std::uint32_t>(pos_ - line_start_ + 1); }

  template <class... Parts>
  [[noreturn]] void fail_at(Parts&&... parts) const {
    fail(errc::format, "'", *source_, "':", line_, ':', column(), ": ", std::forward<Parts>(parts)...);
  }
  /// What is at the current position, for "expected X, found Y" messages.
  std::string describe() const {
    if (at_end()) return "the end of the text";
    const unsigned char c = peek();
    if (c >= 0x20 && c < 0x7f) return std::string("'") + char(c) + "'";
    static const char* hex = "0123456789abcdef";
    return std::string("byte 0x") + hex[c >> 4] + hex[c & 15];
  }

  void skip_space() noexcept {
    while (!at_end() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r')) advance();
  }

  json_value value(int depth) {
    json_value v;
    v.source_ = source_;
    v.line_ = line_;
    v.column_ = column();
    switch (peek()) {
      case '{': object(v, depth); break;
      case '[': array(v, depth); break;
      case '"':
        v.kind_ = json_kind::string;
        v.string_ = string("a string");
        break;
      case 't':
        literal("true");
        v.kind_ = json_kind::boolean;
        v.boolean_ = true;
        break;
      case 'f':
        literal("false");
        v.kind_ = json_kind::boolean;
        break;
      case 'n': literal("null"); break;
      default:
        if (peek() == '-' || (peek() >= '0' && peek() <= '9')) {
          v.kind_ = json_kind::number;
          v.number_ = number();
        } else {
          fail_at("expected a JSON value, found ", describe());
        }
    }
    return v;
  }

  void literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) fail_at("invalid literal: expected '", word, "'");
    advance(word.size());
  }

  void enter(int depth) const {
    if (depth >= json_max_depth) fail_at("arrays and objects are nested more than ", json_max_depth, " deep");
  }

  void array(json_value& v, int depth) {
    enter(depth);
    v.kind_ = json_kind::array;
    advance();  // '['
    skip_space();
    if (!at_end() && peek() == ']') return advance();
    for (;;) {
      skip_space();
      if (at_end()) fail_at("the array is not closed: expected a value, found the end of the text");
      v.items_.push_back(value(depth + 1));
      skip_space();
      if (at_end()) fail_at("the array is not closed: expected ',' or ']', found the end of the text");
      if (peek() == ']') return advance();
      if (peek() != ',') fail_at("expected ',' or ']' in an array, found ", describe());
      advance();
      skip_space();
      if (!at_end() && peek() == ']') fail_at("trailing comma: expected a value before ']'");
    }
  }

  void object(json_value& v, int depth) {
    enter(depth);
    v.kind_ = json_kind::object;
    advance();  // '{'
    skip_space();
    if (!at_end() && peek() == '}') return advance();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> key_pos;  // where each key is, for the duplicate error
    for (;;) {
      skip_space();
      if (at_end()) fail_at("the object is not closed: expected a member name, found the end of the text");
      if (peek() == '}') fail_at("trailing comma: expected a member name before '}'");
      if (peek() != '"') fail_at("expected a member name (a string in double quotes), found ", describe());
      key_pos.emplace_back(line_, column());
      v.keys_.push_back(string("a member name"));
      skip_space();
      if (at_end() || peek() != ':') fail_at("expected ':' after the member name, found ", describe());
      advance();
      skip_space();
      if (at_end()) fail_at("expected a value after ':', found the end of the text");
      v.items_.push_back(value(depth + 1));
      skip_space();
      if (at_end()) fail_at("the object is not closed: expected ',' or '}', found the end of the text");
      if (peek() == '}') break;
      if (peek() != ',') fail_at("expected ',' or '}' in an object, found ", describe());
      advance();
    }
    // Sorted index for find(); equal neighbours are duplicate keys (RFC 8259 leaves them undefined: refuse).
    v.sorted_.resize(v.keys_.size());
    for (std::uint32_t i = 0; i < v.sorted_.size(); ++i) v.sorted_[i] = i;
    std::stable_sort(v.sorted_.begin(), v.sorted_.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return v.keys_[a] < v.keys_[b]; });
    for (std::size_t i = 1; i < v.sorted_.size(); ++i)
      if (v.keys_[v.sorted_[i]] == v.keys_[v.sorted_[i - 1]]) {
        const auto [l, c] = key_pos[v.sorted_[i]];
        fail(errc::format, "'", *source_, "':", l, ':', c, ": duplicate member name \"", v.keys_[v.sorted_[i]],
             "\" (first at line ", key_pos[v.sorted_[i - 1]].first, ", column ", key_pos[v.sorted_[i - 1]].second, ")");
      }
    advance();  // '}'
  }

  /// Four hex digits of a \u escape (the position is just after "\u").
  std::uint32_t hex4() {
    std::uint32_t u = 0;
    for (int i = 0; i < 4; ++i) {
      if (at_end()) fail_at("\\u escape cut off by the end of the text (it needs four hex digits)");
      const unsigned char c = peek();
      const int d = c >= '0' && c <= '9'   ? c - '0'
                    : c >= 'a' && c <= 'f' ? c - 'a' + 10
                    : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                           : -1;
      if (d < 0) fail_at("\\u escape needs four hex digits, found ", describe());
      u = u * 16 + std::uint32_t(d);
      advance();
    }
    return u;
  }

  static void append_utf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += char(cp);
    } else if (cp < 0x800) {
      out += char(0xC0 | (cp >> 6));
      out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18));
      out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    }
  }

  /// Length of the well-formed UTF-8 sequence at pos_ (RFC 3629: no overlongs, no surrogates, ≤ U+10FFFF), or 0.
  std::size_t utf8_length() const noexcept {
    const auto byte = [&](std::size_t i) {
      return pos_ + i < text_.size() ? static_cast<unsigned char>(text_[pos_ + i]) : 0u;
    };
    const auto cont = [&](std::size_t i) { return (byte(i) & 0xC0u) == 0x80u; };
    const unsigned c = byte(0), c1 = byte(1);
    if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
    if (c >= 0xE0 && c <= 0xEF) {
      const bool ok1 = c == 0xE0 ? (c1 >= 0xA0 && c1 <= 0xBF) : c == 0xED ? (c1 >= 0x80 && c1 <= 0x9F) : cont(1);
      return ok1 && cont(2) ? 3 : 0;
    }
    if (c >= 0xF0 && c <= 0xF4) {
      const bool ok1 = c == 0xF0 ? (c1 >= 0x90 && c1 <= 0xBF) : c == 0xF4 ? (c1 >= 0x80 && c1 <= 0x8F) : cont(1);
      return ok1 && cont(2) && cont(3) ? 4 : 0;
    }
    return 0;
  }

  /// A string in double quotes (the position is on the opening quote); `what` names it in errors.
  std::string string(const char* what) {
    advance();  // '"'
    std::string out;
    for (;;) {
      if (at_end()) fail_at(what, " is not closed: expected '\"', found the end of the text");
      const unsigned char c = peek();
      if (c == '"') {
        advance();
        return out;
      }
      if (c < 0x20)
        fail_at("control character ", describe(), " in ", what, " (write it as an escape, e.g. \\n or \\u00XX)");
      if (c == '\\') {
        advance();
        if (at_end()) fail_at("escape cut off by the end of the text");
        const unsigned char e = peek();
        switch (e) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'n': out += '\n'; break;
          case 'r': out += '\r'; break;
          case 't': out += '\t'; break;
          case 'u': {
            advance();
            std::uint32_t cp = hex4();
            if (cp >= 0xDC00 && cp <= 0xDFFF)
              fail_at("\\u escape: lone low surrogate U+", hex(cp), " without a high surrogate before it");
            if (cp >= 0xD800 && cp <= 0xDBFF) {
              if (text_.substr(pos_, 2) != "\\u")
                fail_at("\\u escape: high surrogate U+", hex(cp),
                        " must be followed by a \\u low surrogate (DC00-DFFF)");
              advance(2);
              const std::uint32_t lo = hex4();
              if (lo < 0xDC00 || lo > 0xDFFF)
                fail_at("\\u escape: high surrogate U+", hex(cp), " followed by U+", hex(lo),
                        ", not a low surrogate (DC00-DFFF)");
              cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            }
            append_utf8(out, cp);
            continue;  // hex4 has advanced past the digits
          }
          default:
            fail_at("invalid escape: '\\' followed by ", describe(),
                    " (valid: \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)");
        }
        advance();
        continue;
      }
      if (c < 0x80) {
        out += char(c);
        advance();
        continue;
      }
      const std::size_t n = utf8_length();
      if (n == 0) fail_at("invalid UTF-8 (", describe(), ") in ", what, "; JSON text must be UTF-8");
      out.append(text_.substr(pos_, n));
      advance(n);
    }
  }
  static std::string hex(std::uint32_t u) {
    static const char* digits = "0123456789ABCDEF";
    std::string s(4, '0');
    for (int i = 3; i >= 0; --i, u >>= 4) s[std::size_t(i)] = digits[u & 15];
    return s;
  }

  /// A number by RFC 8259's grammar, converted by std::from_chars (locale-independent, correctly rounded).
  double number() {
    const std::size_t begin = pos_;
    const auto digits = [&] {
      const std::size_t from = pos_;
      while (!at_end() && peek() >= '0' && peek() <= '9') advance();
      return text_.substr(from, pos_ - from);
    };
    if (peek() == '-') advance();
    if (at_end() || !(peek() >= '0' && peek() <= '9')) fail_at("invalid number: expected a digit, found ", describe());
    const std::string_view integer = digits();
    if (integer.size() > 1 && integer.front() == '0') {
      pos_ = begin;  // report at the start of the number (it holds no line break)
      fail_at("invalid number: leading zeros are not allowed");
    }
    std::string_view fraction;
    if (!at_end() && peek() == '.') {
      advance();
      if ((fraction = digits()).empty()) fail_at("invalid number: expected a digit after '.', found ", describe());
    }
    long long exponent = 0;  // saturated: only its sign and rough size matter below
    if (!at_end() && (peek() == 'e' || peek() == 'E')) {
      advance();
      const bool negative = !at_end() && peek() == '-';
      if (!at_end() && (peek() == '+' || peek() == '-')) advance();
      const std::string_view e = digits();
      if (e.empty()) fail_at("invalid number: expected a digit in the exponent, found ", describe());
      for (char d : e) exponent = std::min(exponent * 10 + (d - '0'), 1000000000LL);
      if (negative) exponent = -exponent;
    }
    const std::string_view t = text_.substr(begin, pos_ - begin);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range) {
      // The decimal magnitude tells overflow from underflow: a value below 1 that is out of range rounds to
      // zero (accepted), one above is too large (refused: as_number promises a finite value).
      const long long lead = integer != "0"
                                 ? static_cast<long long>(integer.size())
                                 : -static_cast<long long>(std::min(fraction.find_first_not_of('0'), fraction.size()));
      if (lead + exponent <= 0) return t.front() == '-' ? -0.0 : 0.0;
      pos_ = begin;  // report at the start of the number
      fail_at("number ", t.substr(0, 40), t.size() > 40 ? "..." : "", " is too large for a double");
    }
    if (ec != std::errc() || end != t.data() + t.size()) fail_at("invalid number '", t, "'");
    return v;
  }

  std::string_view text_;
  std::shared_ptr<const std::string> source_;
  std::size_t pos_ = 0, line_start_ = 0;
  std::uint32_t line_ = 1;
};

}  // namespace detail

/// \brief Parses a JSON document (RFC 8259, strict: see the file comment).
/// \param text the document, UTF-8.
/// \param source names the text in error messages (a file name, "<stdin>", ...).
/// \throws btfx::error `errc::format` with `'<source>':<line>:<column>:` and what is wrong.
inline json_value parse_json(std::string_view text, std::string_view source) {
  return detail::json_parser(text, source).document();
}

/// \brief Reads and parses a JSON file.
/// \throws btfx::error `errc::io` if the file cannot be read, `errc::format` if it is not valid JSON.
inline json_value read_json_file(const std::filesystem::path& path) {
  const std::vector<unsigned char> bytes = detail::read_file_bytes(path.string());
  return parse_json(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path.string());
}

BTFX_END_NAMESPACE
