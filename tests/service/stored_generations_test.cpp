// A generation of the training loop stored through a run's recorder and read
// back as the loop continues from it: every field as it was, to the bit.
#include "service/stored_generations.hpp"

#include <gtest/gtest.h>

#include "support/same_result.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

class StoredGenerations : public test::TempDirTest {};

// Generation 4 of 3 individuals on 2 cases, the second carried from the
// first of the generation before, every value its own.
GenerationRecord made_up_generation() {
  GenerationRecord record;
  record.generation = 4;
  for (int i = 0; i < 3; ++i) {
    Genes genes{};
    for (int g = 0; g < kGeneCount; ++g) genes[g] = 0.1 * i + 1e-3 * g;
    record.population.push_back(genes);
    record.carried_from.push_back(i == 1 ? 0 : -1);
    for (int c = 0; c < 2; ++c) {
      EvaluationResult r;
      r.score = 10 * i + c + 0.25;
      r.count = 100 * i + c;
      r.fail_reason = c == 1 ? FailReason::unstable : FailReason::none;
      r.removed_frac = 0.5 + 0.125 * c;
      record.results.push_back(r);
    }
    record.fitness.push_back(10 * i + 0.75);
  }
  summarise_fitness(record);
  record.best_scores = CaseScoreSummary{20.75, 20.25, 20.5};
  record.evaluated = 2;
  record.evaluations = 41;
  record.seconds = 0.375;
  record.optimizer_state = {{"sigma", 0.3}, {"mean", {1.5, -2.25}}};
  return record;
}

TEST_F(StoredGenerations, AGenerationReadsBackAsTheTrainingLoopMadeIt) {
  const std::string path = dir + "/runs.db";
  Database db(path, Database::Access::write);
  RunStore store(db);
  const Lease lease = new_lease({});
  const std::int64_t run =
      store.create_run({"x", "es", "line", 1, "", "{}", {"case1", "case3"}, "t", 1}, lease);
  const GenerationRecord made = made_up_generation();
  {
    RunRecorder recorder(path, run, lease, 0);
    RecordingObserver recording(recorder);
    recording.on_generation(made);
    recorder.finish();
  }
  const GenerationRecord back = generation_record(store.load_generation(run, 4, 2));
  EXPECT_EQ(back.generation, made.generation);
  EXPECT_EQ(back.population, made.population);
  EXPECT_EQ(back.carried_from, made.carried_from);
  ASSERT_EQ(back.results.size(), made.results.size());
  for (std::size_t r = 0; r < made.results.size(); ++r) {
    EXPECT_TRUE(same_result(back.results[r], made.results[r])) << "result " << r;
  }
  EXPECT_EQ(back.fitness, made.fitness);
  EXPECT_EQ(back.evaluated, made.evaluated);
  EXPECT_EQ(back.evaluations, made.evaluations);
  EXPECT_TRUE(same_bits(back.best, made.best));
  EXPECT_TRUE(same_bits(back.mean, made.mean));
  EXPECT_TRUE(same_bits(back.stddev, made.stddev));
  EXPECT_EQ(back.best_index, made.best_index);
  ASSERT_TRUE(back.best_scores);
  EXPECT_TRUE(same_bits(back.best_scores->mean, made.best_scores->mean));
  EXPECT_TRUE(same_bits(back.best_scores->min, made.best_scores->min));
  EXPECT_TRUE(same_bits(back.best_scores->cvar, made.best_scores->cvar));
  EXPECT_TRUE(same_bits(back.seconds, made.seconds));
  EXPECT_EQ(back.optimizer_state, made.optimizer_state);
}

}  // namespace
}  // namespace deburr
