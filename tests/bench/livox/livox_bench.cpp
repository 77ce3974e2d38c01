// MID-360 receive-path benchmarks (target: BM_ParseMid360 >= 10 M points/s with CRC).
// items_per_second = points per second (96 points per type-1 packet, fact sheet A3).
#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <vector>

#include "irbl/hal/livox/crc.hpp"
#include "irbl/hal/livox/frame_assembler.hpp"
#include "irbl/hal/livox/packet_encoder.hpp"
#include "irbl/hal/livox/packet_parser.hpp"

using namespace irbl::hal::livox;

namespace {
// 64 distinct full packets (like a stream), points 1-40 m away, 5 us apart (200 k points/s).
std::vector<std::array<std::uint8_t, kMaxPacketSize>> make_packets(std::size_t n) {
  std::vector<std::array<std::uint8_t, kMaxPacketSize>> v(n);
  std::uint32_t x = 1;
  for (std::size_t k = 0; k < n; ++k) {
    std::array<CartesianHighRaw, kPointsPerPacket> pts{};
    for (auto& p : pts) {
      auto r = [&]() { return static_cast<std::int32_t>((x = x * 1664525u + 1013904223u) >> 16) - 32768; };
      p = {r(), r(), r() / 4, static_cast<std::uint8_t>(x >> 8), 0};
    }
    EncodeHeader h;
    h.udp_cnt = static_cast<std::uint16_t>(k);
    h.time_interval = 4800;
    h.timestamp_ns = 1'000'000'000ull + k * 480'000ull;
    (void)encode_cartesian_high(h, pts, v[k]);
  }
  return v;
}

void BM_ParseMid360(benchmark::State& st) {
  const auto pkts = make_packets(64);
  auto out = std::make_unique<ParsedPacket>();
  const CrcMode mode = st.range(0) ? CrcMode::kRequire : CrcMode::kIgnore;
  std::size_t i = 0;
  for (auto _ : st) {
    const ParseStatus s = parse_packet(pkts[i++ & 63], mode, *out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out->points[95].z);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(kPointsPerPacket));
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(kMaxPacketSize));
  st.SetLabel(st.range(0) ? "with CRC-32" : "no CRC");
}
BENCHMARK(BM_ParseMid360)->Arg(1)->Arg(0);

void BM_Crc32(benchmark::State& st) {
  const auto pkts = make_packets(1);
  for (auto _ : st) benchmark::DoNotOptimize(crc32(pkts[0]));
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(kMaxPacketSize));
}
BENCHMARK(BM_Crc32);

// Decoder (sequence check, counters) + assembler into 100 ms frames: the whole pure receive path.
void BM_DecodeAssembleMid360(benchmark::State& st) {
  // 4096 packets = 1.97 s of stream; each lap restarts udp_cnt at 0 (a restart, accepted) and
  // jumps time back > 1 s (an assembler time reset), so nothing is rejected as stale.
  const auto base = make_packets(4096);
  auto out = std::make_unique<ParsedPacket>();
  auto fa = std::make_unique<FrameAssembler>();
  PacketDecoder dec(CrcMode::kRequire);
  std::size_t i = 0;
  for (auto _ : st) {
    if (dec.decode(base[i++ & 4095], *out) == ParseStatus::kOk) fa->add_packet(*out);
    if (const auto* f = fa->acquire_frame()) fa->release_frame(f);
  }
  if (dec.counters().rejected() != 0) st.SkipWithError("packets rejected");
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(kPointsPerPacket));
}
BENCHMARK(BM_DecodeAssembleMid360);
}  // namespace
