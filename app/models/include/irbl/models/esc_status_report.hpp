#pragma once
// What a simulated ESC reports of its motor model's state in esc.Status (irbl-esc-sim and the
// SITL's ESC nodes send the same fields the same way).
#include <cstdint>

#include "irbl/dronecan/messages.hpp"
#include "irbl/models/esc_motor_model.hpp"

namespace irbl::models {

inline dronecan::EscStatus esc_status_report(const EscMotorParams& p, const EscMotorState& s, std::uint8_t esc_index) {
  dronecan::EscStatus st;
  st.voltage = static_cast<float>(s.voltage);
  st.current = static_cast<float>(s.current);
  st.temperature = static_cast<float>(s.temperature_k);
  st.rpm = static_cast<std::int32_t>(s.rpm);
  st.power_rating_pct = static_cast<std::uint8_t>(s.rpm / p.max_rpm * 100.0);
  st.esc_index = esc_index;
  return st;
}

}  // namespace irbl::models
