// Standard error silenced for a while, for the libraries that print their errors there besides
// returning them.
#pragma once

#include <cstdio>

#include <fcntl.h>
#include <unistd.h>

namespace inkgrid {

/// Keeps libpng quiet while it lives: OpenImageIO 2.4 leaves libpng's default error handler,
/// which prints "libpng error: ..." on stderr besides the message OpenImageIO returns, and an
/// error must stay one line. It silences the whole process, so it is only for the checks and
/// the texture loads before a render, when nothing else writes to stderr.
class StderrSilenced {
  public:
    StderrSilenced() {
        std::fflush(stderr);
        saved_ = ::dup(STDERR_FILENO);
        const int null = ::open("/dev/null", O_WRONLY);
        if (saved_ >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
        if (null >= 0) ::close(null);
    }
    ~StderrSilenced() {
        std::fflush(stderr);
        if (saved_ >= 0) {
            ::dup2(saved_, STDERR_FILENO);
            ::close(saved_);
        }
    }
    StderrSilenced(const StderrSilenced&) = delete;
    StderrSilenced& operator=(const StderrSilenced&) = delete;

  private:
    int saved_ = -1;
};

} // namespace inkgrid
