// deburr serve: the HTTP API and the dashboard of a results database.
#include <arpa/inet.h>
#include <fmt/format.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "api/http_api.hpp"
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "core/input_error.hpp"
#include "service/stop_signals.hpp"

namespace deburr::cli {

namespace {

struct ServeOptions {
  std::string listen = "127.0.0.1:8080";
  std::string token_file;  // default: beside the database
  bool no_token = false;
  // The results file, the largest body and the connection limits; the
  // rest as the API's defaults have them.
  ApiSettings api;

  ServeOptions() { api.db_path = kDefaultDatabase; }
};

struct ListenAddress {
  std::string host;
  int port = 0;
};

// "HOST:PORT" or "[IPv6]:PORT".
ListenAddress parse_listen(const std::string& text) {
  const std::string usage = fmt::format(
      "--listen '{}' is not an address: use HOST:PORT, e.g. 127.0.0.1:8080 or [::1]:8080", text);
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) throw InputError(usage);
  std::string host = text.substr(0, colon);
  if (host.front() == '[') {
    if (host.back() != ']') throw InputError(usage);
    host = host.substr(1, host.size() - 2);
  }
  int port = -1;
  const std::string digits = text.substr(colon + 1);
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
  if (digits.empty() || error != std::errc() || end != digits.data() + digits.size() || port < 0 ||
      port > 65535) {
    throw InputError(usage + " (the port is 0 to 65535; 0: any free one)");
  }
  return {host, port};
}

// 127.0.0.0/8, ::1 or localhost.
bool is_loopback(const std::string& host) {
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, host.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return host == "localhost";
}

std::string url_host(const std::string& host) {
  return host.find(':') == std::string::npos ? host : "[" + host + "]";
}

int run_serve(const ServeOptions& o) {
  const ListenAddress address = parse_listen(o.listen);
  if (o.no_token && !is_loopback(address.host)) {
    throw InputError(fmt::format(
        "--no-token is for a loopback address only, and {} is not one: listen on 127.0.0.1, "
        "or drop --no-token (writes then need the token)",
        address.host));
  }
  ApiSettings settings = o.api;
  settings.token_file = o.token_file.empty() ? settings.db_path + ".token" : o.token_file;
  const StartedApi started = start_api(settings, address.host, address.port,
                                       o.no_token ? Writes::refused : Writes::with_token);
  if (started.made_database) {
    std::cout << fmt::format("deburr: {} did not exist: made a new, empty results file\n",
                             settings.db_path);
  }
  std::cout << fmt::format("deburr: serving {} on http://{}:{}/\n", settings.db_path,
                           url_host(address.host), started.port);
  if (!started.token) {
    std::cout << "deburr: without a token: submitting and cancelling are refused\n";
  } else if (started.token->created) {
    std::cout << fmt::format(
        "deburr: the API token, written to {} (mode 0600) and shown this once: {}\n",
        settings.token_file, started.token->token);
  } else {
    std::cout << fmt::format("deburr: submitting and cancelling need the token in {}\n",
                             settings.token_file);
  }
  std::cout << std::flush;
  StopSignals signals;
  std::atomic<bool> served{false};
  std::thread watcher([&] {
    while (!served.load() && !StopSignals::stop_requested().load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    started.api->stop();
  });
  started.api->serve();
  served.store(true);
  watcher.join();
  return 0;
}

}  // namespace

void add_serve_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ServeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "serve",
      "Serve the results database over HTTP, with a live dashboard. JSON endpoints for runs, "
      "generations, individuals, best rules, passes and jobs; submitting and cancelling jobs "
      "with a bearer token; and the dashboard at /. Each client must send its request within "
      "--request-timeout and may hold --max-per-address connections. SIGINT/SIGTERM stop it "
      "(docs/SERVICE.md).");
  add_db_option(cmd, o->api.db_path, "Results database (SQLite); made, and said so, if missing");
  cmd->add_option("--listen", o->listen,
                  "HOST:PORT to listen on (port 0: any free one); other than a loopback address, "
                  "anyone who reaches it can read the results")
      ->capture_default_str();
  cmd->add_option("--token-file", o->token_file,
                  "The bearer token's file (mode 0600), made with a new token if missing "
                  "(default: the database's path + .token)")
      ->check(file_path());
  cmd->add_flag("--no-token", o->no_token,
                "No token: the write endpoints answer 403 (only on a loopback address)");
  cmd->add_option("--max-body", o->api.max_body_bytes, "The largest request body taken, in bytes")
      ->capture_default_str()
      ->transform(whole_number(1, std::int64_t{1} << 30));
  cmd->add_option("--request-timeout", o->api.connections.request_seconds,
                  "Seconds a client has to send its whole request, from when it connects; later: "
                  "408 and closed")
      ->capture_default_str()
      ->check(finite_number(0.001, kMostTimeoutSeconds));
  cmd->add_option("--response-timeout", o->api.connections.response_seconds,
                  "Seconds a client has to take in the answer, from its first byte")
      ->capture_default_str()
      ->check(finite_number(0.001, kMostTimeoutSeconds));
  cmd->add_option("--max-connections", o->api.connections.max_connections,
                  "Connections served at once (each on a thread of its own); the ones beyond "
                  "wait their turn")
      ->capture_default_str()
      ->transform(whole_number(1, kMostConnections));
  cmd->add_option("--max-per-address", o->api.connections.max_per_address,
                  "Connections one client address may have open at once (at most "
                  "--max-connections); beyond: 503")
      ->capture_default_str()
      ->transform(whole_number(1, kMostConnections));
  cmd->callback([o, &exit_code] { exit_code = run_serve(*o); });
}

}  // namespace deburr::cli
