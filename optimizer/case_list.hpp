// A job file's list of cases (`cases` and the other lists of workpieces):
// each entry a built-in case, a profile, a case with settings of its own, a
// workpiece set's manifest, or a set drawn by the workpiece generator. For
// the job readers of optimizer/ only (it brings toml++ with it).
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/settings.hpp"
#include "optimizer/case_spec.hpp"
#include "optimizer/job.hpp"
#include "optimizer/workpiece_generator.hpp"

namespace deburr {

// What the entries of a list are read against: the job file's folder (paths
// are relative to it), whether files may be read, and the generator and the
// settings (its [generator] and [settings]) a drawn set is made with.
struct CaseSources {
  std::filesystem::path base_dir;
  ProfileFiles profiles = ProfileFiles::read;
  GeneratorConfig generator;
  Settings settings;
};

// Workpiece `spec` of a drawn set as a case, drawn from where `drawn` says in
// epoch `epoch` of a resampling job (epoch 0: as the job file draws it),
// named and listed "seed<S>/<its name>", in a later epoch
// "seed<S>/e<epoch>/<its name>".
CaseSpec drawn_case(WorkpieceSpec spec, const DrawnFrom& drawn, int epoch);

// The cases `node` lists, in order, a workpiece set or a drawn set standing
// for each of its workpieces. Throws InputError naming `source` and the line.
std::vector<CaseSpec> read_case_list(const toml::node& node, const std::string& source,
                                     const CaseSources& sources);

}  // namespace deburr
