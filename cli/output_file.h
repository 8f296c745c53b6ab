#pragma once

// Output files: checked before any work, written at the end.

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

#include "cli/arguments.h"

namespace fcgrasp::cli {

/// Checks before any work that an output file can be created: `path` is not a directory and its
/// directory exists (and is one). Throws a UsageError naming the flag, the path and the problem.
/// "-" (standard output) passes when `dash_is_stdout`.
inline void RequireWritable(const std::string& flag, const std::string& path,
                            bool dash_is_stdout = false) {
  namespace fs = std::filesystem;
  if (path.empty()) throw UsageError(flag + ": empty file name");
  if (dash_is_stdout && path == "-") return;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw UsageError(flag + ": '" + path + "' is a directory");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw UsageError(flag + ": cannot write '" + path + "': " +
                     (fs::exists(parent, ec)
                          ? "'" + parent.string() + "' is not a directory"
                          : "directory '" + parent.string() + "' does not exist"));
  }
}

/// A file written in 1 MiB chunks. std::filebuf sends every write of 1 KiB or more straight to
/// the kernel, whatever buffer it is given: a plan's JSON, one 1.7 KB grasp at a time, took
/// 20,000 writev calls for 20,000 grasps (13% of the whole process's time on this VM); through
/// this buffer it takes 35.
class ChunkedFileBuf : public std::streambuf {
 public:
  explicit ChunkedFileBuf(std::FILE* file) : file_(file), buffer_(1 << 20) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  ChunkedFileBuf(const ChunkedFileBuf&) = delete;
  ChunkedFileBuf& operator=(const ChunkedFileBuf&) = delete;
  ~ChunkedFileBuf() override { Flush(); }

  /// Writes out what is buffered; false on a write error (then and after).
  bool Flush() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    if (n > 0 && ok_) ok_ = std::fwrite(pbase(), 1, n, file_) == n;
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return ok_;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!Flush()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    std::streamsize done = 0;
    while (done < n) {
      if (pptr() == epptr() && !Flush()) return done;
      const std::streamsize room = epptr() - pptr();
      const std::streamsize k = std::min(room, n - done);
      std::memcpy(pptr(), s + done, static_cast<std::size_t>(k));
      pbump(static_cast<int>(k));
      done += k;
    }
    return done;
  }
  int sync() override { return Flush() ? 0 : -1; }

 private:
  std::FILE* file_;
  std::vector<char> buffer_;
  bool ok_ = true;
};

/// Creates `path` and lets `write` fill it; on failure one line "cannot write 'PATH' (REASON)"
/// for the caller to prefix, else empty.
inline std::string WriteFile(const std::string& path,
                             const std::function<void(std::ostream&)>& write) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) return "cannot write '" + path + "' (" + std::strerror(errno) + ")";
  bool ok = true;
  {
    ChunkedFileBuf buffer(file);
    std::ostream f(&buffer);
    write(f);
    ok = f.good() && buffer.Flush();
  }
  ok = std::fclose(file) == 0 && ok;
  if (!ok) return "cannot write '" + path + "' (write error)";
  return "";
}

/// Writes `text` to `path`, as above.
inline std::string WriteFile(const std::string& path, const std::string& text) {
  return WriteFile(path, [&text](std::ostream& f) { f << text; });
}

}  // namespace fcgrasp::cli
