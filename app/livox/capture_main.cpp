// irbl-capture --iface IF --out FILE.pcap [--duration S] [--count N] [--filter BPF]
// Records the MID-360's UDP traffic (default filter: the point, IMU, push and control ports of
// fact sheet A1) with libpcap, nanosecond stamps, into a pcap the replay and tcpreplay read.
#include <pcap/pcap.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>

namespace {
volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Record Livox MID-360 UDP traffic into a pcap"};
  std::string iface, out, filter = "udp and (portrange 56000-56501)";
  double duration = 0;
  long count = 0;
  app.add_option("--iface", iface, "network interface")->required();
  app.add_option("--out", out, "output pcap")->required();
  app.add_option("--duration", duration, "seconds (0 = until Ctrl-C)");
  app.add_option("--count", count, "stop after N packets (0 = no limit)");
  app.add_option("--filter", filter, "BPF filter");
  CLI11_PARSE(app, argc, argv);
  char err[PCAP_ERRBUF_SIZE] = {0};
  pcap_t* p = pcap_create(iface.c_str(), err);
  if (p == nullptr) {
    std::fprintf(stderr, "irbl-capture: %s\n", err);
    return 1;
  }
  pcap_set_snaplen(p, 65535);
  pcap_set_promisc(p, 1);
  pcap_set_timeout(p, 50);
  pcap_set_buffer_size(p, 16 << 20);
  (void)pcap_set_tstamp_precision(p, PCAP_TSTAMP_PRECISION_NANO);
  if (pcap_activate(p) < 0) {
    std::fprintf(stderr, "irbl-capture: %s: %s\n", iface.c_str(), pcap_geterr(p));
    pcap_close(p);
    return 1;
  }
  bpf_program prog{};
  if (pcap_compile(p, &prog, filter.c_str(), 1, PCAP_NETMASK_UNKNOWN) != 0 || pcap_setfilter(p, &prog) != 0) {
    std::fprintf(stderr, "irbl-capture: filter '%s': %s\n", filter.c_str(), pcap_geterr(p));
    pcap_close(p);
    return 1;
  }
  pcap_freecode(&prog);
  pcap_dumper_t* d = pcap_dump_open(p, out.c_str());
  if (d == nullptr) {
    std::fprintf(stderr, "irbl-capture: %s\n", pcap_geterr(p));
    pcap_close(p);
    return 1;
  }
  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  const std::time_t t0 = std::time(nullptr);
  long n = 0;
  while (!g_stop && (count == 0 || n < count) && (duration <= 0 || std::difftime(std::time(nullptr), t0) < duration)) {
    pcap_pkthdr* h = nullptr;
    const u_char* data = nullptr;
    const int r = pcap_next_ex(p, &h, &data);
    if (r == 1) {
      pcap_dump(reinterpret_cast<u_char*>(d), h, data);
      ++n;
    } else if (r < 0) {
      std::fprintf(stderr, "irbl-capture: %s\n", pcap_geterr(p));
      break;
    }
  }
  pcap_stat st{};
  (void)pcap_stats(p, &st);
  pcap_dump_close(d);
  pcap_close(p);
  std::printf("%s: %ld packets (kernel dropped %u)\n", out.c_str(), n, st.ps_drop);
  return 0;
}
