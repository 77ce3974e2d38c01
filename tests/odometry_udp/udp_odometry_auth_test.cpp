// The key file (hal/linux key_file.hpp) and UdpOdometrySource with a key, on loopback: a key file
// others could read or swap, or of the wrong length, refuses the start with a typed error; with a
// good key only signed messages with a rising counter reach the stream checks, the rest are
// dropped and counted by reason (unsigned, bad_mac, replay, truncated), and poll() allocates
// nothing while it does so.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "irbl/hal/linux/key_file.hpp"
#include "irbl/hal/linux/udp_odometry_source.hpp"
#include "irbl/hal/odometry_udp/odometry_auth.hpp"

namespace odo = irbl::hal::odometry_udp;
using irbl::hal::linux_backend::KeyFileError;
using irbl::hal::linux_backend::read_key_file;
using irbl::hal::linux_backend::UdpOdometryConfig;
using irbl::hal::linux_backend::UdpOdometrySource;
using odo::AuthVerdict;

namespace {

struct FakeClock final : irbl::hal::Clock {
  std::int64_t t = 5'000'000'000;
  [[nodiscard]] std::int64_t now_ns() const override { return t; }
};

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/irbl_key_test_XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    path_ = d ? d : "";
  }
  ~TempDir() {
    if (!path_.empty()) (void)std::system(("rm -rf '" + path_ + "'").c_str());
  }
  [[nodiscard]] std::string file(const std::string& name, std::size_t bytes, mode_t mode) const {
    const std::string p = path_ + "/" + name;
    std::ofstream f(p, std::ios::binary);
    for (std::size_t i = 0; i < bytes; ++i) f.put(static_cast<char>(0xA0 + i));
    f.close();
    ::chmod(p.c_str(), mode);
    return p;
  }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

odo::OdometryKey test_key() {  // what TempDir::file writes: 0xA0, 0xA1, ...
  odo::OdometryKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<std::uint8_t>(0xA0 + i);
  return k;
}

odo::OdometryMessage msg(std::uint32_t seq, std::int64_t stamp, double x) {
  odo::OdometryMessage m;
  m.sequence = seq;
  m.stamp_ns = stamp;
  m.position = {x, 2.0, 1.5};
  return m;
}

class Sender {
 public:
  explicit Sender(int port) {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    dst_.sin_family = AF_INET;
    dst_.sin_port = htons(static_cast<std::uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &dst_.sin_addr);
  }
  ~Sender() { close(fd_); }
  void raw(std::span<const std::uint8_t> b) {
    ASSERT_EQ(sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&dst_), sizeof dst_),
              static_cast<ssize_t>(b.size()));
  }
  std::vector<std::uint8_t> signed_msg(const odo::OdometryMessage& m, std::uint64_t counter,
                                       const odo::OdometryKey& key = test_key()) {
    std::vector<std::uint8_t> b(odo::kSignedMessageSize);
    odo::encode_signed(m, counter, key, std::span<std::uint8_t, odo::kSignedMessageSize>(b.data(), b.size()));
    raw(b);
    return b;
  }
  void unsigned_msg(const odo::OdometryMessage& m) {
    std::vector<std::uint8_t> b(odo::kMessageSize);
    odo::encode(m, std::span<std::uint8_t, odo::kMessageSize>(b.data(), b.size()));
    raw(b);
  }

 private:
  int fd_;
  sockaddr_in dst_{};
};

}  // namespace

