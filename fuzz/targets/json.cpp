// Fuzz target: the JSON reader. A parsed document, written back with json_writer, must parse to the same
// structure (kinds, sizes, keys in order, strings and booleans equal, numbers to json_writer's 9 digits).
#include <btfx/core/json_writer.hpp>
#include <btfx/io/json_reader.hpp>

#include "fuzz_support.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace {
void write(btfx::json_writer& w, const std::string& key, const btfx::json_value& v) {
  switch (v.kind()) {
    case btfx::json_kind::null: w.value(key, std::nan("")); break;  // json_writer's null
    case btfx::json_kind::boolean: w.value(key, v.as_bool()); break;
    case btfx::json_kind::number: w.value(key, v.as_number()); break;
    case btfx::json_kind::string: w.value(key, v.as_string()); break;
    case btfx::json_kind::array:
      w.begin_array(key);
      for (std::size_t i = 0; i < v.size(); ++i) write(w, {}, v[i]);
      w.end();
      break;
    case btfx::json_kind::object:
      w.begin_object(key);
      for (auto [k, m] : v.members()) write(w, std::string(k), m);
      w.end();
      break;
  }
}
void same(const btfx::json_value& a, const btfx::json_value& b) {
  btfx_fuzz::require(a.kind() == b.kind(), "kind changed in the round trip");
  switch (a.kind()) {
    case btfx::json_kind::null: break;
    case btfx::json_kind::boolean: btfx_fuzz::require(a.as_bool() == b.as_bool(), "boolean changed"); break;
    case btfx::json_kind::number: {
      const double x = a.as_number(), y = b.as_number();
      btfx_fuzz::require(std::isfinite(x) && std::isfinite(y), "a number is not finite");
      btfx_fuzz::require(std::abs(x - y) <= 1e-8 * std::abs(x) || std::abs(x) < 1e-300, "number changed");
      break;
    }
    case btfx::json_kind::string: btfx_fuzz::require(a.as_string() == b.as_string(), "string changed"); break;
    case btfx::json_kind::array:
      btfx_fuzz::require(a.size() == b.size(), "array size changed");
      for (std::size_t i = 0; i < a.size(); ++i) same(a[i], b[i]);
      break;
    case btfx::json_kind::object: {
      btfx_fuzz::require(a.size() == b.size(), "object size changed");
      auto ib = b.members().begin();
      for (auto [k, m] : a.members()) {
        const auto mb = *ib;
        ++ib;
        btfx_fuzz::require(k == mb.key, "key order changed");
        btfx_fuzz::require(a.find(k) == &m, "find() does not return the member");
        same(m, mb.value);
      }
      break;
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  btfx::json_value v;
  try {
    v = btfx::parse_json(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const btfx::error&) {
    return 0;
  }
  btfx::json_writer w;
  write(w, {}, v);
  btfx::json_value back;
  try {
    back = btfx::parse_json(w.str(), "round-trip");
  } catch (const btfx::error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    btfx_fuzz::finding("json_writer wrote a document parse_json refuses");
  }
  same(v, back);
  return 0;
}
