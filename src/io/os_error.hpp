#pragma once
/// The OS's text for an errno value, thread-safe (strerror is not).
#include <cstring>
#include <string>

namespace hrom::io_detail {

// strerror_r is the XSI version (returns int) or the GNU one (returns char*)
// depending on feature macros; overloads take whichever this libc gives.
inline std::string strerror_result(int rc, const char* buf) { return rc == 0 ? buf : "unknown error"; }
inline std::string strerror_result(const char* msg, const char*) { return msg; }

inline std::string os_error(int err) {
  char buf[256] = {0};
  return strerror_result(strerror_r(err, buf, sizeof buf), buf);
}

}  // namespace hrom::io_detail