TEST(KeyFile, TypedRefusals) {
  TempDir dir;
  ASSERT_FALSE(dir.path().empty());
  std::array<std::uint8_t, odo::kKeySize> key{};
  std::string detail;
  EXPECT_EQ(read_key_file(dir.file("good", 32, 0600), key, &detail), KeyFileError::kOk) << detail;
  EXPECT_EQ(key[0], 0xA0);
  EXPECT_EQ(key[31], 0xBF);
  EXPECT_EQ(read_key_file(dir.file("ro", 32, 0400), key), KeyFileError::kOk);
  EXPECT_EQ(read_key_file(dir.file("group_read", 32, 0640), key, &detail), KeyFileError::kPermissions);
  EXPECT_EQ(detail, "mode 0640");
  EXPECT_EQ(key[0], 0) << "a refused key is zeroed";
  EXPECT_EQ(read_key_file(dir.file("other_read", 32, 0604), key), KeyFileError::kPermissions);
  EXPECT_EQ(read_key_file(dir.file("group_write", 32, 0620), key), KeyFileError::kPermissions);
  EXPECT_EQ(read_key_file(dir.file("short", 31, 0600), key, &detail), KeyFileError::kWrongLength);
  EXPECT_EQ(detail, "31 bytes, want 32");
  EXPECT_EQ(read_key_file(dir.file("long", 33, 0600), key), KeyFileError::kWrongLength);
  EXPECT_EQ(read_key_file(dir.file("newline", 65, 0600), key), KeyFileError::kWrongLength);  // hex text + \n
  EXPECT_EQ(read_key_file(dir.file("empty", 0, 0600), key), KeyFileError::kWrongLength);
  EXPECT_EQ(read_key_file(dir.path() + "/missing", key), KeyFileError::kCannotOpen);
  EXPECT_EQ(read_key_file(dir.path(), key, &detail), KeyFileError::kNotRegular);
  const std::string link = dir.path() + "/link";
  ASSERT_EQ(::symlink((dir.path() + "/good").c_str(), link.c_str()), 0);
  EXPECT_EQ(read_key_file(link, key, &detail), KeyFileError::kNotRegular);
  EXPECT_EQ(detail, "a symbolic link");
  const std::string fifo = dir.path() + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(read_key_file(fifo, key), KeyFileError::kNotRegular);  // and does not block
  EXPECT_EQ(read_key_file("/dev/null", key), KeyFileError::kNotRegular);
}

TEST(UdpOdometryAuth, BadKeyFileRefusesTheStart) {
  TempDir dir;
  FakeClock clock;
  for (const auto& [file, want] : {std::pair{dir.file("k644", 32, 0644), KeyFileError::kPermissions},
                                   std::pair{dir.file("k16", 16, 0600), KeyFileError::kWrongLength},
                                   std::pair{dir.path(), KeyFileError::kNotRegular},
                                   std::pair{dir.path() + "/none", KeyFileError::kCannotOpen}}) {
    UdpOdometryConfig cfg;
    cfg.port = 0;
    cfg.key_file = file;
    UdpOdometrySource src(cfg, clock);
    EXPECT_EQ(src.key_error(), want) << file;
    EXPECT_NE(src.open_error().find("key file " + file), std::string::npos) << src.open_error();
    EXPECT_EQ(src.bound_port(), 0) << "no socket without a usable key";
    EXPECT_FALSE(src.authenticated());
    irbl::hal::OdometrySample s;
    EXPECT_FALSE(src.poll(s));
  }
}

