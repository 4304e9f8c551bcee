// How much of the HTTP server one connection, and one client address, may
// hold, and for how long (api/guarded_server.hpp enforces them).
#pragma once

namespace deburr {

inline constexpr int kMostConnections = 4096;
inline constexpr double kMostTimeoutSeconds = 86400;

struct ConnectionLimits {
  double request_seconds = 10;   // to receive a request, from the connection's start
  double response_seconds = 10;  // to send its answer, from the first byte sent
  int max_connections = 64;      // served at once; the ones beyond wait their turn
  int max_per_address = 32;      // at once from one client address; beyond: 503

  // InputError naming the bad limit, as the serve option that sets it:
  // times above 0 and at most kMostTimeoutSeconds, 1 to kMostConnections
  // connections, at most max_connections from one address.
  void validate() const;
};

}  // namespace deburr
