#include <btfx/core/json_writer.hpp>
#include <btfx/io/json_reader.hpp>

#include "../test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

using btfx::errc;
using btfx::json_kind;
using btfx::parse_json;

namespace {
/// The message of the btfx::error that parsing `text` throws (fails the test if it parses or throws another code).
std::string parse_error(const std::string& text, errc code = errc::format) {
  try {
    parse_json(text, "t.json");
  } catch (const btfx::error& e) {
    CHECK(e.code() == code);
    return e.what();
  }
  FAIL("parsed without an error: " << text);
  return {};
}
std::string nested(int depth) { return std::string(std::size_t(depth), '[') + std::string(std::size_t(depth), ']'); }
}  // namespace

TEST_CASE("json_reader: scalars, arrays and objects", "[io][json]") {
  const auto v =
      parse_json(R"( {"a": 1.5, "b": [true, false, null, "x"], "c": {}, "d": [], "e": -0, "f": 2E+3} )", "t");
  REQUIRE(v.is_object());
  CHECK(v.size() == 6);
  CHECK(v.at("a").as_number() == 1.5);
  const auto& b = v.at("b");
  REQUIRE(b.is_array());
  REQUIRE(b.size() == 4);
  CHECK(b[0].as_bool());
  CHECK_FALSE(b[1].as_bool());
  CHECK(b[2].is_null());
  CHECK(b[3].as_string() == "x");
  CHECK(v.at("c").is_object());
  CHECK(v.at("c").size() == 0);
  CHECK(v.at("d").size() == 0);
  CHECK(v.at("e").as_number() == 0.0);
  CHECK(std::signbit(v.at("e").as_number()));
  CHECK(v.at("f").as_number() == 2000.0);
  CHECK(v.find("zz") == nullptr);
  CHECK(v.find("a") == &v.at("a"));
  // Top-level scalars are documents too (RFC 8259).
  CHECK(parse_json("42", "t").as_number() == 42.0);
  CHECK(parse_json("\"s\"", "t").as_string() == "s");
  CHECK(parse_json(" null\n", "t").kind() == json_kind::null);
  CHECK(parse_json("\xEF\xBB\xBF[1]", "t").size() == 1);  // byte order mark skipped
}

TEST_CASE("json_reader: object members iterate in document order", "[io][json]") {
  const auto v = parse_json(R"({"z": 1, "a": 2, "m": 3, "b": 4})", "t");
  std::vector<std::string> keys;
  std::vector<double> values;
  for (auto [key, value] : v.members()) {
    keys.emplace_back(key);
    values.push_back(value.as_number());
  }
  CHECK(keys == std::vector<std::string>{"z", "a", "m", "b"});
  CHECK(values == std::vector<double>{1, 2, 3, 4});
  CHECK(v.at("m").as_number() == 3);  // lookup by the sorted index
  CHECK(v.at("b").as_number() == 4);
}

TEST_CASE("json_reader: string escapes and UTF-8", "[io][json]") {
  CHECK(parse_json(R"("\"\\\/\b\f\n\r\t")", "t").as_string() == "\"\\/\b\f\n\r\t");
  CHECK(parse_json(R"("\u0041\u00e9\u20AC")", "t").as_string() == "A\xC3\xA9\xE2\x82\xAC");
  CHECK(parse_json(R"("\uD83D\uDE00")", "t").as_string() == "\xF0\x9F\x98\x80");  // U+1F600 from a surrogate pair
  CHECK(parse_json(R"("\uDBFF\uDFFF")", "t").as_string() == "\xF4\x8F\xBF\xBF");  // U+10FFFF, the largest
  CHECK(parse_json(R"("a\u0000b")", "t").as_string() == std::string("a\0b", 3));
  CHECK(parse_json("\"\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80\"", "t").as_string() ==
        "\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80");
  // Keys are decoded as well.
  CHECK(parse_json(R"({"\u0067amma": 2.2})", "t").at("gamma").as_number() == 2.2);
}

