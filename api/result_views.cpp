#include "result_views.hpp"

#include "api/rule_tables.hpp"

namespace deburr {

namespace {

nlohmann::json optional_json(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// A running run's lease: its holder, whether it holds, and the seconds until
// it expires (negative: expired) and since the holder's last heartbeat.
nlohmann::json lease_json(const RunInfo& r) {
  return {{"owner", r.lease_owner},
          {"held", r.lease_held()},
          {"expires_in", optional_json(r.lease_left)},
          {"heartbeat_age", optional_json(r.heartbeat_age)}};
}

nlohmann::json sessions_json(const std::vector<RunSession>& sessions) {
  nlohmann::json out = nlohmann::json::array();
  for (const RunSession& s : sessions) {
    out.push_back({{"first_gen", s.first_gen},
                   {"backend", s.backend},
                   {"ranks", s.ranks},
                   {"threads", s.threads},
                   {"started_at", s.started_at}});
  }
  return out;
}

}  // namespace

std::string json_text(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

nlohmann::json result_json(const EvaluationResult& r) {
  return {
      {"score", r.score},
      {"score1", r.score1},
      {"score2", r.score2},
      {"position_part", r.position_part},
      {"force_part", r.force_part},
      {"time_term", r.time_term},
      {"q", r.q},
      {"count", r.count},
      {"fail_reason", std::string(enum_name(r.fail_reason))},
      {"max_abs_f1", r.max_abs_f1},
      {"max_abs_f2", r.max_abs_f2},
      {"max_gouge", r.max_gouge},
      {"max_burr_left", r.max_burr_left},
      // NaN (unknown, in a run stored before it was kept) prints as null.
      {"removed_frac", r.removed_frac},
  };
}

nlohmann::json run_json(const RunInfo& r) {
  return {{"id", r.id},
          {"name", r.name},
          {"optimizer", r.optimizer},
          {"objective", r.objective},
          {"status", std::string(enum_name(r.status))},
          {"lease", r.status == RunStatus::running ? lease_json(r) : nlohmann::json(nullptr)},
          {"stop_reason", r.stop_reason},
          {"seed", r.seed},
          {"cases", r.case_names},
          {"threads", r.threads},
          {"sessions", sessions_json(r.sessions)},
          {"program_version", r.program_version},
          {"started_at", r.started_at},
          {"updated_at", r.updated_at},
          {"ended_at", r.ended_at},
          {"generations", r.generations},
          {"evaluations", r.evaluations},
          {"best", optional_json(r.best)},
          {"best_removed_frac", optional_json(r.best_removed_frac)},
          {"best_max_burr_left", optional_json(r.best_max_burr_left)}};
}

nlohmann::json generation_json(const GenerationSummary& g) {
  return {{"gen", g.gen},
          {"best", g.best},
          {"mean", g.mean},
          {"stddev", g.stddev},
          {"best_index", g.best_index},
          {"best_removed_frac", g.best_removed_frac},
          {"best_max_burr_left", g.best_max_burr_left},
          {"evaluated", g.evaluated},
          {"evaluations", g.evaluations},
          {"wall_seconds", g.wall_seconds},
          {"store_seconds", optional_json(g.store_seconds)}};
}

nlohmann::json individual_json(const StoredIndividual& ind, const RunInfo& run) {
  nlohmann::json out = {{"gen", ind.gen},
                        {"idx", ind.idx},
                        {"fitness", ind.fitness},
                        {"carried_from", ind.carried_from ? nlohmann::json(*ind.carried_from)
                                                          : nlohmann::json(nullptr)},
                        {"genes", ind.genes}};
  for (std::size_t c = 0; c < ind.results.size(); ++c) {
    nlohmann::json result = result_json(ind.results[c]);
    result["case"] = run.case_names[c];
    out["results"].push_back(result);
  }
  return out;
}

nlohmann::json best_json(const StoredIndividual& best, const RunInfo& run,
                         const Settings* settings) {
  nlohmann::json out = individual_json(best, run);
  const BurrRemoval removal = burr_removal(best.results);
  out["run"] = run.id;
  out["objective"] = run.objective;
  out["removed_frac"] = removal.removed_frac;
  out["max_burr_left"] = removal.max_burr_left;
  if (settings) out["rules"] = rule_tables_json(best.genes, *settings);
  return out;
}

nlohmann::json job_json(const JobInfo& j) {
  return {{"id", j.id},
          {"name", j.name},
          {"state", std::string(enum_name(j.state))},
          {"reason", j.reason},
          {"priority", j.priority},
          {"cancel_requested", j.cancel_requested},
          {"run", j.run ? nlohmann::json(*j.run) : nlohmann::json(nullptr)},
          {"attempts", j.attempts},
          {"worker", j.worker},
          {"heartbeat_age", optional_json(j.heartbeat_age)},
          {"lease_expires_in", optional_json(j.lease_left)},
          {"generations", j.generations},
          {"max_generations", j.max_generations},
          {"best", optional_json(j.best)},
          {"submitted_at", j.submitted_at},
          {"started_at", j.started_at},
          {"ended_at", j.ended_at}};
}

}  // namespace deburr
