// irbl-logconv: binary flight log -> CSV (stdout or --out FILE; --kind NAME: one record kind with
// its field names as columns), or with --summary a JSON account of what the file holds (records,
// last seq and stamp, torn tail, corrupt records, gaps). --kinds lists the record kinds. Exit 0
// when the file is a flight log (damaged or not; the damage is printed on stderr), 1 when it is
// refused (not a log, another format, header cut short), 2 on a usage error.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "build_info.hpp"
#include "flight_log_reader.hpp"

namespace {

nlohmann::ordered_json summary(const irbl::app::FlightLog& log) {
  const irbl::app::FlightLogDamage& d = log.damage;
  nlohmann::ordered_json j;
  j["error"] = "none";
  j["records"] = log.records.size();
  j["last_seq"] = nullptr;
  j["first_stamp_ns"] = nullptr;
  j["max_stamp_ns"] = nullptr;  // the newest record, whichever channel it came from
  if (!log.records.empty()) {
    j["last_seq"] = log.records.back().seq;
    j["first_stamp_ns"] = log.records.front().record.stamp_ns;
    std::int64_t newest = log.records.front().record.stamp_ns;
    for (const auto& e : log.records) newest = std::max(newest, e.record.stamp_ns);
    j["max_stamp_ns"] = newest;
  }
  j["torn_tail_bytes"] = d.torn_tail_bytes;
  j["corrupt_spans"] = d.corrupt_spans;
  j["corrupt_records"] = d.corrupt_frames;
  j["skipped_bytes"] = d.skipped_bytes;
  j["missing_records"] = d.missing_frames;
  j["out_of_order"] = d.out_of_order;
  nlohmann::ordered_json gaps = nlohmann::ordered_json::array();
  for (const auto& g : d.gaps) gaps.push_back({{"first", g.first}, {"count", g.count}});
  j["gaps"] = gaps;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"irbl-logconv: convert an iRBL binary flight log to CSV"};
  std::string in, out;
  std::string kind;
  bool version = false, want_summary = false, list_kinds = false;
  cli.add_flag("--version", version, "print build identity and exit");
  cli.add_option("log", in, "binary flight log (.bin)");
  cli.add_option("--out", out, "CSV file (default: stdout)");
  cli.add_option("--kind", kind, "only the records of this kind, with its field names as columns (see --kinds)");
  cli.add_flag("--kinds", list_kinds, "list the record kinds and their fields (values[0..11]), and exit");
  cli.add_flag("--summary", want_summary, "print a JSON summary (records, torn tail, corrupt records, gaps) instead");
  CLI11_PARSE(cli, argc, argv);
  if (version) {
    std::fputs(irbl::app::build_info_text("irbl-logconv").c_str(), stdout);
    return 0;
  }
  if (list_kinds) {
    for (const irbl::app::LogKindInfo& k : irbl::app::kLogKinds) {
      std::printf("%u %.*s:", static_cast<unsigned>(k.kind), static_cast<int>(k.name.size()), k.name.data());
      for (std::size_t i = 0; i < irbl::app::log_field_count(k); ++i) std::printf(" %s", k.fields[i]);
      std::fputc('\n', stdout);
    }
    return 0;
  }
  const irbl::app::LogKindInfo* only = kind.empty() ? nullptr : irbl::app::find_log_kind(std::string_view(kind));
  if (!kind.empty() && !only) {
    std::fprintf(stderr, "irbl-logconv: no record kind '%s' (see --kinds)\n", kind.c_str());
    return 2;
  }
  if (in.empty()) {
    std::fputs("irbl-logconv: a log file is required (see --help)\n", stderr);
    return 2;
  }
  irbl::app::FlightLog log;
  const irbl::app::FlightLogStatus st = irbl::app::read_flight_log(in, log);
  if (!st.ok()) {
    std::fprintf(stderr, "irbl-logconv: %s\n", st.message.c_str());
    if (want_summary) {
      const nlohmann::ordered_json j = {{"error", irbl::app::to_string(st.error)}, {"message", st.message}};
      std::printf("%s\n", j.dump().c_str());
    }
    return 1;
  }
  std::FILE* f = out.empty() ? stdout : std::fopen(out.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "irbl-logconv: cannot write %s\n", out.c_str());
    return 1;
  }
  if (want_summary) {
    std::fprintf(f, "%s\n", summary(log).dump(2).c_str());
  } else {
    irbl::app::write_flight_log_csv(log, f, only);
  }
  if (f != stdout) std::fclose(f);
  std::fprintf(stderr, "irbl-logconv: %s\n", irbl::app::describe_flight_log(log).c_str());
  return 0;
}
