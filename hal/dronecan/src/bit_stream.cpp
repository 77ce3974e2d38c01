#include "irbl/dronecan/bit_stream.hpp"

namespace irbl::dronecan {

void BitWriter::put_bits(std::uint8_t chunk, unsigned width) {
  for (unsigned k = width; k-- > 0;) {
    const std::size_t byte = bit_ / 8;
    const unsigned pos = 7U - static_cast<unsigned>(bit_ % 8);
    if (pos == 7U) buf_[byte] = 0;  // a new byte starts zeroed: the final padding is zero
    if (((static_cast<unsigned>(chunk) >> k) & 1U) != 0) buf_[byte] = static_cast<std::uint8_t>(buf_[byte] | (1U << pos));
    ++bit_;
  }
}

bool BitWriter::write(std::uint64_t value, unsigned bits) {
  if (bits == 0 || bits > 64 || bit_ + bits > buf_.size() * 8) return false;
  // Chunks from the least significant byte; the last one holds the bits mod 8 top bits.
  for (unsigned done = 0; done < bits; done += 8) {
    const unsigned w = bits - done < 8 ? bits - done : 8;
    const auto chunk = static_cast<std::uint8_t>((value >> done) & ((1U << w) - 1U));
    put_bits(chunk, w);
  }
  return true;
}

std::uint8_t BitReader::get_bits(unsigned width) {
  unsigned v = 0;
  for (unsigned k = 0; k < width; ++k) {
    const std::size_t byte = bit_ / 8;
    const unsigned pos = 7U - static_cast<unsigned>(bit_ % 8);
    v = (v << 1) | ((static_cast<unsigned>(buf_[byte]) >> pos) & 1U);
    ++bit_;
  }
  return static_cast<std::uint8_t>(v);
}

bool BitReader::read(unsigned bits, std::uint64_t& value) {
  if (bits == 0 || bits > 64 || bit_ + bits > buf_.size() * 8) return false;
  std::uint64_t v = 0;
  for (unsigned done = 0; done < bits; done += 8) {
    const unsigned w = bits - done < 8 ? bits - done : 8;
    v |= static_cast<std::uint64_t>(get_bits(w)) << done;
  }
  value = v;
  return true;
}

bool BitReader::read_signed(unsigned bits, std::int64_t& value) {
  std::uint64_t u = 0;
  if (!read(bits, u)) return false;
  if (bits < 64 && ((u >> (bits - 1)) & 1U) != 0) u |= ~std::uint64_t{0} << bits;  // sign-extend
  value = static_cast<std::int64_t>(u);
  return true;
}

}  // namespace irbl::dronecan
