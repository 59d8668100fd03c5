#pragma once
/// \file
/// \brief `sane_scanner`: a ScanDevice that drives a real scanner through SANE (CMake target btfx::sane).
///
/// Not part of `<btfx/btfx.hpp>` or `<btfx/device.hpp>` because it needs libsane: include
/// `<btfx/device/sane_scanner.hpp>` and link `btfx::sane`. Usage and the pitfalls it handles: docs/sane.md.
#define BTFX_SANE_SCANNER_INCLUDED 1

#include <btfx/core/image.hpp>
#include <btfx/core/json_writer.hpp>
#include <btfx/device/detail/sane_frame.hpp>
#include <btfx/device/detail/sane_library.hpp>
#include <btfx/device/detail/sane_option.hpp>
#include <btfx/device/detail/sane_status.hpp>
#include <btfx/device/scan_device.hpp>

#include <sane/sane.h>
#include <sane/saneopts.h>

#include <poll.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// A device SANE can open, as `sane_get_devices` lists it.
struct sane_device_info {
  std::string name, vendor, model, type;
};

/// \brief The devices SANE finds (the backends in SANE_CONFIG_DIR/dll.conf; `net:` ones through saned).
/// \param local_only leave out network devices
inline std::vector<sane_device_info> sane_devices(bool local_only = false) {
  const detail::sane_library library;
  detail::sane_lock lock;
  const SANE_Device** list = nullptr;
  if (const SANE_Status s = sane_get_devices(&list, local_only ? SANE_TRUE : SANE_FALSE); s != SANE_STATUS_GOOD)
    detail::sane_fail(s, "(discovery)", "sane_get_devices");
  std::vector<sane_device_info> found;  // the list is only valid until the next SANE call: copy it
  for (; list && *list; ++list) {
    auto text = [](SANE_String_Const s) { return std::string(s ? s : ""); };
    found.push_back({text((*list)->name), text((*list)->vendor), text((*list)->model), text((*list)->type)});
  }
  return found;
}

/// Runtime knobs of a `sane_scanner`.
struct sane_scanner_params {
  bool non_blocking = false;                ///< ask for non-blocking reads (sane_set_io_mode); waits on the select fd
  std::size_t read_buffer_bytes = 1 << 18;  ///< the buffer handed to each sane_read
  /// Called after each chunk with the bytes read so far and the bytes expected (−1 when the length is unknown);
  /// may call `cancel()`.
  std::function<void(long long read, long long expected)> progress;
};

/// Samples as [0, 1]: code / (2^depth − 1); 1-bit gray is inverted, since SANE sends 1 for black.
inline image<float> to_image(const sane_scan& s) {
  image<float> img(s.width, s.height, s.channels);
  const double scale = 1.0 / double((1u << s.depth) - 1u);
  const bool inverted = s.depth == 1 && s.channels == 1;
  for (index_t t = 0; t < img.texels(); ++t)
    for (int c = 0; c < s.channels; ++c) {
      const double v = double(s.samples[size_t(t * s.channels + c)]) * scale;
      img.planes()(t, c) = float(inverted ? 1.0 - v : v);
    }
  return img;
}

/// \brief A scanner opened through SANE; models ScanDevice (docs/concepts.md#scandevice).
///
/// Every SANE call is serialised by one process-wide mutex and the library is initialised once for all
/// scanners (docs/sane.md). After any error the scan is cancelled and the device can scan again.
class sane_scanner {
 public:
  /// Opens the device (e.g. "test:0", "net:host:test:0"); a missing or busy device is an errc::device error.
  explicit sane_scanner(const std::string& device, sane_scanner_params params = {}) : s_(std::make_unique<state>()) {
    s_->name = device;
    s_->params = std::move(params);
    detail::sane_lock lock;
    if (const SANE_Status st = sane_open(device.c_str(), &s_->handle); st != SANE_STATUS_GOOD) {
      s_->handle = nullptr;
      detail::fail(errc::device, "cannot open SANE device '", device, "': ", detail::sane_status_name(st), ": ",
                   detail::sane_status_advice(st));
    }
    reload_options();
  }
  sane_scanner(sane_scanner&&) noexcept = default;
  sane_scanner& operator=(sane_scanner&&) noexcept = default;
  ~sane_scanner() {
    if (!s_ || !s_->handle) return;
    detail::sane_lock lock;
    sane_close(s_->handle);
  }

  /// The runtime knobs; changes take effect at the next scan.
  sane_scanner_params& params() noexcept { return s_->params; }

  /// The SANE device name.
  std::string name() const { return s_->name; }

  /// \brief A raw colour scan (mode Color) at the request's resolution, depth and area; samples in [0, 1].
  image<float> acquire(const scan_request& request) {
    sane_scan s = scan(request, SANE_VALUE_SCAN_MODE_COLOR);
    if (s.channels != 3)
      detail::fail(errc::device, "SANE device '", name(), "' sent ", s.channels, " channel(s) in mode Color");
    return to_image(s);
  }

