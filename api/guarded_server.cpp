#include "guarded_server.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "core/input_error.hpp"

namespace deburr {

namespace {

using SteadyClock = std::chrono::steady_clock;

// How long a wait lasts at most before it looks whether the server stops,
// and how long a closing connection is drained at most.
constexpr auto kWaitSlice = std::chrono::milliseconds(100);
constexpr auto kDrainTime = std::chrono::seconds(1);

SteadyClock::time_point after(double seconds) {
  return SteadyClock::now() +
         std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(seconds));
}

// Waits until `sock` is ready for `events` (POLLIN or POLLOUT) or `deadline`
// passes or `stopping` turns true; whether it is ready.
bool wait_for(socket_t sock, short events, SteadyClock::time_point deadline,
              const std::atomic<socket_t>& listening) {
  while (listening != INVALID_SOCKET) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - SteadyClock::now());
    if (left.count() <= 0) return false;
    pollfd entry{sock, events, 0};
    const int ready = poll(&entry, 1, static_cast<int>(std::min(left, kWaitSlice).count()));
    if (ready > 0) return true;
    if (ready < 0 && errno != EINTR) return false;
  }
  return false;
}

// The text of one address of a socket (`peer`: the other end's), and its port.
void address_of(socket_t sock, bool peer, std::string& ip, int& port) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  auto* raw = reinterpret_cast<sockaddr*>(&address);
  ip.clear();
  port = 0;
  if ((peer ? getpeername(sock, raw, &length) : getsockname(sock, raw, &length)) != 0) return;
  char text[INET6_ADDRSTRLEN] = {};
  if (address.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&address);
    inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    port = ntohs(v4->sin_port);
  } else if (address.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&address);
    inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    port = ntohs(v6->sin6_port);
  }
  ip = text;
}

// A connection as httplib reads and writes it: reads must all arrive by one
// deadline (the request's), writes by another that starts with the first
// byte written (the answer's). Past a deadline every call fails, so httplib
// gives up on the request; once the request's deadline has passed nothing
// more is written, and the caller answers 408 itself.
class DeadlineStream : public httplib::Stream {
 public:
  DeadlineStream(socket_t sock, const ConnectionLimits& limits,
                 const std::atomic<socket_t>& listening)
      : sock_(sock),
        read_deadline_(after(limits.request_seconds)),
        response_seconds_(limits.response_seconds),
        listening_(listening) {}

  bool request_timed_out() const { return read_timed_out_; }

  bool is_readable() const override {
    return buffered_ < filled_ ||
           (!read_timed_out_ && wait_for(sock_, POLLIN, read_deadline_, listening_));
  }

  bool is_writable() const override {
    return !read_timed_out_ && wait_for(sock_, POLLOUT, write_deadline(), listening_);
  }

