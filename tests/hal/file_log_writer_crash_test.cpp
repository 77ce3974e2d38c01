// kill -9 of a process that logs at 1 kHz, at random moments: the file it leaves holds every
// record the writer drained (consecutive sequence numbers, no damaged frame), at most a torn tail
// shorter than a frame, and its last record is at most 100 ms older than the kill. Stamps and the
// kill time are both CLOCK_MONOTONIC.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <thread>

#include "flight_log_reader.hpp"
#include "irbl/hal/linux/file_log_writer.hpp"

namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

[[noreturn]] void log_forever(const std::string& path) {
  irbl::hal::linux_backend::FileLogWriter w;
  if (!w.open(path, "crash test").empty()) _exit(3);
  irbl::hal::linux_backend::FileLogWriter::Channel* ch = w.add_channel();
  w.start();
  for (std::uint32_t i = 0;; ++i) {
    irbl::hal::LogRecord r;
    r.stamp_ns = monotonic_ns();
    r.seq = i;
    r.values[0] = i;
    if (!ch->write(r)) _exit(4);  // a dropped record would make the test's oracle wrong
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

TEST(FileLogWriterCrash, KillNineLosesAtMostTheLast100ms) {
  const std::string path = (std::filesystem::temp_directory_path() / "irbl_log_crash.bin").string();
  std::mt19937 rng(11);
  double worst_ms = 0;
  for (int trial = 0; trial < 8; ++trial) {
    std::filesystem::remove(path);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) log_forever(path);
    // Wait for the first drained record, then a random moment (not aligned to the drain period).
    const std::size_t first = irbl::hal::encode_flight_log_header("crash test").size() + sizeof(irbl::hal::LogFrame);
    const std::int64_t t0 = monotonic_ns();
    std::error_code ec;
    while (std::filesystem::file_size(path, ec) < first && monotonic_ns() - t0 < 5'000'000'000) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(20'000 + rng() % 400'000));
    const std::int64_t t_kill = monotonic_ns();
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child ended on its own: " << status;

    irbl::app::FlightLog log;
    const irbl::app::FlightLogStatus st = irbl::app::read_flight_log(path, log);
    ASSERT_TRUE(st.ok()) << st.message;
    ASSERT_FALSE(log.records.empty());
    for (std::size_t i = 0; i < log.records.size(); ++i) {
      ASSERT_EQ(log.records[i].seq, i);
      ASSERT_EQ(log.records[i].record.seq, i);  // one producer: its count is the writer's
    }
    EXPECT_EQ(log.damage.corrupt_spans, 0u);
    EXPECT_TRUE(log.damage.gaps.empty());
    EXPECT_LT(log.damage.torn_tail_bytes, sizeof(irbl::hal::LogFrame));
    const std::int64_t last = log.records.back().record.stamp_ns;
    EXPECT_LE(last, t_kill + 5'000'000) << "a record stamped after the kill: not the same clock";
    const double loss_ms = 1e-6 * static_cast<double>(t_kill - last);
    worst_ms = std::max(worst_ms, loss_ms);
    std::printf("trial %d: %zu records, torn tail %u bytes, last record %.1f ms before the kill\n", trial,
                log.records.size(), log.damage.torn_tail_bytes, loss_ms);
    EXPECT_LE(loss_ms, 100.0) << "trial " << trial;
  }
  std::printf("worst loss %.1f ms\n", worst_ms);
  std::filesystem::remove(path);
}

}  // namespace
