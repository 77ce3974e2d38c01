#include "irbl/hal/linux/key_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace irbl::hal::linux_backend {

const char* to_string(KeyFileError e) {
  switch (e) {
    case KeyFileError::kOk: return "ok";
    case KeyFileError::kCannotOpen: return "cannot open";
    case KeyFileError::kNotRegular: return "not a regular file";
    case KeyFileError::kPermissions: return "group or other may access it (chmod 600)";
    case KeyFileError::kWrongLength: return "wrong key length";
    case KeyFileError::kUnsupported: return "this build has no message authentication (libsodium)";
  }
  return "unknown";
}

KeyFileError read_key_file(const std::string& path, std::span<std::uint8_t> key, std::string* detail) {
  std::memset(key.data(), 0, key.size());
  auto fail = [&](KeyFileError e, const std::string& why) {
    if (detail) *detail = why;
    return e;
  };
  // O_NOFOLLOW: a link could be pointed elsewhere after the check; O_NONBLOCK: a FIFO must not hang us.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ELOOP) return fail(KeyFileError::kNotRegular, "a symbolic link");
    return fail(KeyFileError::kCannotOpen, std::strerror(errno));
  }
  struct stat st{};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return fail(KeyFileError::kCannotOpen, std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return fail(KeyFileError::kNotRegular, S_ISDIR(st.st_mode) ? "a directory" : "not a regular file");
  }
  char mode[16];
  std::snprintf(mode, sizeof mode, "mode 0%03o", static_cast<unsigned>(st.st_mode & 0777));
  if ((st.st_mode & 077) != 0) {
    ::close(fd);
    return fail(KeyFileError::kPermissions, mode);
  }
  std::array<std::uint8_t, 256> buf{};  // one byte more than any key: a longer file is seen as such
  std::size_t got = 0;
  for (;;) {
    const ssize_t n = ::read(fd, buf.data() + got, buf.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
    if (got == buf.size()) break;
  }
  ::close(fd);
  if (got != key.size() || static_cast<std::size_t>(st.st_size) != key.size()) {
    explicit_bzero(buf.data(), buf.size());
    return fail(KeyFileError::kWrongLength, std::to_string(st.st_size) + " bytes, want " + std::to_string(key.size()));
  }
  std::memcpy(key.data(), buf.data(), key.size());
  explicit_bzero(buf.data(), buf.size());
  if (detail) *detail = mode;
  return KeyFileError::kOk;
}

}  // namespace irbl::hal::linux_backend
