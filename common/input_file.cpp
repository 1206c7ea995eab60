#include "common/input_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "common/errors.h"

namespace ecpd {
namespace {

std::string megabytes(std::size_t bytes) { return fmt::format("{:g} MiB", bytes / 1048576.0); }

struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string readInputFile(const std::string& path, const std::string& what, std::size_t limit) {
  // O_NONBLOCK: opening a FIFO for reading must not wait for a writer; the type is checked on
  // the descriptor itself, so the file cannot be swapped between the check and the read.
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (f.fd < 0)
    throw InputError(fmt::format("{}: cannot open the {} ({})", printableForMessage(path), what,
                                 std::strerror(errno)));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0)
    throw InputError(fmt::format("{}: cannot read the {} ({})", printableForMessage(path), what,
                                 std::strerror(errno)));
  if (!S_ISREG(st.st_mode))
    throw InputError(fmt::format("{}: the {} is not a regular file (a {}); expected a file",
                                 printableForMessage(path), what,
                                 S_ISDIR(st.st_mode)    ? "folder"
                                 : S_ISFIFO(st.st_mode) ? "FIFO"
                                 : S_ISCHR(st.st_mode)  ? "character device"
                                 : S_ISBLK(st.st_mode)  ? "block device"
                                 : S_ISSOCK(st.st_mode) ? "socket"
                                                        : "special file"));
  if (static_cast<std::size_t>(st.st_size) > limit)
    throw InputError(fmt::format("{}: the {} is {}, larger than the limit of {}",
                                 printableForMessage(path), what, megabytes(st.st_size),
                                 megabytes(limit)));
  // Read straight into the text (a trace.csv is megabytes: no copy through a buffer), one byte
  // more than the size said so that a file that grew meanwhile is seen.
  std::string text(static_cast<std::size_t>(st.st_size) + 1, '\0');
  std::size_t have = 0;
  for (;;) {
    if (have == text.size()) text.resize(std::min(limit + 1, 2 * text.size()));
    const ssize_t got = ::read(f.fd, &text[have], text.size() - have);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(fmt::format("{}: cannot read the {} ({})", printableForMessage(path), what,
                                   std::strerror(errno)));
    }
    if (got == 0) break;
    have += static_cast<std::size_t>(got);
    if (have > limit)  // it grew while we read it
      throw InputError(fmt::format("{}: the {} is larger than the limit of {}",
                                   printableForMessage(path), what, megabytes(limit)));
  }
  text.resize(have);
  return text;
}

bool isValidUtf8(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    std::size_t extra;
    unsigned long code;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, code = c & 0x07;
    } else {
      return false;
    }
    if (i + extra >= n) return false;  // cut short
    for (std::size_t k = 1; k <= extra; ++k) {
      if ((s[i + k] & 0xC0) != 0x80) return false;
      code = (code << 6) | (s[i + k] & 0x3F);
    }
    // Overlong forms, surrogates and code points beyond U+10FFFF are not UTF-8.
    if ((extra == 1 && code < 0x80) || (extra == 2 && code < 0x800) ||
        (extra == 3 && code < 0x10000) || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF)
      return false;
    i += extra + 1;
  }
  return true;
}

std::string printableForMessage(const std::string& text, std::size_t max_chars) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= max_chars) {
      out += "…";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += "\\t";
    else if (c < 0x20 || c == 0x7f)
      out += fmt::format("\\x{:02x}", c);
    else
      out += static_cast<char>(c);
  }
  return isValidUtf8(out) ? out : [&] {
    std::string ascii;  // a message must itself be valid text
    for (char c : out)
      ascii += static_cast<unsigned char>(c) < 0x80 ? std::string(1, c) : std::string("?");
    return ascii;
  }();
}

}  // namespace ecpd
