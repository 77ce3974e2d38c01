// irbl-logconv: binary flight log -> CSV (stdout or --out FILE).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "build_info.hpp"
#include "flight_log_reader.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"irbl-logconv: convert an iRBL binary flight log to CSV"};
  std::string in, out;
  bool version = false;
  cli.add_flag("--version", version, "print build identity and exit");
  cli.add_option("log", in, "binary flight log (.bin)");
  cli.add_option("--out", out, "CSV file (default: stdout)");
  CLI11_PARSE(cli, argc, argv);
  if (version) {
    std::fputs(irbl::app::build_info_text("irbl-logconv").c_str(), stdout);
    return 0;
  }
  if (in.empty()) {
    std::fputs("irbl-logconv: a log file is required (see --help)\n", stderr);
    return 2;
  }
  irbl::app::FlightLog log;
  const std::string err = irbl::app::read_flight_log(in, log);
  if (!err.empty()) {
    std::fprintf(stderr, "irbl-logconv: %s\n", err.c_str());
    return 1;
  }
  std::FILE* f = out.empty() ? stdout : std::fopen(out.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "irbl-logconv: cannot write %s\n", out.c_str());
    return 1;
  }
  irbl::app::write_flight_log_csv(log, f);
  if (f != stdout) std::fclose(f);
  std::fprintf(stderr, "irbl-logconv: %zu records%s\n", log.records.size(),
               log.truncated ? " (file ended inside a record: partial record skipped)" : "");
  return 0;
}