TEST(UdpOdometryAuth, OnlySignedRisingMessagesAreTaken) {
  TempDir dir;
  FakeClock clock;
  UdpOdometryConfig cfg;
  cfg.port = 0;
  cfg.key_file = dir.file("key", 32, 0600);
  UdpOdometrySource src(cfg, clock);
  ASSERT_EQ(src.open_error(), "");
  ASSERT_TRUE(src.authenticated());
  Sender tx(src.bound_port());
  irbl::hal::OdometrySample s;

  const auto first = tx.signed_msg(msg(1, clock.t, 0.5), 1000);
  usleep(20000);
  ASSERT_TRUE(src.poll(s));
  EXPECT_DOUBLE_EQ(s.position.x(), 0.5);

  clock.t += 10'000'000;
  tx.unsigned_msg(msg(2, clock.t, 0.51));                  // unsigned: dropped
  odo::OdometryKey wrong = test_key();
  wrong.bytes[0] ^= 0xff;
  tx.signed_msg(msg(2, clock.t, 0.51), 1001, wrong);       // another key
  auto flipped = tx.signed_msg(msg(2, clock.t, 0.51), 1001);
  (void)src.poll(s);  // that one is taken: counter 1001
  flipped[30] ^= 0x01;
  tx.raw(flipped);                                         // a byte changed
  tx.raw(first);                                           // replay
  tx.signed_msg(msg(3, clock.t, 0.52), 999);               // older counter
  tx.raw(std::span<const std::uint8_t>(first.data(), 150));  // truncated
  tx.raw(std::span<const std::uint8_t>(first.data(), 3));
  usleep(20000);
  EXPECT_FALSE(src.poll(s));
  const auto& c = src.counters();
  EXPECT_EQ(c.auth_count(AuthVerdict::kOk), 2u);
  EXPECT_EQ(c.auth_count(AuthVerdict::kUnsigned), 1u);
  EXPECT_EQ(c.auth_count(AuthVerdict::kBadMac), 2u);
  EXPECT_EQ(c.auth_count(AuthVerdict::kReplay), 2u);
  EXPECT_EQ(c.auth_count(AuthVerdict::kTruncated), 2u);
  EXPECT_EQ(c.datagrams, 9u);
  // None of the refused ones reached the stream checks: no fault, nothing malformed.
  EXPECT_EQ(src.stream().accepted(), 2u);
  EXPECT_EQ(src.stream().count(odo::OdometryFault::kMalformed), 0u);
  EXPECT_EQ(src.fault(), odo::OdometryFault::kNone);

  clock.t += 10'000'000;
  tx.signed_msg(msg(4, clock.t, 0.53), 5000);
  usleep(20000);
  ASSERT_TRUE(src.poll(s));
  EXPECT_DOUBLE_EQ(s.position.x(), 0.53);
}

TEST(UdpOdometryAuth, SignedMessagesWithoutAKeyAreTakenUnchecked) {
  FakeClock clock;
  UdpOdometryConfig cfg;
  cfg.port = 0;
  UdpOdometrySource src(cfg, clock);
  ASSERT_EQ(src.open_error(), "");
  EXPECT_FALSE(src.authenticated());
  Sender tx(src.bound_port());
  tx.signed_msg(msg(1, clock.t, 0.5), 7);
  usleep(20000);
  irbl::hal::OdometrySample s;
  ASSERT_TRUE(src.poll(s));
  EXPECT_EQ(src.counters().signed_unchecked, 1u);
}

TEST(UdpOdometryAuth, PollDoesNotAllocate) {
  TempDir dir;
  FakeClock clock;
  UdpOdometryConfig cfg;
  cfg.port = 0;
  cfg.key_file = dir.file("key", 32, 0600);
  UdpOdometrySource src(cfg, clock);
  ASSERT_EQ(src.open_error(), "");
  Sender tx(src.bound_port());
  irbl::hal::OdometrySample s;
  std::uint64_t counter = 1;
  for (std::uint32_t i = 1; i <= 20; ++i) {
    clock.t += 10'000'000;
    tx.signed_msg(msg(i, clock.t, 0.01 * i), counter++);
    if (i % 5 == 0) tx.unsigned_msg(msg(i, clock.t, 0.0));
    if (i % 7 == 0) tx.signed_msg(msg(i, clock.t, 0.0), 1);  // replay
    usleep(2000);
    IRBL_EXPECT_NO_HEAP_ALLOC((void)src.poll(s));
  }
  usleep(20000);
  IRBL_EXPECT_NO_HEAP_ALLOC((void)src.poll(s));
  EXPECT_EQ(src.counters().auth_count(AuthVerdict::kOk), 20u);
  EXPECT_EQ(src.counters().auth_count(AuthVerdict::kUnsigned), 4u);
  EXPECT_EQ(src.counters().auth_count(AuthVerdict::kReplay), 2u);
}