TEST_CASE("json_reader: numbers are exact, locale-independent and finite", "[io][json]") {
  CHECK(parse_json("0.1", "t").as_number() == 0.1);
  CHECK(parse_json("-123.456e-7", "t").as_number() == -123.456e-7);
  CHECK(parse_json("1.7976931348623157e308", "t").as_number() == std::numeric_limits<double>::max());
  CHECK(parse_json("4.9406564584124654e-324", "t").as_number() == std::numeric_limits<double>::denorm_min());
  // Below the smallest subnormal rounds to (signed) zero; no trap, no error.
  CHECK(parse_json("1e-400", "t").as_number() == 0.0);
  CHECK(std::signbit(parse_json("-0.000001e-320", "t").as_number()));
  CHECK(parse_json("0.0000000000000000000001e-99999999999999999999", "t").as_number() == 0.0);
  // Too large for a double is an error (as_number promises a finite value), reported at the number.
  CHECK_THAT(parse_error("[1, 1e400]"), Catch::Contains("'t.json':1:5: number 1e400 is too large for a double"));
  CHECK_THAT(parse_error("-18e99999999999999999"), Catch::Contains("too large"));
  CHECK_THAT(parse_error("123456789012345678901234567890e300"), Catch::Contains("too large"));
}

TEST_CASE("json_reader: what json_writer writes reads back", "[io][json]") {
  btfx::json_writer w;
  w.begin_object();
  w.value("name", std::string("quote \" backslash \\ tab \t newline \n bell \x07 end"));
  w.value("pi", 3.14159265358979);
  w.value("tiny", 1.25e-300);
  w.value("count", 123456789LL);
  w.value("negative", -7);
  w.value("flag", true);
  w.value("nan", std::nan(""));
  w.values("list", std::vector<double>{0.5, -2.0, 1e10});
  w.begin_array("nested").begin_object().value("k", "v").end().begin_array().end().end();
  w.end();
  const auto v = parse_json(w.str(), "report.json");
  CHECK(v.at("name").as_string() == "quote \" backslash \\ tab \t newline \n bell \x07 end");
  CHECK(v.at("pi").as_number() == Approx(3.14159265358979).epsilon(5e-9));  // the writer keeps 9 digits
  CHECK(v.at("tiny").as_number() == Approx(1.25e-300).epsilon(5e-9));
  CHECK(v.at("count").as_number() == 123456789.0);
  CHECK(v.at("negative").as_number() == -7.0);
  CHECK(v.at("flag").as_bool());
  CHECK(v.at("nan").is_null());  // the writer's stand-in for a non-finite number
  REQUIRE(v.at("list").size() == 3);
  CHECK(v.at("list")[2].as_number() == 1e10);
  CHECK(v.at("nested")[0].at("k").as_string() == "v");
  CHECK(v.at("nested")[1].size() == 0);
  std::vector<std::string> order;
  for (auto m : v.members()) order.emplace_back(m.key);
  CHECK(order == std::vector<std::string>{"name", "pi", "tiny", "count", "negative", "flag", "nan", "list", "nested"});
}

