// A run's generations between the training loop and storage: a generation as
// a results file keeps it and back, and the observer that hands each one to
// the run's recorder.
#pragma once

#include "optimizer/generation_record.hpp"
#include "storage/run_recorder.hpp"
#include "storage/run_store.hpp"

namespace deburr {

StoredGeneration stored_generation(const GenerationRecord& record);

// A stored generation as the training loop continues from it.
GenerationRecord generation_record(StoredGeneration stored);

// The observer that stores each generation of a run through its recorder.
class RecordingObserver : public GenerationObserver {
 public:
  explicit RecordingObserver(RunRecorder& recorder) : recorder_(recorder) {}
  void on_generation(const GenerationRecord& record) override {
    recorder_.add(stored_generation(record));
  }

 private:
  RunRecorder& recorder_;
};

}  // namespace deburr
