#pragma once
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <string>

namespace pastel {

// Held by whoever writes to standard error or swaps it (QuietStderr), so a batch's threads neither lose
// nor interleave each other's lines.
inline std::recursive_mutex& stderr_mutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

// Keeps standard error off the terminal for its lifetime: image libraries print their own warnings and
// errors there ("libpng warning: iCCP: known incorrect sRGB profile", "libpng error: Read Error", libjpeg's
// "Premature end of JPEG file") before, or instead of, the one line the tool gives. What they printed is
// kept (an anonymous temporary file) for the caller to judge. It swaps the process's file descriptor 2, so
// it holds stderr_mutex() for its lifetime: another thread's line waits rather than vanishes.
class QuietStderr {
 public:
  QuietStderr() : lock_(stderr_mutex()) {
    std::fflush(stderr);
    saved_ = ::dup(2);
    capture_ = std::tmpfile();
    const int target = capture_ ? ::fileno(capture_) : ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && target >= 0) ::dup2(target, 2);
    if (!capture_ && target >= 0) ::close(target);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
    if (capture_) std::fclose(capture_);
  }

  // What was printed so far.
  std::string text() const {
    std::fflush(stderr);
    if (!capture_) return {};
    std::string out;
    char buffer[4096];
    const auto end = ::lseek(::fileno(capture_), 0, SEEK_END);
    for (off_t at = 0; at < end;) {
      const auto got = ::pread(::fileno(capture_), buffer, sizeof(buffer), at);
      if (got <= 0) break;
      out.append(buffer, static_cast<std::size_t>(got));
      at += got;
    }
    return out;
  }

 private:
  std::lock_guard<std::recursive_mutex> lock_;
  int saved_ = -1;
  std::FILE* capture_ = nullptr;
};

}  // namespace pastel
