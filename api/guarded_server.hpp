// An HTTP server that a few slow or greedy clients cannot take over.
//
// cpp-httplib gives each connection a thread of a fixed pool and restarts
// its read timeout with every byte, so eight clients that each send a header
// line every two seconds held every thread for as long as they liked.
// GuardedServer keeps httplib's parsing, routing and responses and changes
// how a connection is served:
//   - one request per connection (the answer says "Connection: close"), so
//     an idle keep-alive connection holds no thread;
//   - a total deadline for receiving the request, head and body, counted
//     from the connection's start, and another for sending the answer: a
//     client that takes longer gets 408 and is closed;
//   - at most `max_per_address` connections at once from one address (503
//     beyond), and a pool of `max_connections` threads, so that one address
//     can hold at most part of the pool;
//   - answers are compressed with gzip at most, never with brotli, which
//     httplib runs at its slowest setting, and always sent whole: a request
//     for byte ranges gets the whole answer;
//   - a burst of new connections waits in a full-size listen backlog;
//   - the port is bound with SO_REUSEADDR only, so that a second server on
//     the same port fails to start instead of sharing it;
//   - the connection is closed only once the client has read the answer:
//     a body left unread (a refused upload) is drained for a moment first,
//     so that the client sees the refusal rather than a reset.
// docs/SERVICE.md says what this withstands and when a reverse proxy is needed.
#pragma once

#include <map>
#include <mutex>
#include <string>

#include "api/connection_limits.hpp"
#include "api/httplib.hpp"

namespace deburr {

class GuardedServer : public httplib::Server {
 public:
  explicit GuardedServer(const ConnectionLimits& limits);

  // Binds to `host` and `port` (0: any free port) and listens with the
  // system's largest backlog (httplib's 5 made a burst of connections wait
  // a second for the kernel to retry); the port, or -1 if it cannot be bound.
  int bind(const std::string& host, int port);

  // Stops listen_after_bind() from any thread, or makes it return at once
  // when it has not begun: httplib's stop() does nothing before its accept
  // loop runs, so a stop asked for just before (a signal as the server
  // started) was lost and the server never stopped.
  void stop_listening();

 private:
  // Called by httplib's accept loop, on a thread of the pool, for each
  // accepted connection.
  bool process_and_close_socket(socket_t sock) override;

  // Counts a connection from `address`; false (not counted) when that
  // address has max_per_address open already.
  bool admit(const std::string& address);
  void release(const std::string& address);

  ConnectionLimits limits_;
  std::mutex mutex_;
  std::map<std::string, int> open_by_address_;
};

}  // namespace deburr
