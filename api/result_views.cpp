#include "result_views.hpp"

#include "service/run_lookup.hpp"

namespace deburr {

namespace {

nlohmann::json optional_json(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// The JSON array of `view` of each of `items`.
template <typename Item, typename View>
nlohmann::json array_of(std::span<const Item> items, View view) {
  nlohmann::json out = nlohmann::json::array();
  for (const Item& item : items) out.push_back(view(item));
  return out;
}

// A running run's lease: its holder, whether it holds, and the seconds until
// it expires (negative: expired) and since the holder's last heartbeat.
nlohmann::json lease_json(const RunInfo& r) {
  return {{"owner", r.lease_owner},
          {"held", r.lease_held()},
          {"expires_in", optional_json(r.lease_left)},
          {"heartbeat_age", optional_json(r.heartbeat_age)}};
}

// One figure of a generation's best scores; null for a generation stored
// before they were kept.
nlohmann::json best_score_json(const GenerationSummary& g, double CaseScoreSummary::*figure) {
  return g.best_scores ? nlohmann::json((*g.best_scores).*figure) : nlohmann::json(nullptr);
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

nlohmann::json case_results_json(std::span<const EvaluationResult> results,
                                 std::span<const std::string> case_names) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t c = 0; c < results.size(); ++c) {
    nlohmann::json result = result_json(results[c]);
    result["case"] = case_names[c];
    out.push_back(result);
  }
  return out;
}

bool is_stale(const RunInfo& run) { return run.status == RunStatus::running && !run.lease_held(); }

nlohmann::json run_json(const RunInfo& r) {
  return {{"id", r.id},
          {"name", r.name},
          {"optimizer", r.optimizer},
          {"objective", r.objective},
          {"status", std::string(enum_name(r.status))},
          {"lease", r.status == RunStatus::running ? lease_json(r) : nlohmann::json(nullptr)},
          {"stale", is_stale(r)},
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
          {"best_mean_score", best_score_json(g, &CaseScoreSummary::mean)},
          {"best_min_score", best_score_json(g, &CaseScoreSummary::min)},
          {"best_cvar_score", best_score_json(g, &CaseScoreSummary::cvar)},
          {"evaluated", g.evaluated},
          {"evaluations", g.evaluations},
          {"wall_seconds", g.wall_seconds},
          {"store_seconds", optional_json(g.store_seconds)}};
}

nlohmann::json generations_json(std::span<const GenerationSummary> generations) {
  return array_of(generations, generation_json);
}

nlohmann::json violation_json(const std::optional<Violation>& violation) {
  if (!violation) return nullptr;
  return {{"feasible", violation->feasible()},
          {"violation", violation->total},
          {"burr_left_miss", optional_json(violation->burr_left)},
          {"gouge_miss", optional_json(violation->gouge)},
          {"max_force_miss", optional_json(violation->max_force)},
          {"removed_miss", optional_json(violation->removed)}};
}

nlohmann::json individual_json(const StoredIndividual& ind, const RunInfo& run) {
  nlohmann::json out = {{"gen", ind.gen},
                        {"idx", ind.idx},
                        {"fitness", ind.fitness},
                        {"carried_from", ind.carried_from ? nlohmann::json(*ind.carried_from)
                                                          : nlohmann::json(nullptr)},
                        {"genes", ind.genes}};
  out["constraints"] = violation_json(ind.violation);
  out["results"] = case_results_json(ind.results, run.case_names);
  return out;
}

nlohmann::json individuals_json(std::span<const StoredIndividual> individuals, const RunInfo& run) {
  RunByGeneration labelled(run);
  return array_of(individuals, [&](const StoredIndividual& individual) {
    return individual_json(individual, labelled.at(individual.gen));
  });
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

nlohmann::json jobs_json(std::span<const JobInfo> jobs) { return array_of(jobs, job_json); }

}  // namespace deburr
