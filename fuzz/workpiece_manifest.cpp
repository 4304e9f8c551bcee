// Fuzzes parse_workpiece_manifest(), the manifest of a workpiece set (as
// `deburr workpieces` writes it, or by hand). The input is the manifest's
// text, in a folder that holds the profiles of profiles/ (step.csv,
// rough.csv, sawtooth.csv) for its workpieces to name.
//
// Expected outcomes: workpieces, or InputError. A finding: any other
// exception, a crash, a sanitizer report or a hang; or accepted workpieces
// (up to 20) that write_workpiece_set() refuses, or that, written as a set and
// read back, are not the same workpieces.
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>

#include "fuzz_support.hpp"
#include "optimizer/workpiece_generator.hpp"
#include "optimizer/workpiece_set.hpp"

namespace fs = std::filesystem;

namespace {

// A folder of this process's, holding copies of the profiles, removed at exit.
const fs::path& folder() {
  static const fs::path made = [] {
    char name[] = "/tmp/deburr-fuzz-manifest-XXXXXX";
    const fs::path dir = mkdtemp(name);
    for (const fs::directory_entry& profile : fs::directory_iterator(DEBURR_PROFILES_DIR)) {
      if (profile.path().extension() == ".csv") {
        fs::copy_file(profile.path(), dir / profile.path().filename());
      }
    }
    std::atexit([] { fs::remove_all(folder()); });
    return dir;
  }();
  return made;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto specs = deburr::fuzz::unless_refused([&] {
    return deburr::parse_workpiece_manifest(deburr::fuzz::text_of(data, size), "fuzz.toml",
                                            folder());
  });
  if (!specs || specs->size() > 20) return 0;
  const fs::path copy = folder() / "copy";
  const deburr::GeneratorConfig config;
  const deburr::Settings settings;
  deburr::write_workpiece_set(copy, *specs, {1, config, settings}, deburr::Overwrite::replace);
  deburr::fuzz::check(deburr::read_workpiece_manifest(copy / deburr::kManifestName) == *specs,
                      "accepted workpieces write and read back the same");
  fs::remove_all(copy);
  return 0;
}