  /// \brief Sets mode (unless empty), depth, resolution and area, then scans: the sample codes as delivered.
  sane_scan scan(const scan_request& request, const std::string& mode) {
    configure(request, mode);
    sane_scan s = scan();
    if (request.depth > 0 && s.depth != request.depth)
      detail::fail(errc::device, "SANE device '", name(), "' sent ", s.depth, "-bit samples for a ", request.depth,
                   "-bit request; it may not support that depth (`scanimage --help -d ", name(), "`)");
    return s;
  }

  /// Scans with the options as they are now.
  sane_scan scan() {
    require_open();
    state& st = *s_;
    st.cancelled = false;
    st.last = {};
    // Always sane_cancel at the end, also after an error, so the device can start again (SANE.md pitfall 11).
    // Through saned, sane-backends 1.2's net backend loses track of its connection after a read fails or a frame
    // ends early (the next call can crash inside it, a reopen on that connection fails): such a handle only closes.
    struct finish {
      state& st;
      bool done = false;
      ~finish() {
        detail::sane_lock lock;
        sane_cancel(st.handle);
        st.scanning = false;
        if (!done && st.name.rfind("net:", 0) == 0) st.broken = true;
      }
    } finisher{st};
    detail::sane_frame_assembler frames(st.name);
    std::vector<unsigned char> buffer(std::max<std::size_t>(st.params.read_buffer_bytes, 1024));
    const SANE_Int max = SANE_Int(std::min<std::size_t>(buffer.size(), 1u << 30));
    long long read = 0, expected = 0;
    while (!frames.complete()) {
      if (frames.frames() >= 3)
        detail::fail(errc::device, "SANE device '", st.name, "': more than 3 frames and none was the last");
      SANE_Parameters p{};
      int fd = -1;
      {
        detail::sane_lock lock;
        if (st.cancelled) detail::sane_fail(SANE_STATUS_CANCELLED, st.name, "sane_start");
        st.scanning = true;
        if (const SANE_Status s = sane_start(st.handle); s != SANE_STATUS_GOOD)
          detail::sane_fail(s, st.name, "sane_start");
        // Parameters before sane_start are estimates (pitfall 5): ask after every start.
        if (const SANE_Status s = sane_get_parameters(st.handle, &p); s != SANE_STATUS_GOOD)
          detail::sane_fail(s, st.name, "sane_get_parameters");
        // Blocking is every backend's default, but the test backend keeps the mode of the previous scan: say it.
        if (sane_set_io_mode(st.handle, st.params.non_blocking ? SANE_TRUE : SANE_FALSE) == SANE_STATUS_GOOD &&
            st.params.non_blocking) {
          SANE_Int f = -1;
          if (sane_get_select_fd(st.handle, &f) == SANE_STATUS_GOOD) fd = f;
        }
      }
      frames.begin_frame(p);
      expected = p.lines > 0 ? expected + static_cast<long long>(p.lines) * p.bytes_per_line : -1;
      for (;;) {
        SANE_Int len = 0;
        int s;
        {
          detail::sane_lock lock;
          s = detail::sane_read_status(st.handle, buffer.data(), max, &len);
        }
        if (s == SANE_STATUS_EOF) break;
        if (s != SANE_STATUS_GOOD) detail::sane_fail(s, st.name, "sane_read");
        // Some backends return GOOD with a bogus length (pitfall 10): never trust it.
        if (len < 0 || len > max)
          detail::fail(errc::device, "SANE device '", st.name, "': sane_read returned ", len, " bytes for a buffer of ",
                       max, "; the backend is faulty (try without non-blocking mode)");
        if (len == 0) {  // no data yet (non-blocking, or through net): wait instead of spinning (pitfall 9)
          if (fd >= 0) {
            pollfd pfd{fd, POLLIN, 0};
            ::poll(&pfd, 1, 100);
          } else {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          }
          continue;
        }
        frames.feed(buffer.data(), size_t(len));
        read += len;
        if (st.params.progress) st.params.progress(read, expected);
      }
      frames.end_frame();
      st.last.frames = frames.frames();
      st.last.params = p;
    }
    sane_scan out = frames.take();
    finisher.done = true;
    st.last.width = out.width;
    st.last.height = out.height;
    st.last.channels = out.channels;
    st.last.depth = out.depth;
    return out;
  }

  /// \brief Cancels a scan in progress (from any thread, or from the progress callback): it ends with an
  /// errc::device error that says it was cancelled.
  void cancel() {
    detail::sane_lock lock;
    s_->cancelled = true;
    if (s_->scanning) sane_cancel(s_->handle);
  }

