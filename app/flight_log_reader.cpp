#include "flight_log_reader.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <iterator>
#include <utility>

namespace irbl::app {

namespace {

constexpr std::size_t kFrame = sizeof(hal::LogFrame);

// Reads a host-order u32 at `at`; false when the bytes end first.
bool read_u32(std::span<const std::uint8_t> b, std::size_t at, std::uint32_t& v) {
  if (b.size() < at || b.size() - at < sizeof v) return false;
  std::memcpy(&v, b.data() + at, sizeof v);
  return true;
}

FlightLogStatus fail(FlightLogError e, std::string why) { return {e, std::move(why)}; }

// A good frame starts at `at`: sync word and CRC hold (the caller checked kFrame bytes remain).
bool frame_ok(std::span<const std::uint8_t> b, std::size_t at) {
  const std::uint8_t* p = b.data() + at;
  if (std::memcmp(p, hal::kFlightLogFrameSync, sizeof hal::kFlightLogFrameSync) != 0) return false;
  std::uint32_t crc = 0;
  std::memcpy(&crc, p + offsetof(hal::LogFrame, crc), sizeof crc);
  return crc == hal::log_frame_crc(p);
}

// The first offset after `from` where a sync word starts with a whole frame's bytes left; b.size()
// when there is none.
std::size_t next_sync(std::span<const std::uint8_t> b, std::size_t from) {
  while (from < b.size() && b.size() - from >= kFrame) {
    const void* hit = std::memchr(b.data() + from, hal::kFlightLogFrameSync[0], b.size() - from - kFrame + 1);
    if (!hit) break;
    const auto at = static_cast<std::size_t>(static_cast<const std::uint8_t*>(hit) - b.data());
    if (std::memcmp(b.data() + at, hal::kFlightLogFrameSync, sizeof hal::kFlightLogFrameSync) == 0) return at;
    from = at + 1;
  }
  return b.size();
}

// Header: on success `at` is where the first frame starts.
FlightLogStatus parse_header(std::span<const std::uint8_t> b, std::string& text, std::size_t& at) {
  const auto truncated = [&b] {
    return fail(FlightLogError::kTruncatedHeader, "truncated header (file of " + std::to_string(b.size()) + " bytes)");
  };
  const auto bad_magic = [] { return fail(FlightLogError::kBadMagic, "not an iRBL flight log (bad magic)"); };
  // A prefix of the magic is a header cut short (a crash right after the file was created).
  const std::size_t family = std::min(b.size(), hal::kFlightLogFamilyLen);
  if (family > 0 && std::memcmp(b.data(), hal::kFlightLogMagic, family) != 0) return bad_magic();
  if (b.size() < sizeof hal::kFlightLogMagic) return truncated();
  const auto version = static_cast<char>(b[hal::kFlightLogFamilyLen]);
  const char ours = hal::kFlightLogMagic[hal::kFlightLogFamilyLen];
  if (version != ours) {
    if (version < '0' || version > '9') return bad_magic();
    return fail(FlightLogError::kUnsupportedFormat, std::string("flight log format ") + version +
                                                        ", this reader reads format " + ours +
                                                        " (convert it with the irbl-logconv of its build)");
  }
  at = sizeof hal::kFlightLogMagic;
  std::uint32_t tlen = 0;
  if (!read_u32(b, at, tlen)) return truncated();
  if (tlen > hal::kMaxFlightLogHeaderText) {
    return fail(FlightLogError::kBadHeaderLength, "bad header length " + std::to_string(tlen));
  }
  at += sizeof tlen;
  if (b.size() - at < tlen) return truncated();
  const std::size_t text_at = at;
  at += tlen;
  std::uint32_t frame_size = 0, crc = 0;
  if (!read_u32(b, at, frame_size)) return truncated();
  if (!read_u32(b, at + sizeof frame_size, crc)) return truncated();
  if (crc != crc32(b.data(), at + sizeof frame_size)) {
    return fail(FlightLogError::kBadHeaderCrc, "header CRC mismatch (damaged header)");
  }
  if (frame_size != kFrame) {
    return fail(FlightLogError::kFrameSizeMismatch, "record size " + std::to_string(frame_size) +
                                                        " does not match this build (" + std::to_string(kFrame) + ")");
  }
  at += sizeof frame_size + sizeof crc;
  text.assign(reinterpret_cast<const char*>(b.data() + text_at), tlen);
  return {};
}

// Adds a good frame's sequence number to the gap bookkeeping.
void note_seq(FlightLogDamage& d, const std::vector<FlightLogEntry>& before, std::uint64_t seq) {
  if (before.empty()) {
    if (seq > 0) d.gaps.push_back({0, seq});
    return;
  }
  const std::uint64_t last = before.back().seq;
  if (seq <= last) {
    ++d.out_of_order;
  } else if (seq - last > 1) {
    d.gaps.push_back({last + 1, seq - last - 1});
  }
}

}  // namespace

const char* to_string(FlightLogError e) {
  switch (e) {
    case FlightLogError::kNone: return "none";
    case FlightLogError::kCannotOpen: return "cannot_open";
    case FlightLogError::kReadError: return "read_error";
    case FlightLogError::kBadMagic: return "bad_magic";
    case FlightLogError::kUnsupportedFormat: return "unsupported_format";
    case FlightLogError::kTruncatedHeader: return "truncated_header";
    case FlightLogError::kBadHeaderLength: return "bad_header_length";
    case FlightLogError::kBadHeaderCrc: return "bad_header_crc";
    case FlightLogError::kFrameSizeMismatch: return "frame_size_mismatch";
  }
  return "unknown";
}

FlightLogStatus parse_flight_log(std::span<const std::uint8_t> b, FlightLog& out) {
  FlightLog log;
  std::size_t at = 0;
  if (FlightLogStatus st = parse_header(b, log.header, at); !st.ok()) return st;
  FlightLogDamage& d = log.damage;
  log.records.reserve((b.size() - at) / kFrame);
  std::size_t span_start = b.size();  // b.size(): no damaged span open
  while (b.size() - at >= kFrame) {
    if (frame_ok(b, at)) {
      if (span_start != b.size()) {
        const std::size_t len = at - span_start;
        ++d.corrupt_spans;
        d.corrupt_frames += (len + kFrame - 1) / kFrame;
        d.skipped_bytes += len;
        span_start = b.size();
      }
      FlightLogEntry e;
      std::memcpy(&e.seq, b.data() + at + offsetof(hal::LogFrame, seq), sizeof e.seq);
      std::memcpy(&e.record, b.data() + at + offsetof(hal::LogFrame, record), sizeof e.record);
      note_seq(d, log.records, e.seq);
      log.records.push_back(e);
      at += kFrame;
    } else {
      if (span_start == b.size()) span_start = at;
      at = next_sync(b, at + 1);
    }
  }
  // The end: a partial frame after the last good one, or a damaged run reaching the end.
  const std::size_t tail_start = span_start != b.size() ? span_start : at;
  const std::size_t tail = b.size() - tail_start;
  if (tail >= kFrame) {
    ++d.corrupt_spans;
    d.corrupt_frames += tail / kFrame;
    d.skipped_bytes += tail - tail % kFrame;
  }
  d.torn_tail_bytes = static_cast<std::uint32_t>(tail % kFrame);
  for (const FlightLogGap& g : d.gaps) d.missing_frames += g.count;
  out = std::move(log);
  return {};
}

FlightLogStatus read_flight_log(const std::string& path, FlightLog& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return fail(FlightLogError::kCannotOpen, path + ": cannot open");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) return fail(FlightLogError::kReadError, path + ": read error");
  FlightLogStatus st = parse_flight_log(bytes, out);
  if (!st.ok()) st.message = path + ": " + st.message;
  return st;
}

