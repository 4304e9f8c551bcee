#!/usr/bin/python3
"""The layers point one way, and the build enforces it.

From the build's compile_commands.json: every source of a library is
compiled with the include roots of that library and the ones below it, and no
other (a program the build runs may see fewer); each root holds one link, to
its library's folder. So a library that links one it should not (storage
linking the optimizer) shows as a source seeing a root too many; and no
layer's CMakeLists.txt links a library of a layer it may not see. The
optimizer (optimizer/) and storage (storage/) stand side by side on core/
alone, and service/ on both. The Python module (python/) is a front end
beside cli/: it sees core/ to api/ and itself, not cli/.

From the sources, headers included or not: every include of a layer's
header names a layer the includer sees (storage/ includes nothing of
optimizer/). A front end, api/ (with the dashboard's server), cli/ or
python/, includes headers of its own folder and of the layer directly below
it, and of the layers further down only those PUBLIC_HEADERS names. And the
front ends hold no run lifecycle (no evaluator, trainer, recorder, run
creation or claim): they only call into service/.

Usage: layers_test.py BUILD_DIR SOURCE_DIR
"""
import json
import os
import re
import sys

# Each layer and the layers directly below it, which it links: it sees
# those, all below them, and itself. README.md's Layout states this order.
LAYERS = {
    "core": [],
    "optimizer": ["core"],
    "storage": ["core"],
    "service": ["optimizer", "storage"],
    "api": ["service"],
    "cli": ["api"],
    "python": ["api"],  # the Python module, a front end beside cli/
}

# Layers a build may leave out: the sanitized builds have no Python module.
OPTIONAL_LAYERS = {"python"}

# The front ends, which must leave the run lifecycle to service/: its headers
# and names.
FRONT_ENDS = ["api", "cli", "python"]
LIFECYCLE_HEADERS = [
    "optimizer/training.hpp",
    "optimizer/population_evaluator.hpp",
    "optimizer/task_queue.hpp",
    "optimizer/nlopt_refiner.hpp",
    "optimizer/rule_influence.hpp",
    "storage/run_recorder.hpp",
    "storage/refinement_recorder.hpp",
    "service/mpi_evaluator.hpp",
    "service/mpi_link.hpp",
    "service/chunk_messages.hpp",
    "service/stored_generations.hpp",
]
LIFECYCLE_NAMES = [
    "ThreadPoolEvaluator", "MpiEvaluator", "TaskQueue", "Trainer", "RunRecorder",
    "RefinementRecorder", "RecordingObserver", "make_optimizer", "create_run",
    "create_refinement", "claim(", "set_status(", "write_generation(", "resume_after(",
]

# The headers a front end may include of the layers further down than the
# one directly below it: what it parses, prints and reads is of these
# layers' public types, and what it does goes through service/'s entry
# points.
PUBLIC_HEADERS = {
    # core/: the model's inputs and outputs, the names of its enums, and the
    # one-line errors.
    "core/burr_case.hpp",
    "core/enum_names.hpp",
    "core/evaluation_result.hpp",
    "core/genes_file.hpp",
    "core/input_error.hpp",
    "core/model.hpp",
    "core/numbers.hpp",
    "core/rule_base.hpp",
    "core/rule_layout.hpp",
    "core/settings.hpp",
    "core/simulator.hpp",
    "core/text_file.hpp",
    # optimizer/: the job a command trains, the generations a progress
    # line is shown, and the workpiece sets a command draws and writes.
    "optimizer/generation_record.hpp",
    "optimizer/job.hpp",
    "optimizer/workpiece_generator.hpp",
    "optimizer/workpiece_set.hpp",
    # storage/: a results file opened and read, a lease's terms, the commit
    # interval, the clock that times and leases go by.
    "storage/clock.hpp",
    "storage/commit_interval.hpp",
    "storage/database.hpp",
    "storage/job_queue.hpp",
    "storage/lease.hpp",
    "storage/run_store.hpp",
    # service/: its entry points, for cli/ and python/ (service/ is directly
    # below api/).
    "service/batch_queue.hpp",
    "service/batch_scoring.hpp",
    "service/batch_worker.hpp",
    "service/cluster.hpp",
    "service/evaluator_factory.hpp",
    "service/held_out_scoring.hpp",
    "service/refinement_service.hpp",
    "service/rule_analysis.hpp",
    "service/run_lookup.hpp",
    "service/stop_signals.hpp",
    "service/training_service.hpp",
}

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.MULTILINE)


def allowed_roots(layer):
    """The include roots a layer's sources are compiled with."""
    roots = {layer}
    for below in LAYERS[layer]:
        roots |= allowed_roots(below)
    return roots


