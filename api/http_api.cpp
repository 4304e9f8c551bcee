#include "http_api.hpp"

#include <fmt/format.h>

#include <strings.h>

#include <charconv>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>

#include "api/access_token.hpp"
#include "api/dashboard_assets.hpp"
#include "api/guarded_server.hpp"
#include "api/result_views.hpp"
#include "api/run_views.hpp"
#include "core/burr_case.hpp"
#include "core/input_error.hpp"
#include "core/text_file.hpp"
#include "service/batch_queue.hpp"
#include "service/rule_analysis.hpp"
#include "service/run_lookup.hpp"

namespace deburr {

namespace {

constexpr const char* kJson = "application/json";
constexpr long kDefaultPage = 1000, kMaxPage = 10000;

// A request that cannot be answered: its status and one sentence.
struct HttpError {
  int status;
  std::string message;
};

void send_json(httplib::Response& res, const nlohmann::json& body, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(json_text(body), kJson);
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, {{"error", message}}, status);
}

// A whole number from a path or query, in [min, max]; 400 otherwise.
long whole_number(const std::string& text, const std::string& what, long min, long max) {
  long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value < min ||
      value > max) {
    throw HttpError{
        400, fmt::format("{} '{}' is not a whole number from {} to {}", what, text, min, max)};
  }
  return value;
}

long query_number(const httplib::Request& req, const std::string& name, long fallback, long min,
                  long max) {
  if (!req.has_param(name.c_str())) return fallback;
  return whole_number(req.get_param_value(name.c_str()), name, min, max);
}

// What `answer` returns; its InputError, the request's fault, as an HttpError
// of `status`. A StorageError (an InputError too) stays what it is: the
// database's problem, not the request's.
template <typename Answer>
auto or_refuse(int status, Answer answer) -> decltype(answer()) {
  try {
    return answer();
  } catch (const StorageError&) {
    throw;
  } catch (const InputError& e) {
    throw HttpError{status, e.what()};
  }
}

// The run a path names (an id or a name); 404 for none.
RunInfo find_run(RunStore& store, const std::string& id_or_name) {
  return or_refuse(404, [&] { return store.find_run(id_or_name); });
}

std::string content_type_of(std::string_view path) {
  if (path.ends_with(".html")) return "text/html; charset=utf-8";
  if (path.ends_with(".js")) return "text/javascript; charset=utf-8";
  if (path.ends_with(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

std::string no_such_endpoint(const httplib::Request& req) {
  return fmt::format("there is no {} {}: docs/SERVICE.md lists the endpoints", req.method,
                     req.path);
}

// The one sentence of an error response that httplib made, not a handler.
std::string error_sentence(const httplib::Request& req, const httplib::Response& res) {
  switch (res.status) {
    case 404:
      return no_such_endpoint(req);
    case 400:
      return "the request is not well-formed HTTP";
    case 416:
      return "the API sends whole answers only: leave out the Range header";
    default:
      return fmt::format("the request failed with status {}", res.status);
  }
}

// `body` (no arguments) for a handler: HttpError answers with its status, a
// storage problem (the database's, not the request's) with 500, both as JSON.
template <typename Body>
void answer(httplib::Response& res, Body body) {
  try {
    body();
  } catch (const HttpError& e) {
    send_error(res, e.status, e.message);
  } catch (const std::exception& e) {
    send_error(res, 500, e.what());
  }
}

// A request body's length as its Content-Length header states it; none for
// no such header. 400 for one that is not a number.
std::optional<std::uint64_t> stated_length(const httplib::Request& req) {
  if (!req.has_header("Content-Length")) return std::nullopt;
  const std::string text = req.get_header_value("Content-Length");
  std::uint64_t length = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), length);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) {
    throw HttpError{400, fmt::format("the Content-Length '{}' is not a number of bytes", text)};
  }
  return length;
}

using Params = std::initializer_list<std::string_view>;