  /// The option descriptors, as the device reported them after the last reload.
  std::vector<sane_option> options() const {
    detail::sane_lock lock;
    return s_->options;
  }
  bool has_option(const std::string& option) const {
    detail::sane_lock lock;
    return find(option) != nullptr;
  }

  /// \brief The option's current value, typed on its descriptor (BOOL, INT, FIXED, STRING).
  sane_value get(const std::string& option) const {
    detail::sane_lock lock;
    return get_locked(usable(option, false));
  }

  /// \brief Sets an option, checking that it is active and settable and converting the value on the descriptor's
  /// type (a number to an INT option is rounded). Returns the value the device took: read back when it reports
  /// SANE_INFO_INEXACT. The descriptors are re-read when it reports SANE_INFO_RELOAD_OPTIONS.
  sane_value set(const std::string& option, const sane_value& value) {
    detail::sane_lock lock;
    const sane_option o = usable(option, true);
    std::vector<char> buffer;
    detail::encode_sane_value(o, value, buffer, s_->name);
    SANE_Int info = 0;
    if (const SANE_Status st = sane_control_option(s_->handle, o.index, SANE_ACTION_SET_VALUE, buffer.data(), &info);
        st != SANE_STATUS_GOOD)
      detail::sane_fail(st, s_->name, "setting option " + option + " to " + sane_value_json(value));
    // The net backend rejects the next call unless the descriptors are re-read (SANE.md pitfall 4).
    if (info & SANE_INFO_RELOAD_OPTIONS) reload_options();
    sane_value took = detail::decode_sane_value(o, buffer);
    if (info & SANE_INFO_INEXACT) {
      const sane_option* now = find(option);
      if (now && now->active() && now->readable()) took = get_locked(*now);
    }
    s_->settings[option] = took;
    return took;
  }
  /// A string literal is a STRING value (not a bool, and `set(o, 0)` stays an INT).
  template <std::size_t N>
  sane_value set(const std::string& option, const char (&value)[N]) {
    return set(option, sane_value(std::string(value)));
  }

  /// \brief The options this scanner set and what the last scan delivered, as a JSON object.
  std::string options_json() const {
    json_writer w;
    w.begin_object().value("device", s_->name);
    w.begin_object("options");
    for (const auto& [key, v] : s_->settings) std::visit([&, k = key](const auto& x) { w.value(k, x); }, v);
    w.end();
    if (s_->last.frames > 0) {
      w.begin_object("delivered")
          .value("width", (long long)s_->last.width)
          .value("height", (long long)s_->last.height)
          .value("channels", s_->last.channels)
          .value("depth", s_->last.depth)
          .value("frames", s_->last.frames)
          .value("bytes_per_line", (long long)s_->last.params.bytes_per_line)
          .value("lines_announced", (long long)s_->last.params.lines)
          .end();
    }
    w.end();
    return w.str();
  }

  /// The area scanned by `scan(request, mode)` is widened by this much at its far edges, so that a size such as
  /// 215.9 mm is not truncated by SANE's 16.16 fixed point to one pixel less (SANE.md pitfall 2).
  static constexpr double area_epsilon_mm = 1e-4;

 private:
  struct delivered {
    index_t width = 0, height = 0;
    int channels = 0, depth = 0, frames = 0;
    SANE_Parameters params{};
  };
  struct state {
    detail::sane_library library;  // first member: outlives the handle
    std::string name;
    SANE_Handle handle = nullptr;
    sane_scanner_params params;
    std::vector<sane_option> options;
    std::map<std::string, sane_value> settings;
    delivered last;
    bool scanning = false;  // guarded by sane_mutex()
    bool broken = false;    // a failed read through saned: only sane_close is safe
    std::atomic<bool> cancelled{false};
  };

