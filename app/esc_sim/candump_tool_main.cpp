// irbl-candump-tool: can-utils log files (candump -l / -L, canplayer -I) through hal/replay's
// reader/writer.
//   gen --out FILE [--iface vcan0] [--transfers N]  write a log of DroneCAN ESC traffic (RawCommand
//                                                   + multi-frame Status) plus 11-bit and RTR frames
//   dump FILE                                       one line per frame: ID FLAGS LEN DATA (our parse)
//   compare A B                                     same frame sequence (ID, flags, bytes; not times)?
//   telemetry FILE [--motors 4]                     replay as ESC telemetry source: last Status per motor
#include <CLI/CLI.hpp>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "irbl/dronecan/messages.hpp"
#include "irbl/dronecan/reassembler.hpp"
#include "irbl/dronecan/transfer_encoder.hpp"
#include "irbl/hal/replay/candump_log.hpp"

namespace {
namespace dc = irbl::dronecan;
using irbl::hal::CanFrame;

bool read_log(const std::string& path, std::vector<irbl::hal::CandumpRecord>& out, std::vector<std::string>& lines) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "cannot open %s\n", path.c_str());
    return false;
  }
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  std::size_t n = 0;
  for (const std::string& l : lines) {
    ++n;
    irbl::hal::CandumpRecord r;
    const irbl::hal::CandumpError e = irbl::hal::parse_candump_line(l, r);
    if (e == irbl::hal::CandumpError::kEmpty) continue;
    if (e != irbl::hal::CandumpError::kOk) {
      std::fprintf(stderr, "%s:%zu: %s: %s\n", path.c_str(), n, irbl::hal::to_string(e), l.c_str());
      return false;
    }
    out.push_back(r);
  }
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"irbl-candump-tool: can-utils log files"};
  app.require_subcommand(1);
  std::string out, iface = "vcan0", a, b;
  int transfers = 100, motors = 4;
  auto* gen = app.add_subcommand("gen", "write a log of DroneCAN ESC traffic");
  gen->add_option("--out", out)->required();
  gen->add_option("--iface", iface)->capture_default_str();
  gen->add_option("--transfers", transfers)->check(CLI::Range(1, 100000))->capture_default_str();
  auto* dump = app.add_subcommand("dump", "print the frames as parsed");
  dump->add_option("file", a)->required();
  auto* cmp = app.add_subcommand("compare", "same frame sequence?");
  cmp->add_option("a", a)->required();
  cmp->add_option("b", b)->required();
  auto* tel = app.add_subcommand("telemetry", "replay a log as the ESC telemetry source");
  tel->add_option("file", a)->required();
  tel->add_option("--motors", motors)->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  if (*gen) {
    std::FILE* f = std::fopen(out.c_str(), "w");
    if (f == nullptr) return 1;
    std::int64_t t_us = 1'700'000'000'000'000;
    std::array<char, irbl::hal::kCandumpMaxLine> line{};
    std::size_t frames_written = 0;
    auto put = [&](const CanFrame& fr) {
      std::size_t len = 0;
      if (irbl::hal::format_candump_line(t_us, iface, fr, line, len) == irbl::hal::CandumpError::kOk) {
        std::fwrite(line.data(), 1, len, f);
        ++frames_written;
      }
      t_us += 500;
    };
    for (int k = 0; k < transfers; ++k) {
      dc::RawCommand rc;
      rc.count = 4;
      for (std::size_t m = 0; m < 4; ++m) rc.cmd[m] = static_cast<std::int16_t>((k * 97 + static_cast<int>(m) * 1000) % 8192);
      std::array<std::uint8_t, dc::kRawCommandMaxSize> p{};
      std::size_t size = 0;
      std::array<CanFrame, dc::kMaxTransferFrames> fr{};
      std::size_t n = 0;
      const auto tid = static_cast<std::uint8_t>(k & 31);
      if (dc::encode_raw_command(rc, p, size) == dc::CodecError::kOk &&
          dc::encode_transfer({dc::CanId{16, dc::TransferKind::kMessage, dc::kRawCommandId, 10, 0, 0}, tid, dc::kRawCommandSignature},
                              std::span<const std::uint8_t>(p.data(), size), fr, n) == dc::EncodeError::kOk)
        for (std::size_t i = 0; i < n; ++i) put(fr[i]);
      dc::EscStatus st{static_cast<std::uint32_t>(k), 16.0F, 2.0F, 300.0F, k * 10, 20, static_cast<std::uint8_t>(k % 4)};
      std::array<std::uint8_t, dc::kEscStatusSize> sp{};
      if (dc::encode_esc_status(st, sp, size) == dc::CodecError::kOk &&
          dc::encode_transfer({dc::CanId{16, dc::TransferKind::kMessage, dc::kEscStatusId, static_cast<std::uint8_t>(20 + k % 4), 0, 0},
                               tid, dc::kEscStatusSignature},
                              sp, fr, n) == dc::EncodeError::kOk)
        for (std::size_t i = 0; i < n; ++i) put(fr[i]);
      if (k % 25 == 0) {  // the other line forms: 11-bit data frame, remote frame
        CanFrame s;
        s.flags = 0;
        s.id = 0x123;
        s.len = 2;
        s.data = {0xDE, 0xAD};
        put(s);
        CanFrame r;
        r.flags = 0;
        r.id = 0x7FF;
        r.flags = CanFrame::kRemote;
        r.len = 0;
        put(r);
      }
    }
    std::fclose(f);
    std::printf("wrote %zu frames to %s\n", frames_written, out.c_str());
    return 0;
  }
  std::vector<irbl::hal::CandumpRecord> ra, rb;
  std::vector<std::string> la, lb;
  if (*dump) {
    if (!read_log(a, ra, la)) return 1;
    for (const auto& r : ra) {
      std::printf("%08X %d%d%d %u", r.frame.id, r.frame.extended(), r.frame.remote(), r.frame.error(), r.frame.len);
      if (!r.frame.remote())
        for (std::size_t i = 0; i < r.frame.len; ++i) std::printf(" %02X", r.frame.data[i]);
      std::printf("\n");
    }
    return 0;
  }
  if (*cmp) {
    if (!read_log(a, ra, la) || !read_log(b, rb, lb)) return 1;
    const std::size_t n = ra.size() < rb.size() ? ra.size() : rb.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (!ra[i].frame.same_frame(rb[i].frame)) {
        std::printf("frame %zu differs\n", i);
        return 1;
      }
    }
    if (ra.size() != rb.size()) {
      std::printf("frame counts differ: %zu vs %zu\n", ra.size(), rb.size());
      return 1;
    }
    std::printf("identical: %zu frames\n", n);
    return 0;
  }
  if (*tel) {
    if (!read_log(a, ra, la)) return 1;
    dc::Reassembler rx;
    (void)rx.accept_type({dc::TransferKind::kMessage, dc::kEscStatusId, dc::kEscStatusSignature, dc::kEscStatusSize});
    std::vector<dc::EscStatus> last(static_cast<std::size_t>(motors));
    std::vector<std::uint64_t> count(static_cast<std::size_t>(motors), 0);
    for (const auto& r : ra) {
      if (rx.accept(r.frame, r.stamp_us * 1000) != dc::RxResult::kComplete) continue;
      dc::EscStatus st;
      if (dc::decode_esc_status(rx.transfer().payload, st) != dc::CodecError::kOk || st.esc_index >= motors) continue;
      last[st.esc_index] = st;
      ++count[st.esc_index];
    }
    for (int m = 0; m < motors; ++m) {
      const auto& s = last[static_cast<std::size_t>(m)];
      std::printf("motor %d: %llu Status, last rpm %d V %.2f A %.2f T %.1f K errors %u\n", m,
                  static_cast<unsigned long long>(count[static_cast<std::size_t>(m)]), s.rpm, static_cast<double>(s.voltage),
                  static_cast<double>(s.current), static_cast<double>(s.temperature), s.error_count);
    }
    std::printf("reassembler rejected %llu frames\n", static_cast<unsigned long long>(rx.rejected_total()));
    return 0;
  }
  return 0;
}
