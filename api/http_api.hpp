// The HTTP API of a results database and the dashboard it serves: read-only
// JSON endpoints that mirror the query commands, and write endpoints (submit
// a job, cancel one) behind a bearer token. docs/SERVICE.md is the reference.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "api/access_token.hpp"
#include "api/connection_limits.hpp"
#include "storage/clock.hpp"

namespace deburr {

struct ApiSettings {
  std::string db_path;
  // The write endpoints' bearer token; none: they are refused (403). Also
  // set by HttpApi::take_writes_with().
  std::optional<std::string> token;
  std::string token_file;  // where the token is, for the error that asks for it
  std::size_t max_body_bytes = 1 << 20;
  ConnectionLimits connections;
  // Where Debian's libjs-dygraphs installed the charting library.
  std::string dygraphs_dir = "/usr/share/javascript/dygraphs";
  // What the job endpoints' times and leases go by (never null).
  const Clock* clock = &system_clock();
};

class HttpApi {
 public:
  explicit HttpApi(ApiSettings settings);
  ~HttpApi();
  HttpApi(const HttpApi&) = delete;
  HttpApi& operator=(const HttpApi&) = delete;

  // Binds to `host` and `port` (0: any free port); returns the port.
  // InputError when the address cannot be bound.
  int bind(const std::string& host, int port);

  // From now on, writes need `token` as their bearer token (before serve();
  // without it, writes are refused with 403).
  void take_writes_with(const std::string& token);

  // Serves requests, each on a thread of a pool, until stop().
  void serve();

  // Stops serve() from another thread (a signal watcher); called before
  // serve() has begun, it makes serve() return at once.
  void stop();

 private:
  struct Routes;
  std::unique_ptr<Routes> routes_;
};

// Whether a server takes writes: with the token of its token file, or none
// (`deburr serve --no-token`), when they are refused with 403.
enum class Writes { with_token, refused };

// A server started as `deburr serve` starts one: bound, not yet serving.
struct StartedApi {
  std::unique_ptr<HttpApi> api;
  int port = 0;                      // the port it listens on
  std::optional<AccessToken> token;  // none: writes are refused
  bool made_database = false;        // the results file was missing and is made, empty
};

// Starts the server of `settings.db_path` on `host`:`port` (0: any free
// port) as `deburr serve` does, with `settings` as they are and, under
// Writes::with_token, the token in `settings.token_file` (made there if
// missing: load_or_create_token()). Each step that can fail comes before the
// first that makes a file: the connection limits are checked, an existing
// results file is opened to read only (an older schema is migrated by the
// first submission, not here), the address is bound, the token is read or
// made, and only then is a missing results file made, empty. So a start that
// fails (InputError) leaves no file behind, and no token file made for it.
StartedApi start_api(ApiSettings settings, const std::string& host, int port, Writes writes);

}  // namespace deburr