  // The helpers below expect sane_mutex() to be held.
  void reload_options() {
    // Descriptor 0 first: the net backend fetches (and after RELOAD_OPTIONS re-fetches) the descriptors only then,
    // and rejects sane_control_option until it has (SANE.md pitfall 4).
    if (!sane_get_option_descriptor(s_->handle, 0))
      detail::fail(errc::device, "SANE device '", s_->name, "' lists no options; the backend or saned is faulty");
    SANE_Int count = 0;
    if (const SANE_Status st = sane_control_option(s_->handle, 0, SANE_ACTION_GET_VALUE, &count, nullptr);
        st != SANE_STATUS_GOOD)
      detail::sane_fail(st, s_->name, "reading the option count");
    s_->options.clear();
    for (int i = 1; i < count; ++i) s_->options.push_back(detail::read_sane_option(s_->handle, i));
  }
  const sane_option* find(const std::string& option) const {
    for (const auto& o : s_->options)
      if (o.name == option) return &o;
    return nullptr;
  }
  void require_open() const {
    if (s_->broken)
      detail::fail(errc::device, "SANE device '", s_->name,
                   "': after a failed read through saned this handle cannot be used again (a sane-backends 1.2 net "
                   "backend bug); destroy the sane_scanner and open the device again");
  }
  sane_option usable(const std::string& option, bool writing) const {
    require_open();
    const sane_option* o = find(option);
    if (!o)
      detail::fail(errc::invalid_argument, "SANE device '", s_->name, "' has no option '", option,
                   "' (`scanimage --help -d ", s_->name, "` lists its options)");
    if (!o->scalar())
      detail::fail(errc::invalid_argument, "SANE device '", s_->name, "': option ", option,
                   " is a button, group or array, which btfx does not read or write");
    if (!o->active())
      detail::fail(errc::invalid_argument, "SANE device '", s_->name, "': option ", option,
                   " is inactive now (another option, such as the mode, switches it off)");
    if (writing && !o->settable())
      detail::fail(errc::invalid_argument, "SANE device '", s_->name, "': option ", option,
                   " cannot be set by software");
    if (!writing && !o->readable())
      detail::fail(errc::invalid_argument, "SANE device '", s_->name, "': option ", option, " cannot be read");
    return *o;
  }
  sane_value get_locked(const sane_option& o) const {
    std::vector<char> buffer(size_t(std::max(o.size, int(sizeof(SANE_Word)))), 0);
    if (const SANE_Status st = sane_control_option(s_->handle, o.index, SANE_ACTION_GET_VALUE, buffer.data(), nullptr);
        st != SANE_STATUS_GOOD)
      detail::sane_fail(st, s_->name, "reading option " + o.name);
    return detail::decode_sane_value(o, buffer);
  }

  // Sets what a scan_request asks for; geometry options a device lacks or keeps inactive are left alone when
  // the request is the whole glass.
  void configure(const scan_request& r, const std::string& mode) {
    if (!std::isfinite(r.dpi) || r.dpi <= 0)
      detail::fail(errc::invalid_argument, "scan request: dpi ", r.dpi, " must be a positive number");
    const double area[4] = {r.x_mm, r.y_mm, r.width_mm, r.height_mm};
    for (double a : area)
      if (!std::isfinite(a) || a < 0)
        detail::fail(errc::invalid_argument, "scan request: the area (", r.x_mm, ", ", r.y_mm, ", ", r.width_mm, " x ",
                     r.height_mm, " mm) must be finite and not negative");
    const bool whole = r.width_mm == 0 && r.height_mm == 0;
    if (!whole && (r.width_mm == 0 || r.height_mm == 0))
      detail::fail(errc::invalid_argument, "scan request: a ", r.width_mm, " x ", r.height_mm,
                   " mm area is empty; give both sizes, or 0 x 0 for the whole glass");
    if (!mode.empty()) set(SANE_NAME_SCAN_MODE, mode);
    if (r.depth > 0 && option_active(SANE_NAME_BIT_DEPTH)) set(SANE_NAME_BIT_DEPTH, r.depth);
    const sane_value dpi = set(SANE_NAME_SCAN_RESOLUTION, r.dpi);
    const double took_dpi = std::holds_alternative<int>(dpi) ? double(std::get<int>(dpi)) : std::get<double>(dpi);
    const char* names[4] = {SANE_NAME_SCAN_TL_X, SANE_NAME_SCAN_TL_Y, SANE_NAME_SCAN_BR_X, SANE_NAME_SCAN_BR_Y};
    const double want[4] = {r.x_mm, r.y_mm, r.x_mm + r.width_mm + area_epsilon_mm,
                            r.y_mm + r.height_mm + area_epsilon_mm};
    for (int k = 0; k < 4; ++k) {
      if (!option_active(names[k])) {
        if (whole) continue;
        detail::fail(errc::invalid_argument, "SANE device '", s_->name, "' cannot set the scan area (option ", names[k],
                     " is missing or inactive); ask for the whole glass (0 x 0 mm)");
      }
      const sane_option o = option_copy(names[k]);
      double v = whole ? (k < 2 ? o.min : o.max) : want[k];
      if (o.unit == SANE_UNIT_PIXEL) v = v / 25.4 * took_dpi;
      if (o.has_range && k >= 2 && v > o.max) v = o.max;  // the epsilon must not leave the glass
      if (o.type == SANE_TYPE_INT) v = k < 2 ? std::floor(v) : std::ceil(v - 1e-6);
      set(names[k], v);
    }
  }
  bool option_active(const char* option) const {
    detail::sane_lock lock;
    const sane_option* o = find(option);
    return o && o->active() && o->settable();
  }
  sane_option option_copy(const char* option) const {
    detail::sane_lock lock;
    return usable(option, true);
  }

  std::unique_ptr<state> s_;
};

static_assert(is_scan_device_v<sane_scanner>, "sane_scanner must model ScanDevice");

BTFX_END_NAMESPACE
