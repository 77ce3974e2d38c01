#pragma once
// DSDL bit stream (spec: lidar-and-can-protocols.md sec. B, "Serialization rules"): an N-bit value
// is cut into 8-bit chunks starting at its least significant byte; the chunks are emitted in order,
// each written most-significant-bit first into the stream; the last chunk holds the N mod 8 most
// significant bits. The stream is padded to a whole byte with zero bits.
// Both classes work on a caller's buffer and never allocate; overruns are reported, not written.
#include <cstddef>
#include <cstdint>
#include <span>

namespace irbl::dronecan {

class BitWriter {
 public:
  explicit BitWriter(std::span<std::uint8_t> buf) : buf_(buf) {}

  /// Appends the low `bits` (1..64) bits of `value`. Returns false (and writes nothing) on overrun.
  bool write(std::uint64_t value, unsigned bits);
  bool write_signed(std::int64_t value, unsigned bits) { return write(static_cast<std::uint64_t>(value), bits); }
  /// Bytes used so far, the last one zero-padded.
  [[nodiscard]] std::size_t bytes() const { return (bit_ + 7) / 8; }
  [[nodiscard]] std::size_t bits() const { return bit_; }

 private:
  void put_bits(std::uint8_t chunk, unsigned width);  // width 1..8, MSB first
  std::span<std::uint8_t> buf_;
  std::size_t bit_ = 0;
};

class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> buf) : buf_(buf) {}

  /// Reads `bits` (1..64) bits as an unsigned value. Returns false on overrun (value untouched).
  bool read(unsigned bits, std::uint64_t& value);
  /// Reads a two's complement value of `bits` bits, sign-extended.
  bool read_signed(unsigned bits, std::int64_t& value);
  [[nodiscard]] std::size_t bits_left() const { return buf_.size() * 8 - bit_; }

 private:
  std::uint8_t get_bits(unsigned width);  // width 1..8, MSB first
  std::span<const std::uint8_t> buf_;
  std::size_t bit_ = 0;
};

}  // namespace irbl::dronecan