void write_flight_log_csv(const FlightLog& log, std::FILE* out, const LogKindInfo* only) {
  if (only) {
    const std::size_t n = log_field_count(*only);
    std::fputs("log_seq,stamp_ns,robot,seq", out);
    for (std::size_t i = 0; i < n; ++i) std::fprintf(out, ",%s", only->fields[i]);
    std::fputc('\n', out);
    for (const FlightLogEntry& e : log.records) {
      const hal::LogRecord& r = e.record;
      if (r.kind != static_cast<std::uint16_t>(only->kind)) continue;
      std::fprintf(out, "%" PRIu64 ",%" PRId64 ",%u,%u", e.seq, r.stamp_ns, r.robot, r.seq);
      for (std::size_t i = 0; i < n; ++i) std::fprintf(out, ",%.9g", r.values[i]);
      std::fputc('\n', out);
    }
    return;
  }
  std::fputs("log_seq,stamp_ns,kind,robot,seq", out);
  for (std::size_t i = 0; i < kLogValueCount; ++i) std::fprintf(out, ",v%zu", i);
  std::fputc('\n', out);
  for (const FlightLogEntry& e : log.records) {
    const hal::LogRecord& r = e.record;
    std::fprintf(out, "%" PRIu64 ",%" PRId64 ",%u,%u,%u", e.seq, r.stamp_ns, r.kind, r.robot, r.seq);
    for (double v : r.values) std::fprintf(out, ",%.9g", v);
    std::fputc('\n', out);
  }
}

std::string describe_flight_log(const FlightLog& log) {
  const auto count = [](std::uint64_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  const FlightLogDamage& d = log.damage;
  std::string s = count(log.records.size(), "record", "records");
  if (const auto last = log.last_seq()) s += ", last seq " + std::to_string(*last);
  if (d.clean()) return s + ", intact";
  if (d.torn_tail_bytes > 0) s += ", torn tail of " + count(d.torn_tail_bytes, "byte", "bytes") + " (partial record skipped)";
  if (d.corrupt_spans > 0) {
    s += ", " + count(d.corrupt_frames, "corrupt record", "corrupt records") + " skipped (" +
         count(d.skipped_bytes, "byte", "bytes") + " in " + count(d.corrupt_spans, "run", "runs") + ")";
  }
  if (!d.gaps.empty()) {
    s += ", " + count(d.missing_frames, "record", "records") + " missing in " + count(d.gaps.size(), "gap", "gaps");
  }
  if (d.out_of_order > 0) s += ", " + std::to_string(d.out_of_order) + " out of order";
  return s;
}

}  // namespace irbl::app