def sources(source, layer):
    """Every C++ source and header of a layer's folder: (path, text)."""
    for folder, _, names in sorted(os.walk(os.path.join(source, layer))):
        for name in sorted(names):
            if name.endswith((".cpp", ".hpp", ".h")):
                path = os.path.join(folder, name)
                yield os.path.relpath(path, source), open(path).read()


def check_roots(build, source, problems):
    """Each include root holds its one link; each source sees the roots its
    layer may. Returns how many sources of each layer the build compiles."""
    roots = os.path.join(build, "include-roots")
    layers = [
        layer for layer in LAYERS
        if layer not in OPTIONAL_LAYERS or os.path.isdir(os.path.join(roots, layer))
    ]
    for layer in layers:
        entries = os.listdir(os.path.join(roots, layer))
        if entries != [layer]:
            problems.append(f"include root {layer} holds {entries}, not just {layer}")

    commands = json.load(open(os.path.join(build, "compile_commands.json")))
    checked = {layer: 0 for layer in layers}
    for entry in commands:
        path = os.path.relpath(entry["file"], source)
        # A unity unit of several sources lies in the build tree, in its
        # library's folder there (build/core/CMakeFiles/...).
        in_build = os.path.relpath(entry["file"], build)
        layer = (in_build if not in_build.startswith("..") else path).split(os.sep)[0]
        if layer not in layers:
            continue
        seen = set(re.findall(r"-I\S*include-roots/(\w+)", entry["command"]))
        allowed = allowed_roots(layer)
        if seen != allowed:
            problems.append(f"{path} sees the roots {sorted(seen)}, not {sorted(allowed)}")
        checked[layer] += 1
    for layer, count in checked.items():
        if count == 0:
            problems.append(f"no source of {layer} in compile_commands.json")
    return checked


def check_links(source, layer, problems):
    """The layer's CMakeLists.txt links no library of a layer it may not see
    (in any scope: an INTERFACE link adds no root to its own sources)."""
    text = open(os.path.join(source, layer, "CMakeLists.txt")).read()
    for arguments in re.findall(r"target_link_libraries\(([^)]*)\)", text):
        for linked in re.findall(r"\bdeburr_(\w+)", " ".join(arguments.split()[1:])):
            if linked in LAYERS and linked not in allowed_roots(layer):
                problems.append(f"{layer}/CMakeLists.txt links deburr_{linked}: {layer}/ sees "
                                f"only {', '.join(sorted(allowed_roots(layer)))}")


def check_includes(path, text, problems):
    """Every layer header `path` includes is one its layer may include."""
    layer = path.split(os.sep)[0]
    for header in INCLUDE.findall(text):
        folder = header.split("/")[0] if "/" in header else layer
        if folder not in LAYERS or folder == layer:
            continue
        if folder not in allowed_roots(layer):
            problems.append(f"{path} includes {header}: {layer}/ sees only "
                            f"{', '.join(sorted(allowed_roots(layer)))}")
        elif (layer in FRONT_ENDS and folder not in LAYERS[layer]
              and header not in PUBLIC_HEADERS):
            below = "/, ".join(LAYERS[layer])
            problems.append(f"{path} includes {header}, which is neither of {below}/ (the layer "
                            f"directly below {layer}/) nor one of layers_test.py's PUBLIC_HEADERS")


def check_lifecycle(path, text, problems):
    """A front end's source includes no lifecycle header and names no
    lifecycle call."""
    for header in LIFECYCLE_HEADERS:
        if f'#include "{header}"' in text:
            problems.append(f"{path} includes {header}")
    code = re.sub(r"//.*", "", text)
    for symbol in LIFECYCLE_NAMES:
        if symbol in code:
            problems.append(f"{path} uses {symbol}")


def check_public_headers(source, included, problems):
    """Every header PUBLIC_HEADERS names exists, is no lifecycle header, and
    is one a front end includes."""
    for header in sorted(PUBLIC_HEADERS):
        if not os.path.isfile(os.path.join(source, header)):
            problems.append(f"PUBLIC_HEADERS names {header}, which does not exist")
        elif header in LIFECYCLE_HEADERS:
            problems.append(f"PUBLIC_HEADERS names {header}, a lifecycle header")
        elif header not in included:
            problems.append(f"PUBLIC_HEADERS names {header}, which no front end includes")


def main():
    build, source = sys.argv[1], sys.argv[2]
    problems = []
    checked = check_roots(build, source, problems)
    read = 0
    included = set()  # by the front ends
    for layer in LAYERS:
        check_links(source, layer, problems)
        for path, text in sources(source, layer):
            check_includes(path, text, problems)
            if layer in FRONT_ENDS:
                check_lifecycle(path, text, problems)
                included |= set(INCLUDE.findall(text))
            read += 1
    check_public_headers(source, included, problems)

    for p in problems:
        print(p)
    print(f"layers: {sum(checked.values())} sources' roots and {read} files' includes checked, "
          f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