// Refuses a query parameter the endpoint does not take (a misspelt
// `seed=7` would otherwise queue seed 1 without a word), and one given
// twice (which of the two would count?).
void take_only(const httplib::Request& req, const std::vector<std::string>& names) {
  for (const auto& [name, value] : req.params) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw HttpError{
          400, fmt::format("{} {} takes no parameter '{}' ({})", req.method, req.path, name,
                           names.empty() ? "it takes none"
                                         : fmt::format("it takes {}", fmt::join(names, ", ")))};
    }
    if (req.params.count(name) > 1) {
      throw HttpError{400, fmt::format("the parameter '{}' is given more than once", name)};
    }
  }
}

// Whether a job file's text sets anything: a body of blank lines and
// comments (or a byte order mark alone) would queue the default job.
bool sets_something(std::string_view toml) {
  if (toml.starts_with("\xEF\xBB\xBF")) toml.remove_prefix(3);
  std::size_t start = 0;
  while (start < toml.size()) {
    const std::size_t end = std::min(toml.find('\n', start), toml.size());
    const std::string_view line = toml.substr(start, end - start);
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first != std::string_view::npos && line[first] != '#') return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

struct HttpApi::Routes {
  ApiSettings settings;
  GuardedServer server;

  explicit Routes(ApiSettings s) : settings(std::move(s)), server(settings.connections) {
    server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
      if (res.body.empty()) send_error(res, res.status, error_sentence(req, res));
    });
    // Every request that may carry a body is judged on its head, before
    // any of the body is read: at "Expect: 100-continue" when the client
    // waits for it, and before routing in any case.
    server.set_expect_100_continue_handler(
        [this](const httplib::Request& req, httplib::Response& res) {
          answer(res, [&] { check_head(req, res); });
          return res.status == -1 ? 100 : res.status;
        });
    server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      answer(res, [&] { check_head(req, res); });
      return res.status == -1 ? httplib::Server::HandlerResponse::Unhandled
                              : httplib::Server::HandlerResponse::Handled;
    });
    mount_reads();
    mount_writes();
    mount_dashboard();
  }

  // `body` as a handler of an endpoint that takes the query parameters
  // `params` (see answer() and take_only()).
  template <typename Body>
  static httplib::Server::Handler handler(Params params, Body body) {
    return [names = std::vector<std::string>(params.begin(), params.end()), body](
               const httplib::Request& req, httplib::Response& res) {
      answer(res, [&] {
        take_only(req, names);
        body(req, res);
      });
    };
  }

  // The same for a request with a body, which `body` reads through the
  // reader (see read_body()) or leaves unread.
  template <typename Body>
  static httplib::Server::HandlerWithContentReader reading_handler(Params params, Body body) {
    return [names = std::vector<std::string>(params.begin(), params.end()), body](
               const httplib::Request& req, httplib::Response& res,
               const httplib::ContentReader& reader) {
      answer(res, [&] {
        take_only(req, names);
        body(req, res, reader);
      });
    };
  }

  // Refuses, from its head alone, a request whose body is not to be read:
  // GET and HEAD are reads and read no body; anything else is a write,
  // which needs the token, a stated length (Content-Length, or a chunked
  // body) and no more than the largest body taken.
  void check_head(const httplib::Request& req, httplib::Response& res) const {
    if (req.version == "HTTP/1.1" && !req.has_header("Host")) {
      throw HttpError{400, "an HTTP/1.1 request needs a Host header (RFC 9112, section 3.2)"};
    }
    if (req.method == "GET" || req.method == "HEAD") return;
    if (req.method != "POST") {
      throw HttpError{405, fmt::format("there is no {} {}: the API takes GET and POST only",
                                       req.method, req.path)};
    }
    authorize(req, res);
    const std::string coding = req.get_header_value("Transfer-Encoding");
    if (!coding.empty() && coding != "chunked") {
      throw HttpError{400, fmt::format("the Transfer-Encoding '{}' is not taken: send the body "
                                       "as it is, or chunked",
                                       coding)};
    }
    const std::optional<std::uint64_t> length = stated_length(req);
    if (coding.empty() && !length) {
      throw HttpError{411,
                      "a POST needs a Content-Length header, even for no body "
                      "(with curl: -d '')"};
    }
    if (length && *length > settings.max_body_bytes) throw body_too_large();
  }

  HttpError body_too_large() const {
    return {413, fmt::format("the body is larger than the server takes ({} bytes; serve "
                             "--max-body sets it)",
                             settings.max_body_bytes)};
  }

  // The body of a request check_head() let through, counted as it arrives,
  // chunked or not: 413 once it passes the largest body taken.
  std::string read_body(const httplib::ContentReader& reader) const {
    std::string body;
    bool too_large = false;
    const bool whole = reader([&](const char* data, std::size_t size) {
      too_large = body.size() + size > settings.max_body_bytes;
      if (!too_large) body.append(data, size);
      return !too_large;
    });
    if (too_large) throw body_too_large();
    if (!whole) throw HttpError{400, "the body was cut off, or its chunks are not well-formed"};
    return body;
  }

  // Refuses a write without the right bearer token.
  void authorize(const httplib::Request& req, httplib::Response& res) const {
    if (!settings.token) {
      throw HttpError{403, "this server takes no writes: it was started with --no-token"};
    }
    const std::string header = req.get_header_value("Authorization");
    if (header.empty()) {
      res.set_header("WWW-Authenticate", "Bearer");
      throw HttpError{401, fmt::format("this endpoint needs the API token: send the header "
                                       "'Authorization: Bearer TOKEN' (the token is in '{}')",
                                       settings.token_file)};
    }
    // The scheme's name is case-insensitive (RFC 9110, section 11.1).
    const std::size_t space = header.find(' ');
    const std::string scheme = header.substr(0, space);
    if (space == std::string::npos || strcasecmp(scheme.c_str(), "Bearer") != 0) {
      res.set_header("WWW-Authenticate", "Bearer");
      throw HttpError{401, fmt::format("this endpoint takes a bearer token ('Authorization: "
                                       "Bearer TOKEN'), not {} credentials",
                                       scheme)};
    }
    if (!token_matches(header.substr(space + 1), *settings.token)) {
      res.set_header("WWW-Authenticate", "Bearer error=\"invalid_token\"");
      throw HttpError{401, "the bearer token is wrong"};
    }
  }

  void mount_reads() {
    const std::string db_path = settings.db_path;
    server.Get("/api/runs", handler({}, [db_path](const httplib::Request&, httplib::Response& res) {
                 Database db(db_path, Database::Access::read);
                 RunStore store(db);
                 send_json(res, runs_listing_json(store));
               }));
    server.Get(R"(/api/runs/([^/]+))",
               handler({}, [db_path](const httplib::Request& req, httplib::Response& res) {
                 Database db(db_path, Database::Access::read);
                 RunStore store(db);
                 send_json(res, run_listing_json(store, find_run(store, req.matches[1])));
               }));
    server.Get(
        R"(/api/runs/([^/]+)/generations)",
        handler(
            {"offset", "limit"}, [db_path](const httplib::Request& req, httplib::Response& res) {
              const long offset = query_number(req, "offset", 0, 0, 1L << 40);
              const long limit = query_number(req, "limit", kDefaultPage, 1, kMaxPage);
              Database db(db_path, Database::Access::read);
              RunStore store(db);
              const RunInfo run = find_run(store, req.matches[1]);
              const std::vector<GenerationSummary> all = store.generations(run.id);
              const std::size_t first = std::min(static_cast<std::size_t>(offset), all.size());
              const std::span<const GenerationSummary> page = std::span(all).subspan(first).first(
                  std::min(static_cast<std::size_t>(limit), all.size() - first));
              send_json(res, {{"run", run_json(run)},
                              {"offset", offset},
                              {"limit", limit},
                              {"total", all.size()},
                              {"generations", generations_json(page)}});
            }));
    server.Get(R"(/api/runs/([^/]+)/generations/([^/]+))",
               handler({}, [db_path](const httplib::Request& req, httplib::Response& res) {
                 const long gen = whole_number(req.matches[2], "generation", 0, kMaxGenerations);
                 Database db(db_path, Database::Access::read);
                 RunStore store(db);
                 const RunInfo run = find_run(store, req.matches[1]);
                 send_json(res, generation_view_json(or_refuse(404, [&] {
                             return generation_view(store, run, static_cast<int>(gen));
                           })));
               }));
    server.Get(R"(/api/runs/([^/]+)/best)",
               handler({}, [db_path](const httplib::Request& req, httplib::Response& res) {
                 Database db(db_path, Database::Access::read);
                 RunStore store(db);
                 const RunInfo run = find_run(store, req.matches[1]);
                 // No stored generation is the request's fault (404); a
                 // stored job that is not valid the database's (500).
                 BestView best = or_refuse(404, [&] { return best_view(store, run, false); });
                 best.rules_settings = stored_job(run).settings;
                 send_json(res, best_view_json(best));
               }));
    server.Get(R"(/api/runs/([^/]+)/best/pass)",
               handler({"case"}, [db_path](const httplib::Request& req, httplib::Response& res) {
                 RunInfo run;
                 {
                   Database db(db_path, Database::Access::read);
                   RunStore store(db);
                   run = find_run(store, req.matches[1]);
                 }
                 const long case_index = query_number(req, "case", 0, 0, 1000000);
                 if (run.generations == 0) {
                   throw HttpError{404, fmt::format("run {} has no stored generation yet", run.id)};
                 }
                 send_json(res, pass_json(or_refuse(400, [&] {  // no such case
                             return trace_best_pass(db_path, std::to_string(run.id),
                                                    static_cast<int>(case_index));
                           })));
               }));
    server.Get("/api/jobs", handler({}, [this](const httplib::Request&, httplib::Response& res) {
                 send_json(res, jobs_json(list_jobs(settings.db_path, *settings.clock)));
               }));
    server.Get(R"(/api/jobs/([^/]+))",
               handler({}, [this](const httplib::Request& req, httplib::Response& res) {
                 send_json(res, job_json(job_named(req.matches[1])));
               }));
  }

  void mount_writes() {
    server.Post(
        "/api/jobs",
        reading_handler(
            {"name", "priority", "seeds", "optimizer"},
            [this](const httplib::Request& req, httplib::Response& res,
                   const httplib::ContentReader& reader) {
              const std::string body = read_body(reader);
              if (body.empty()) {
                throw HttpError{400, "the body is empty: send a job file (TOML)"};
              }
              if (!sets_something(body)) {
                throw HttpError{400,
                                "the job file sets nothing (only blank lines and comments): "
                                "send the keys of the job to queue"};
              }
              SubmitOverrides overrides;
              if (req.has_param("name")) overrides.name = req.get_param_value("name");
              if (req.has_param("seeds")) overrides.seeds = req.get_param_value("seeds");
              if (req.has_param("optimizer"))
                overrides.optimizer = or_refuse(400, [&] {
                  return parse_choice<OptimizerKind>("optimizer", req.get_param_value("optimizer"));
                });
              overrides.priority =
                  static_cast<int>(query_number(req, "priority", 0, -kMaxPriority, kMaxPriority));
              const std::vector<std::int64_t> ids = or_refuse(400, [&] {
                return submit_jobs(
                    settings.db_path,
                    job_requests(body, "the job file", {}, overrides, ProfileFiles::refused),
                    *settings.clock);
              });
              nlohmann::json jobs = nlohmann::json::array();
              for (const JobInfo& job : list_jobs(settings.db_path, *settings.clock)) {
                if (std::find(ids.begin(), ids.end(), job.id) != ids.end()) {
                  jobs.push_back(job_json(job));
                }
              }
              send_json(res, {{"ids", ids}, {"jobs", jobs}}, 201);
            }));
    // A cancellation's body, if any, means nothing and is not read.
    server.Post(
        R"(/api/jobs/([^/]+)/cancel)",
        reading_handler({}, [this](const httplib::Request& req, httplib::Response& res,
                                   const httplib::ContentReader&) {
          const JobInfo job = job_named(req.matches[1]);
          const bool at_once =
              or_refuse(409, [&] { return cancel_job(settings.db_path, job.id, *settings.clock); });
          send_json(res,
                    {{"job", job.id},
                     {"cancelled", at_once},
                     {"state", std::string(enum_name(
                                   find_job(settings.db_path, job.id, *settings.clock).state))}});
        }));
    // Any other POST: refused before its body is read (httplib would read
    // it whole to answer 404).
    server.Post(".*", reading_handler({}, [](const httplib::Request& req, httplib::Response& res,
                                             const httplib::ContentReader&) {
                  send_error(res, 404, no_such_endpoint(req));
                }));
  }

  void mount_dashboard() {
    for (const DashboardAsset& asset : dashboard_assets()) {
      const std::string type = content_type_of(asset.path);
      auto serve = [asset, type](const httplib::Request&, httplib::Response& res) {
        res.set_content(asset.content.data(), asset.content.size(), type.c_str());
      };
      server.Get(std::string(asset.path), serve);
      if (asset.path == "/index.html") server.Get("/", serve);
    }
    // Debian's dygraphs, from where the package installed it.
    for (const char* name : {"dygraph.min.js", "dygraph.css"}) {
      const std::string path = settings.dygraphs_dir + "/" + name;
      server.Get(std::string("/lib/") + name,
                 handler({}, [path](const httplib::Request&, httplib::Response& res) {
                   if (!std::filesystem::exists(path)) {
                     throw HttpError{404, fmt::format("'{}' is missing: install Debian's "
                                                      "libjs-dygraphs (scripts/install-deps.sh)",
                                                      path)};
                   }
                   res.set_content(read_text_file(path, "charting library"),
                                   content_type_of(path).c_str());
                 }));
    }
  }

  // The job a path names; 404 for none.
  JobInfo job_named(const std::string& id) const {
    const long job = whole_number(id, "job", 1, 9007199254740991L);
    return or_refuse(404, [&] { return find_job(settings.db_path, job, *settings.clock); });
  }

  static nlohmann::json pass_json(const TracedPass& pass) {
    nlohmann::json trace = {{"t", nlohmann::json::array()},  {"F1", nlohmann::json::array()},
                            {"F2", nlohmann::json::array()}, {"x1", nlohmann::json::array()},
                            {"x2", nlohmann::json::array()}, {"xd1", nlohmann::json::array()}};
    for (const TraceRow& row : pass.trace) {
      trace["t"].push_back(row.t);
      trace["F1"].push_back(row.F1);
      trace["F2"].push_back(row.F2);
      trace["x1"].push_back(row.x1);
      trace["x2"].push_back(row.x2);
      trace["xd1"].push_back(row.xd1);
    }
    return {
        {"run", pass.run.id},
        {"case", pass.case_name},
        {"result", result_json(pass.result)},
        {"desired_line", kDesiredLine},
        {"line_length", pass.line_length},
        {"surface", {{"x2", pass.x2}, {"initial", pass.initial}, {"final", pass.final_surface}}},
        {"trace", trace}};
  }
};

