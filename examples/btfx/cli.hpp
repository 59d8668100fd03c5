// Shared pieces of the btfx command-line program: argument parsing and file helpers.
#pragma once

#include <btfx/core/direction.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/json_writer.hpp>
#include <btfx/device/scan_device.hpp>
#include <btfx/io/fmf.hpp>
#include <btfx/io/image_io.hpp>
#include <btfx/sim/ground_truth.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace cli {

using btfx::index_t;

/// `--name value` options, `--flag` switches and positional arguments, checked against what a command accepts.
class args {
 public:
  /// \param options names that take a value; \param flags names that do not; \param multi names taking 4 values
  args(const std::vector<std::string>& argv, const std::vector<std::string>& options,
       const std::vector<std::string>& flags = {}, const std::vector<std::string>& multi = {}) {
    for (size_t i = 0; i < argv.size(); ++i) {
      const std::string& a = argv[i];
      if (a.rfind("--", 0) != 0) {
        positional_.push_back(a);
        continue;
      }
      const std::string name = a.substr(2);
      if (contains(flags, name)) {
        values_[name] = {"1"};
      } else if (contains(options, name) || contains(multi, name)) {
        const size_t n = contains(multi, name) ? 4 : 1;
        std::vector<std::string> v;
        for (size_t k = 0; k < n; ++k) {
          if (i + 1 >= argv.size()) btfx::fail(btfx::errc::invalid_argument, "option ", a, " needs ", n, " value(s)");
          v.push_back(argv[++i]);
        }
        values_[name] = v;
      } else {
        btfx::fail(btfx::errc::invalid_argument, "unknown option ", a, " (see btfx help)");
      }
    }
  }
  bool has(const std::string& n) const { return values_.count(n) > 0; }
  std::string get(const std::string& n, const std::string& fallback) const {
    return has(n) ? values_.at(n)[0] : fallback;
  }
  std::string required(const std::string& n) const {
    if (!has(n)) btfx::fail(btfx::errc::invalid_argument, "missing --", n);
    return values_.at(n)[0];
  }
  const std::vector<std::string>& list(const std::string& n) const { return values_.at(n); }
  long long integer(const std::string& n, long long fallback, long long lo, long long hi) const {
    if (!has(n)) return fallback;
    return parse_integer(values_.at(n)[0], "--" + n, lo, hi);
  }
  double real(const std::string& n, double fallback) const {
    if (!has(n)) return fallback;
    return parse_real(values_.at(n)[0], "--" + n);
  }
  const std::vector<std::string>& positional() const { return positional_; }

  static long long parse_integer(const std::string& s, const std::string& what, long long lo, long long hi) {
    size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used != s.size() || s.empty() || v < lo || v > hi)
      btfx::fail(btfx::errc::invalid_argument, what, " must be an integer in [", lo, ", ", hi, "], got '", s, "'");
    return v;
  }
  static double parse_real(const std::string& s, const std::string& what) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used != s.size() || s.empty() || !std::isfinite(v))
      btfx::fail(btfx::errc::invalid_argument, what, " must be a finite number, got '", s, "'");
    return v;
  }
  /// "THETA,PHI" in degrees.
  static btfx::direction parse_direction(const std::string& s, const std::string& what) {
    const auto comma = s.find(',');
    if (comma == std::string::npos)
      btfx::fail(btfx::errc::invalid_argument, what, " must be THETA,PHI in degrees, got '", s, "'");
    const double t = parse_real(s.substr(0, comma), what + " θ"), p = parse_real(s.substr(comma + 1), what + " φ");
    if (t < 0 || t > 90) btfx::fail(btfx::errc::invalid_argument, what, " θ must be in [0, 90]°, got ", t);
    return btfx::direction::from_degrees(t, p);
  }

 private:
  static bool contains(const std::vector<std::string>& v, const std::string& s) {
    for (const auto& x : v)
      if (x == s) return true;
    return false;
  }
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

/// Creates a folder (and its parents); an error names it.
void make_folder(const std::string& dir);
/// Writes a text file atomically.
void write_text(const std::string& path, const std::string& text);
/// Writes a linear image as a tone-mapped sRGB preview PNG, scaled so its 99th percentile is `white`.
void write_preview(const btfx::image<float>& img, const std::string& path, double white = 0.9);

/// What `btfx simulate` makes; `btfx demo` makes the same.
struct simulation {
  btfx::sim::ground_truth<float> truth;
  std::string material;
  std::vector<std::string> scan_paths;  ///< the 16-bit PNG scans, 0° … 270°
};
/// Parses the simulate options from `a`, simulates and writes DIR/reference.btf, DIR/sample.btf, DIR/scan_*.
simulation simulate_into(const args& a, const std::string& dir);
extern const std::vector<std::string> simulate_options;

/// A subcommand: `btfx NAME ...`. Each command file registers its own (see `command_registrar`), so adding
/// a command is adding a file.
struct command {
  std::string name, usage;
  int (*run)(const std::vector<std::string>& argv);
};
std::vector<command>& commands();
/// `static const command_registrar r{{"name", "usage line", &function}};` at namespace scope of a command file.
struct command_registrar {
  explicit command_registrar(command c) { commands().push_back(std::move(c)); }
};

/// A scan device opened by name, type-erased for the command line (`btfx scan`, `btfx scan-set`).
struct opened_device {
  std::string name;
  std::function<btfx::image<float>(const btfx::scan_request&)> acquire;
  /// Places the sample at an orientation (degrees); empty for real devices, where the user turns it.
  std::function<void(double orientation_deg)> turn_sample;
  /// The device options used, as a JSON object (for the scan-set record).
  std::function<std::string()> options_json;
};
/// Opens devices whose name starts with `prefix` ("" = any name no other prefix claims).
struct device_opener {
  std::string prefix;
  std::function<opened_device(const std::string& name)> open;
};
std::vector<device_opener>& device_openers();
/// `static const device_registrar r{{"sim:", &open_sim}};` in the file that provides a kind of device.
struct device_registrar {
  explicit device_registrar(device_opener o) { device_openers().push_back(std::move(o)); }
};
/// The device called `name`, by the longest matching prefix; a clear error when nothing can open it.
opened_device open_device(const std::string& name);

}  // namespace cli
