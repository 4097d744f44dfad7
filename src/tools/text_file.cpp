#include "yamabico_leg/tools/text_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace yamabico_leg {
namespace tools {

std::string withoutByteOrderMark(std::string text) {
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  return text;
}

bool readTextFile(const std::string& path, std::string* text, std::string* error,
                  std::size_t max_bytes) {
  const bool standard_input = path == "-";
  const int fd = standard_input ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  const auto fail = [&](const std::string& message) {
    *error = path + ": " + message;
    if (!standard_input) ::close(fd);
    return false;
  };
  // A directory opens fine and reads as an error (EISDIR) on Linux; say so before reading.
  struct stat st;
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    return fail(std::string("cannot read: ") + std::strerror(EISDIR));
  }
  std::string data;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(std::string("cannot read: ") + std::strerror(errno));
    }
    if (n == 0) break;
    if (data.size() + static_cast<std::size_t>(n) > max_bytes) {
      return fail("larger than " + std::to_string(max_bytes) + " bytes");
    }
    data.append(buffer, static_cast<std::size_t>(n));
  }
  if (!standard_input) ::close(fd);
  *text = withoutByteOrderMark(std::move(data));
  return true;
}

}  // namespace tools
}  // namespace yamabico_leg
