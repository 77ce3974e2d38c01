// libFuzzer entry point for the uavcan.equipment.esc.Status decoder (the ESCs' telemetry: voltage,
// current, temperature as float16, rpm, power, index). A decoded status
//  - has its fields in their DSDL widths (rpm int18, power uint7, index uint5);
//  - re-encodes to 14 bytes that decode to the same status (NaN fields stay NaN), and to the
//    input's bytes when its float16 fields are not NaN and its 2 padding bits are zero.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "irbl/dronecan/messages.hpp"

namespace dc = irbl::dronecan;

namespace {
bool same(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// A half-precision field at byte offset `at` of the DSDL stream is NaN (exponent 31, mantissa not 0).
bool half_is_nan(const std::uint8_t* at) {
  const auto h = static_cast<std::uint16_t>(at[0] | (at[1] << 8));  // low byte first (DSDL chunks)
  return (h & 0x7C00U) == 0x7C00U && (h & 0x03FFU) != 0;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dc::EscStatus m;
  const dc::CodecError e = dc::decode_esc_status(std::span<const std::uint8_t>(data, size), m);
  IRBL_FUZZ_CHECK(irbl::fuzz::named(dc::to_string(e)));
  if (e != dc::CodecError::kOk) return 0;
  IRBL_FUZZ_CHECK(size == dc::kEscStatusSize);
  IRBL_FUZZ_CHECK(m.rpm >= -(1 << 17) && m.rpm < (1 << 17) && m.power_rating_pct <= 127 && m.esc_index <= 31);

  std::array<std::uint8_t, dc::kEscStatusSize> out{};
  std::size_t n = 0;
  IRBL_FUZZ_CHECK(dc::encode_esc_status(m, out, n) == dc::CodecError::kOk && n == dc::kEscStatusSize);
  dc::EscStatus again;
  IRBL_FUZZ_CHECK(dc::decode_esc_status(out, again) == dc::CodecError::kOk);
  IRBL_FUZZ_CHECK(again.error_count == m.error_count && same(again.voltage, m.voltage) &&
                  same(again.current, m.current) && same(again.temperature, m.temperature) && again.rpm == m.rpm &&
                  again.power_rating_pct == m.power_rating_pct && again.esc_index == m.esc_index);
  const bool any_nan = half_is_nan(data + 4) || half_is_nan(data + 6) || half_is_nan(data + 8);
  if (!any_nan && (data[13] & 0x03U) == 0) {
    for (std::size_t i = 0; i < dc::kEscStatusSize; ++i) IRBL_FUZZ_CHECK(out[i] == data[i]);
  }
  return 0;
}
