#include "refinement_service.hpp"

#include "core/genes_file.hpp"
#include "service/run_lookup.hpp"
#include "storage/refinement_recorder.hpp"

namespace deburr {

namespace {

// Tells the recorder of every evaluation, then `progress`, if any.
class RecordAndReport : public RefinementObserver {
 public:
  RecordAndReport(RefinementRecorder& recorder, RefinementObserver* progress)
      : recorder_(recorder), progress_(progress) {}
  void on_evaluation(int n, const Genes& genes, double fitness, double best_so_far) override {
    recorder_.add({n, fitness, best_so_far});
    if (progress_) progress_->on_evaluation(n, genes, fitness, best_so_far);
  }

 private:
  RefinementRecorder& recorder_;
  RefinementObserver* progress_;
};

Genes start_point(RunStore& store, const RunInfo& run, const std::string& from) {
  if (from == "best") return best_of_run(store, run).genes;
  if (from == "initial") return best_of_generation(store, run, 0).genes;
  return load_genes_file(from);
}

}  // namespace

RefinementSummary refine_run(const std::string& db_path, const RefineRequest& request,
                             const EvaluatorFactory& factory, const std::atomic<bool>& interrupt,
                             const std::function<void(const RefinementSummary&)>& on_start,
                             RefinementObserver* progress) {
  Database db(db_path, Database::Access::update);
  RunStore store(db);
  RefinementSummary summary;
  summary.run = store.find_run(request.run);
  const Job job = stored_job(summary.run);
  summary.config = request.config;
  summary.config.gene_min = job.settings.gene_min;
  summary.config.gene_max = job.settings.gene_max;
  summary.config.validate();
  const RefineConfig& config = summary.config;
  const Genes start = start_point(store, summary.run, request.from);

  const Problem problem = make_problem(job);
  Evaluator evaluator = factory.make(job, problem, request.backend, request.threads, &interrupt);
  summary.id = store.create_refinement({summary.run.id, config.algorithm, request.from, start,
                                        config.max_evals, config.step, config.seed});
  if (on_start) on_start(summary);
  RefinementRecorder recorder(store, summary.id);
  RecordAndReport observer(recorder, progress);
  try {
    summary.result = refine(problem, *evaluator.evaluator, start, config, observer, interrupt);
    recorder.flush();
  } catch (const StorageError&) {
    throw;
  } catch (...) {
    store.finish_refinement(summary.id, true, "error", std::nullopt, std::nullopt, 0, std::nullopt);
    throw;
  }
  const RefineResult& result = summary.result;
  const bool evaluated = result.evaluations > 0;
  store.finish_refinement(summary.id, false, result.return_code,
                          evaluated ? std::optional(result.start_fitness) : std::nullopt,
                          evaluated ? std::optional(result.best_fitness) : std::nullopt,
                          result.evaluations,
                          evaluated ? std::optional(result.best) : std::nullopt);
  // The best's passes once more, for what they did to the burr.
  summary.best = evaluated ? result.best : start;
  summary.best_results.resize(problem.case_count());
  evaluator.evaluator->evaluate(std::span(&summary.best, 1), summary.best_results);
  return summary;
}

}  // namespace deburr
