#pragma once
// Build identity of this binary: git revision, build type, target, compiler and the compile-time
// capacities. Printed by --version and at the head of every flight log and timing report.
#include <string>

namespace irbl::app {

struct BuildInfo {
  const char* git_revision;
  const char* build_type;
  const char* target_arch;
  const char* compiler;
  const char* version;
};

const BuildInfo& build_info();
/// Multi-line, human-readable block (build identity + capacities).
std::string build_info_text(const char* program);
/// One line for the head of a generated report: "Commit <revision>, <YYYY-MM-DD> (UTC)."
std::string provenance_line();

}  // namespace irbl::app