  ssize_t read(char* ptr, size_t size) override {
    if (buffered_ == filled_) {
      if (!wait_for(sock_, POLLIN, read_deadline_, listening_)) {
        read_timed_out_ = SteadyClock::now() >= read_deadline_;
        return -1;
      }
      const ssize_t got = recv(sock_, buffer_, sizeof buffer_, MSG_DONTWAIT);
      if (got <= 0) return got;
      buffered_ = 0;
      filled_ = static_cast<std::size_t>(got);
    }
    const std::size_t n = std::min(size, filled_ - buffered_);
    std::copy_n(buffer_ + buffered_, n, ptr);
    buffered_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    return send(sock_, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address_of(sock_, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address_of(sock_, false, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  SteadyClock::time_point write_deadline() const {
    if (!writing_since_) writing_since_ = after(response_seconds_);
    return *writing_since_;
  }

  socket_t sock_;
  SteadyClock::time_point read_deadline_;
  double response_seconds_;
  mutable std::optional<SteadyClock::time_point> writing_since_;
  const std::atomic<socket_t>& listening_;
  bool read_timed_out_ = false;
  char buffer_[4096];
  std::size_t buffered_ = 0, filled_ = 0;  // buffer_[buffered_, filled_) is not yet read
};

// A whole answer written without httplib, for a connection refused before or
// after it: one JSON object {"error": sentence}, as every other error.
void send_refusal(httplib::Stream& stream, int status, std::string_view reason,
                  const std::string& sentence) {
  const std::string body = nlohmann::json{{"error", sentence}}.dump();
  const std::string answer = fmt::format(
      "HTTP/1.1 {} {}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n"
      "Cache-Control: no-store\r\nConnection: close\r\n\r\n{}",
      status, reason, body.size(), body);
  for (std::size_t sent = 0; sent < answer.size();) {
    const ssize_t n = stream.write(answer.data() + sent, answer.size() - sent);
    if (n <= 0) return;
    sent += static_cast<std::size_t>(n);
  }
}

// Ends the connection once the client has read what was written: no more
// is sent, what the client still sends is read and dropped until it closes
// (or kDrainTime has passed), and only then is the socket closed. Closing a
// socket with unread data resets the connection, and the client might lose
// the answer.
void drain_and_close(socket_t sock, const std::atomic<socket_t>& listening) {
  shutdown(sock, SHUT_WR);
  const SteadyClock::time_point deadline = SteadyClock::now() + kDrainTime;
  char dropped[4096];
  while (wait_for(sock, POLLIN, deadline, listening) &&
         recv(sock, dropped, sizeof dropped, MSG_DONTWAIT) > 0) {
  }
  close(sock);
}

// What a request may ask of its answer, cut down to what costs little:
//   - compression with gzip, not brotli, which httplib runs at its slowest
//     setting, 20 times gzip's time (1.4 s against 0.07 s for 3,000
//     generations), so that a few clients asking for it took the cores;
//   - the whole answer, not byte ranges: httplib builds a part for each range
//     asked, and 16 clients asking for a thousand each took 2 GB.
void cheap_answers_only(httplib::Request& req) {
  const bool gzip = req.get_header_value("Accept-Encoding").find("gzip") != std::string::npos;
  req.headers.erase("Accept-Encoding");
  if (gzip) req.headers.emplace("Accept-Encoding", "gzip");
  req.headers.erase("Range");
  req.ranges.clear();
}

}  // namespace

void ConnectionLimits::validate() const {
  for (const auto& [name, seconds] : {std::pair{"--request-timeout", request_seconds},
                                      std::pair{"--response-timeout", response_seconds}}) {
    if (!(seconds > 0 && seconds <= 86400)) {
      throw InputError(
          fmt::format("{} is {}: use a number of seconds above 0, at most 86400", name, seconds));
    }
  }
  if (max_connections < 1 || max_connections > 4096) {
    throw InputError(
        fmt::format("--max-connections is {}: use 1 to 4096 connections", max_connections));
  }
  if (max_per_address < 1 || max_per_address > max_connections) {
    throw InputError(fmt::format("--max-per-address is {}: use 1 to --max-connections ({})",
                                 max_per_address, max_connections));
  }
}

GuardedServer::GuardedServer(const ConnectionLimits& limits) : limits_(limits) {
  limits_.validate();
  const auto threads = static_cast<std::size_t>(limits_.max_connections);
  new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  // httplib's default is SO_REUSEPORT, which lets a second server bind the
  // port this one listens on and take half its connections. SO_REUSEADDR
  // alone lets a restarted server bind at once and a second one fail.
  set_socket_options([](socket_t sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
}

int GuardedServer::bind(const std::string& host, int port) {
  const int bound = port == 0 ? bind_to_any_port(host) : (bind_to_port(host, port) ? port : -1);
  if (bound >= 0) ::listen(svr_sock_, SOMAXCONN);
  return bound;
}

void GuardedServer::stop_listening() {
  // The accept loop, and every wait on a connection, ends once the
  // listening socket is invalid (as httplib's stop() leaves it).
  const socket_t listening = svr_sock_.exchange(INVALID_SOCKET);
  if (listening == INVALID_SOCKET) return;
  shutdown(listening, SHUT_RDWR);
  close(listening);
}

bool GuardedServer::admit(const std::string& address) {
  const std::lock_guard lock(mutex_);
  int& open = open_by_address_[address];
  if (open >= limits_.max_per_address) return false;
  ++open;
  return true;
}

void GuardedServer::release(const std::string& address) {
  const std::lock_guard lock(mutex_);
  if (--open_by_address_[address] == 0) open_by_address_.erase(address);
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  DeadlineStream stream(sock, limits_, svr_sock_);
  std::string address;
  int port = 0;
  stream.get_remote_ip_and_port(address, port);
  if (!admit(address)) {
    send_refusal(stream, 503, "Service Unavailable",
                 fmt::format("{} has {} connections open already, the most one address may "
                             "have: wait for one to end",
                             address, limits_.max_per_address));
    drain_and_close(sock, svr_sock_);
    return true;
  }
  bool connection_closed = false;
  process_request(stream, true, connection_closed, cheap_answers_only);
  if (stream.request_timed_out()) {
    DeadlineStream late(sock, limits_, svr_sock_);
    send_refusal(late, 408, "Request Timeout",
                 fmt::format("the request did not arrive whole within {} s of the connection's "
                             "start",
                             limits_.request_seconds));
  }
  drain_and_close(sock, svr_sock_);
  release(address);
  return true;
}

}  // namespace deburr
