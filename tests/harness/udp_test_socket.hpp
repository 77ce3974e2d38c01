#pragma once
// UDP sockets for tests that play a sender on loopback (or inside a PrivateNetns): one bound to
// ip:port (host order), and a send that must go out whole.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cstdint>
#include <span>

namespace irbl::test {

inline int udp_at(std::uint32_t ip, std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(ip);
  EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << std::hex << ip << std::dec << ":" << port;
  return fd;
}

inline void send_to(int fd, std::uint32_t ip, std::uint16_t port, std::span<const std::uint8_t> b) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(ip);
  ASSERT_EQ(::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
            static_cast<ssize_t>(b.size()));
}

}  // namespace irbl::test
