#pragma once
/// \file
/// \brief Every SANE status as a `btfx::error` (errc::device) that names the device and says what to try.
#ifndef BTFX_SANE_SCANNER_INCLUDED
#error "include <btfx/device/sane_scanner.hpp>, not its detail headers"
#endif

#include <btfx/core/error.hpp>

#include <sane/sane.h>

#include <string>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// The status's enumerator name, e.g. "SANE_STATUS_JAMMED" (stable, unlike sane_strstatus, which is translated).
inline const char* sane_status_name(SANE_Status s) noexcept {
  switch (s) {
    case SANE_STATUS_GOOD: return "SANE_STATUS_GOOD";
    case SANE_STATUS_UNSUPPORTED: return "SANE_STATUS_UNSUPPORTED";
    case SANE_STATUS_CANCELLED: return "SANE_STATUS_CANCELLED";
    case SANE_STATUS_DEVICE_BUSY: return "SANE_STATUS_DEVICE_BUSY";
    case SANE_STATUS_INVAL: return "SANE_STATUS_INVAL";
    case SANE_STATUS_EOF: return "SANE_STATUS_EOF";
    case SANE_STATUS_JAMMED: return "SANE_STATUS_JAMMED";
    case SANE_STATUS_NO_DOCS: return "SANE_STATUS_NO_DOCS";
    case SANE_STATUS_COVER_OPEN: return "SANE_STATUS_COVER_OPEN";
    case SANE_STATUS_IO_ERROR: return "SANE_STATUS_IO_ERROR";
    case SANE_STATUS_NO_MEM: return "SANE_STATUS_NO_MEM";
    case SANE_STATUS_ACCESS_DENIED: return "SANE_STATUS_ACCESS_DENIED";
  }
  return "unknown SANE status";
}

/// What the status means for the user, and what to try.
inline const char* sane_status_advice(SANE_Status s) noexcept {
  switch (s) {
    case SANE_STATUS_GOOD: return "no error";
    case SANE_STATUS_UNSUPPORTED:
      return "the device does not support this; `scanimage --help -d DEVICE` lists what it does";
    case SANE_STATUS_CANCELLED: return "the scan was cancelled; start it again";
    case SANE_STATUS_DEVICE_BUSY:
      return "the device is busy: another program or another handle in this process has it open, or it is still "
             "warming up; close the other user and try again";
    case SANE_STATUS_INVAL:
      return "the device rejected the request (unknown device name or an unsupported value); `scanimage -L` lists the "
             "devices, `scanimage --help -d DEVICE` the values";
    case SANE_STATUS_EOF: return "the device sent no more data; scan again";
    case SANE_STATUS_JAMMED: return "the document feeder is jammed; clear the paper path and scan again";
    case SANE_STATUS_NO_DOCS: return "there is no document in the feeder; load one or choose the flatbed source";
    case SANE_STATUS_COVER_OPEN: return "the scanner cover is open; close it and scan again";
    case SANE_STATUS_IO_ERROR:
      return "communication with the device failed; check its cable or power, or for a net: device that saned runs "
             "and lets this host in (saned.conf)";
    case SANE_STATUS_NO_MEM: return "the SANE backend ran out of memory; scan a smaller area or at a lower resolution";
    case SANE_STATUS_ACCESS_DENIED:
      return "access denied; check the device permissions (group scanner) or the saned user and password";
  }
  return "the backend or saned is faulty; scan again, without non-blocking mode or read delays";
}

/// Throws the `btfx::error` for a failed SANE call: "SANE device 'D': CALL failed: NAME: advice". The status
/// is an int: a faulty backend returns values SANE does not define (the test backend -1), and holding one in a
/// SANE_Status is undefined behaviour.
[[noreturn]] inline void sane_fail(int s, const std::string& device, const std::string& call) {
  if (s >= 0 && s <= int(SANE_STATUS_ACCESS_DENIED)) {
    const auto status = static_cast<SANE_Status>(s);
    fail(errc::device, "SANE device '", device, "': ", call, " failed with ", sane_status_name(status), ": ",
         sane_status_advice(status));
  }
  fail(errc::device, "SANE device '", device, "': ", call, " failed with status ", s,
       ", which SANE does not define: the backend or saned is faulty; scan again, without non-blocking mode or read "
       "delays");
}

/// sane_read's status as the int the backend returned (see sane_fail), through its C ABI: SANE_Status is an
/// int-sized C enum, so the call is the same with int as the result type.
inline int sane_read_status(SANE_Handle h, SANE_Byte* data, SANE_Int max, SANE_Int* len) noexcept {
  using raw_read = int (*)(SANE_Handle, SANE_Byte*, SANE_Int, SANE_Int*);
  static_assert(sizeof(SANE_Status) == sizeof(int), "SANE_Status is an int-sized C enum");
  return reinterpret_cast<raw_read>(&sane_read)(h, data, max, len);
}

}  // namespace detail
BTFX_END_NAMESPACE
