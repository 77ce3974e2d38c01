#pragma once
// CRC-32 (IEEE/zlib: poly 0x04C11DB7 reflected, init/xorout 0xFFFFFFFF, check 0xCBF43926) and
// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, check 0x29B1), the two CRCs of the
// MID-360 protocol (fact sheet A2b). CRC-32 is slicing-by-8 (eight 1 KiB tables built at compile
// time): the point stream is ~3 MB/s per sensor and the parse bench wants >= 10 M points/s.
#include <cstdint>
#include <span>

namespace irbl::hal::livox {

/// CRC-32 of `data`, continuing from `crc` (pass the previous result to chain; 0 to start).
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);
/// CRC-16/CCITT-FALSE of `data`.
[[nodiscard]] std::uint16_t crc16_ccitt_false(std::span<const std::uint8_t> data);

}  // namespace irbl::hal::livox
