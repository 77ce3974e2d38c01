// irbl-selfcheck: runs the core's deterministic self-check (the preflight building block) and
// prints what it checked. Exit code 0 when every check passed.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "build_info.hpp"
#include "irbl/support/self_check.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"irbl-selfcheck: run the iRBL core self-check"};
  bool version = false;
  cli.add_flag("--version", version, "print build identity and capacities, then exit");
  CLI11_PARSE(cli, argc, argv);
  if (version) {
    std::fputs(irbl::app::build_info_text("irbl-selfcheck").c_str(), stdout);
    return 0;
  }
  const irbl::SelfCheckReport r = irbl::run_core_self_check();
  std::printf("core self-check: %u checks, %u failed%s%s\n", r.checks_run, r.checks_failed,
              r.ok() ? "" : ", first failure: ", r.ok() ? "" : r.first_failure);
  return r.ok() ? 0 : 1;
}