HttpApi::HttpApi(ApiSettings settings) : routes_(std::make_unique<Routes>(std::move(settings))) {}

HttpApi::~HttpApi() = default;

int HttpApi::bind(const std::string& host, int port) {
  const int bound = routes_->server.bind(host, port);
  if (bound < 0) {
    throw InputError(fmt::format(
        "cannot listen on {}:{}: the address is not this machine's, or the port is taken", host,
        port));
  }
  return bound;
}

void HttpApi::take_writes_with(const std::string& token) { routes_->settings.token = token; }

void HttpApi::serve() { routes_->server.listen_after_bind(); }

void HttpApi::stop() { routes_->server.stop_listening(); }

StartedApi start_api(ApiSettings settings, const std::string& host, int port, Writes writes) {
  const std::string db_path = settings.db_path, token_file = settings.token_file;
  StartedApi started;
  started.api = std::make_unique<HttpApi>(std::move(settings));  // checks the connection limits
  started.made_database = !std::filesystem::exists(db_path);
  if (!started.made_database) Database(db_path, Database::Access::read);
  started.port = started.api->bind(host, port);
  if (writes == Writes::with_token) {
    started.token = load_or_create_token(token_file);
    started.api->take_writes_with(started.token->token);
  }
  if (started.made_database) {
    try {
      Database(db_path, Database::Access::write);
    } catch (const InputError&) {
      if (started.token && started.token->created) std::filesystem::remove(token_file);
      throw;
    }
  }
  return started;
}

}  // namespace deburr