TEST_CASE("json_reader: syntax errors name the source, line and column", "[io][json]") {
  CHECK_THAT(parse_error(""), Catch::Contains("'t.json':1:1: expected a JSON value, found the end of the text"));
  CHECK_THAT(parse_error("{\n  \"a\": 1,\n  \"b\" 2\n}"),
             Catch::Contains("'t.json':3:7: expected ':' after the member name, found '2'"));
  CHECK_THAT(parse_error("[1, 2,]"), Catch::Contains("'t.json':1:7: trailing comma"));
  CHECK_THAT(parse_error("{\"a\": 1,}"), Catch::Contains("'t.json':1:9: trailing comma"));
  CHECK_THAT(parse_error("[1 2]"), Catch::Contains("'t.json':1:4: expected ',' or ']' in an array, found '2'"));
  CHECK_THAT(parse_error("{\"a\" : 1 \"b\"}"), Catch::Contains("1:10: expected ',' or '}' in an object, found '\"'"));
  CHECK_THAT(parse_error("{a: 1}"), Catch::Contains("1:2: expected a member name"));
  CHECK_THAT(parse_error("[1] x"), Catch::Contains("1:5: unexpected 'x' after the JSON value"));
  CHECK_THAT(parse_error("[1"), Catch::Contains("1:3: the array is not closed"));
  CHECK_THAT(parse_error("{\"a\": 1"), Catch::Contains("1:8: the object is not closed"));
  CHECK_THAT(parse_error("\"abc"), Catch::Contains("1:5: a string is not closed"));
  CHECK_THAT(parse_error("[tru]"), Catch::Contains("1:2: invalid literal: expected 'true'"));
  CHECK_THAT(parse_error("nul"), Catch::Contains("invalid literal"));
  CHECK_THAT(parse_error("[NaN]"), Catch::Contains("1:2: expected a JSON value, found 'N'"));
  CHECK_THAT(parse_error("[Infinity]"), Catch::Contains("expected a JSON value"));
  CHECK_THAT(parse_error("// c\n1"), Catch::Contains("1:1: expected a JSON value, found '/'"));
  CHECK_THAT(parse_error("[\n\n   01]"), Catch::Contains("'t.json':3:4: invalid number: leading zeros"));
  CHECK_THAT(parse_error("-"), Catch::Contains("1:2: invalid number: expected a digit"));
  CHECK_THAT(parse_error("+1"), Catch::Contains("expected a JSON value, found '+'"));
  CHECK_THAT(parse_error("1."), Catch::Contains("1:3: invalid number: expected a digit after '.'"));
  CHECK_THAT(parse_error(".5"), Catch::Contains("expected a JSON value"));
  CHECK_THAT(parse_error("1e"), Catch::Contains("1:3: invalid number: expected a digit in the exponent"));
  CHECK_THAT(parse_error("1e+"), Catch::Contains("exponent"));
  CHECK_THAT(parse_error("0x10"), Catch::Contains("1:2: unexpected 'x'"));
  CHECK_THAT(parse_error("[1]\r\n\t\v"), Catch::Contains("2:2: unexpected byte 0x0b"));  // \v is not JSON whitespace
}

