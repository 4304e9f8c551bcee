#include "held_out_scoring.hpp"

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "service/run_lookup.hpp"

namespace deburr {

HeldOutEvaluation::HeldOutEvaluation(const Job& job, const std::vector<CaseSpec>& cases,
                                     const EvaluatorFactory& factory, Backend backend, int threads,
                                     const std::atomic<bool>* cancel)
    : problem_(make_problem(held_out_job(job, cases))),
      evaluator_(factory.make(held_out_job(job, cases), problem_, backend, threads, cancel)) {}

HeldOutScore HeldOutEvaluation::score(const StoredIndividual& individual) {
  HeldOutScore scored;
  scored.index = individual.idx;
  scored.results.resize(problem_.cases.size());
  const Genes genes[] = {individual.genes};
  evaluator().evaluate(genes, scored.results);
  scored.fitness = problem_.ranked_fitness(scored.results);
  return scored;
}

HeldOutReport validate_run(const std::string& db_path, const std::string& run, int threads) {
  Database db(db_path, Database::Access::update);
  RunStore store(db);
  HeldOutReport report;
  report.run = store.find_run(run);
  const Job job = stored_job(report.run);
  if (job.test.empty()) {
    throw InputError(
        fmt::format("run {} has no test set: a job names one with test = [...] to be validated",
                    report.run.id));
  }
  if (report.run.lease_held()) {
    throw InputError(
        fmt::format("run {} is training: validate it once it has stopped", report.run.id));
  }
  report.selected = best_of_run(store, report.run);
  const EvaluatorFactory threads_only;
  if (!job.validation.empty()) {
    report.validation =
        HeldOutEvaluation(job, job.validation, threads_only, Backend::threads, threads, nullptr)
            .score(report.selected);
  }
  report.test = {report.selected.gen,
                 HeldOutEvaluation(job, job.test, threads_only, Backend::threads, threads, nullptr)
                     .score(report.selected)};
  store.store_test(report.run.id, report.test, nullptr);
  return report;
}

}  // namespace deburr
