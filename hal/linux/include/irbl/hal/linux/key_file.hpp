#pragma once
// Reads a shared secret key (the odometry message's HMAC key) from a file at init, refusing one
// that others could read or swap: it must be a regular file (not a symbolic link, FIFO or
// directory), with no group or other permission bits (chmod 600, as OpenSSH demands of private
// keys), holding exactly the key's bytes (raw, no newline). Make one with
//   head -c 32 /dev/urandom > odom.key && chmod 600 odom.key
#include <cstdint>
#include <span>
#include <string>

namespace irbl::hal::linux_backend {

enum class KeyFileError : std::uint8_t {
  kOk = 0,
  kCannotOpen,   ///< missing, or not readable by us (errno in the detail)
  kNotRegular,   ///< a symbolic link, directory, FIFO, device, ...
  kPermissions,  ///< group or other have any permission bit (mode & 077)
  kWrongLength,  ///< not exactly the key's size
  kUnsupported,  ///< this build has no message authentication (no libsodium)
};
const char* to_string(KeyFileError e);

/// Fills `key` from `path`. On failure `key` is zeroed and `detail` (when given) says what was
/// found, e.g. "mode 0644" or "33 bytes, want 32".
KeyFileError read_key_file(const std::string& path, std::span<std::uint8_t> key, std::string* detail = nullptr);

}  // namespace irbl::hal::linux_backend