TEST_CASE("json_reader: bad strings are refused", "[io][json]") {
  CHECK_THAT(parse_error("\"a\tb\""), Catch::Contains("1:3: control character byte 0x09 in a string"));
  CHECK_THAT(parse_error("{\"a\nb\": 1}"), Catch::Contains("control character byte 0x0a in a member name"));
  CHECK_THAT(parse_error(R"("\x41")"), Catch::Contains("1:3: invalid escape: '\\' followed by 'x'"));
  CHECK_THAT(parse_error(R"("\u12")"), Catch::Contains("1:6: \\u escape needs four hex digits, found '\"'"));
  CHECK_THAT(parse_error(R"("\u12)"), Catch::Contains("cut off by the end of the text"));
  CHECK_THAT(parse_error(R"("\uDE00")"), Catch::Contains("lone low surrogate U+DE00"));
  CHECK_THAT(parse_error(R"("\uD83D")"),
             Catch::Contains("high surrogate U+D83D must be followed by a \\u low surrogate"));
  CHECK_THAT(parse_error(R"("\uD83Dx")"), Catch::Contains("must be followed"));
  CHECK_THAT(parse_error(R"("\uD83D\u0041")"), Catch::Contains("followed by U+0041, not a low surrogate"));
  CHECK_THAT(parse_error("\"\\"), Catch::Contains("escape cut off"));
  // Ill-formed UTF-8: a stray continuation byte, an overlong '/', an encoded surrogate, beyond U+10FFFF, cut off.
  for (const char* bad :
       {"\"\x80\"", "\"\xC0\xAF\"", "\"\xED\xA0\x80\"", "\"\xF4\x90\x80\x80\"", "\"\xE2\x82\"", "\"\xFF\""})
    CHECK_THAT(parse_error(bad), Catch::Contains("1:2: invalid UTF-8"));
}

TEST_CASE("json_reader: duplicate keys and the depth limit", "[io][json]") {
  CHECK_THAT(parse_error("{\"a\": 1,\n \"b\": 2, \"a\": 3}"),
             Catch::Contains("'t.json':2:10: duplicate member name \"a\" (first at line 1, column 2)"));
  CHECK(parse_json(nested(btfx::json_max_depth), "t").size() == 1);
  CHECK_THAT(parse_error(nested(btfx::json_max_depth + 1)),
             Catch::Contains("1:257: arrays and objects are nested more than 256 deep"));
  // Far deeper than the limit fails just as cleanly (no stack overflow).
  CHECK_THAT(parse_error(std::string(100000, '[')), Catch::Contains("nested more than"));
  std::string objects;
  for (int i = 0; i < 300; ++i) objects += "{\"k\":";
  CHECK_THAT(parse_error(objects), Catch::Contains("nested more than"));
}

TEST_CASE("json_reader: accessors name the value's place and what was expected", "[io][json]") {
  const auto v = parse_json("{\n  \"gain\": \"high\",\n  \"list\": [1]\n}", "calib.json");
  const auto error_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const btfx::error& e) {
      CHECK(e.code() == errc::format);
      return e.what();
    }
    FAIL("no error");
    return {};
  };
  CHECK(error_of([&] { (void)v.at("gain").as_number(); }) ==
        "'calib.json':2:11: the value is a string, expected a number");
  CHECK(error_of([&] { (void)v.at("gamma"); }) == "'calib.json':1:1: the object has no member \"gamma\"");
  CHECK(error_of([&] { (void)v.at("list")[1]; }) ==
        "'calib.json':3:11: the array has 1 elements, element 1 does not exist");
  CHECK_THAT(error_of([&] { (void)v.at("list").find("x"); }), Catch::Contains("is an array, expected an object"));
  CHECK_THAT(error_of([&] {
               (void)v.size();
               (void)v.at("gain").size();
             }),
             Catch::Contains("expected an array or an object"));
  CHECK_THAT(error_of([&] { (void)v.at("list").as_bool(); }), Catch::Contains("expected a boolean"));
  CHECK_THAT(error_of([&] { (void)v.as_string(); }), Catch::Contains("expected a string"));
  CHECK_THAT(error_of([&] { (void)v.at("list").members(); }), Catch::Contains("expected an object"));
  CHECK(v.at("list").where() == "'calib.json':3:11");
  CHECK(btfx::json_value().is_null());
}

TEST_CASE("json_reader: read_json_file", "[io][json]") {
  const std::string path = btfx_test::data_path("json_reader_sample.json");
  {
    std::ofstream out(path, std::ios::binary);
    out << "{\"offset\": [0.01, 0.02, 0.03],\n \"gamma\": 2.2\n";  // not closed
  }
  try {
    (void)btfx::read_json_file(path);
    FAIL("no error");
  } catch (const btfx::error& e) {
    CHECK(e.code() == errc::format);
    CHECK_THAT(e.what(), Catch::StartsWith("'" + path + "':3:1: the object is not closed"));
  }
  {
    std::ofstream out(path, std::ios::binary | std::ios::app);
    out << "}";
  }
  CHECK(btfx::read_json_file(path).at("offset")[2].as_number() == 0.03);
  try {
    (void)btfx::read_json_file(btfx_test::data_path("json_reader_missing.json"));
    FAIL("no error");
  } catch (const btfx::error& e) {
    CHECK(e.code() == errc::io);
    CHECK_THAT(e.what(), Catch::Contains("json_reader_missing.json"));
  }
}
