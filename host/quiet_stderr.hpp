#pragma once
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

namespace pastel {

// Silences standard error for its lifetime: image libraries print their own warnings and errors there
// ("libpng warning: iCCP: known incorrect sRGB profile", "libpng error: Read Error") before, or instead of,
// the one line the tool gives. Single-threaded use only (it swaps the process's file descriptor 2).
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }

 private:
  int saved_ = -1;
};

}  // namespace pastel
