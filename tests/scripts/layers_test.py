#!/usr/bin/python3
"""The layers point one way, and the build enforces it.

From the build's compile_commands.json: every source of a library is
compiled with the include roots of that library and the ones below it, and no
other (a program the build runs may see fewer); each root holds one link, to
its library's folder. The Python module (python/) is a
front end beside cli/: it sees core/ to api/ and itself, not cli/. From the
sources of the front ends, api/, cli/ and python/: no run lifecycle (no
evaluator, trainer, recorder, run creation or claim), only calls into
service/.

Usage: layers_test.py BUILD_DIR SOURCE_DIR
"""
import json
import os
import re
import sys

LAYERS = ["core", "optimizer", "storage", "service", "api", "cli"]

# Folders beside the stack, each on a layer of it: they see that layer, those
# below it and themselves.
SIDE_LAYERS = {"python": "api"}

# Programs the build runs, in a layer's folder but no part of its library:
# they may see fewer roots (their own layer's, and none above it).
BUILD_TOOLS = {"storage/fresh_schema_generator.cpp"}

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
]
LIFECYCLE_NAMES = [
    "ThreadPoolEvaluator", "MpiEvaluator", "TaskQueue", "Trainer", "RunRecorder", "RefinementRecorder",
    "make_optimizer", "create_run", "create_refinement", "claim(", "set_status(",
    "write_generation(", "resume_after(",
]


def allowed_roots(layer):
    """The include roots a layer's sources are compiled with."""
    base = SIDE_LAYERS.get(layer)
    if base is None:
        return set(LAYERS[: LAYERS.index(layer) + 1])
    return set(LAYERS[: LAYERS.index(base) + 1]) | {layer}


def main():
    build, source = sys.argv[1], sys.argv[2]
    problems = []
    roots = os.path.join(build, "include-roots")
    # A side layer a build leaves out (the sanitized builds have no Python
    # module) has no include root there.
    layers = LAYERS + [s for s in SIDE_LAYERS if os.path.isdir(os.path.join(roots, s))]
    for layer in layers:
        entries = os.listdir(os.path.join(roots, layer))
        if entries != [layer]:
            problems.append(f"include root {layer} holds {entries}, not just {layer}")

    commands = json.load(open(os.path.join(build, "compile_commands.json")))
    checked = {layer: 0 for layer in layers}
    for entry in commands:
        path = os.path.relpath(entry["file"], source)
        layer = path.split(os.sep)[0]
        if layer not in layers:
            continue
        seen = set(re.findall(r"-I\S*include-roots/(\w+)", entry["command"]))
        allowed = allowed_roots(layer)
        if seen != allowed and not (path in BUILD_TOOLS and layer in seen and seen <= allowed):
            problems.append(f"{path} sees the roots {sorted(seen)}, not {sorted(allowed)}")
        checked[layer] += 1
    for layer, count in checked.items():
        if count == 0:
            problems.append(f"no source of {layer} in compile_commands.json")

    for front_end in FRONT_ENDS:
        folder = os.path.join(source, front_end)
        for name in sorted(os.listdir(folder)):
            if not name.endswith((".cpp", ".hpp")):
                continue
            text = open(os.path.join(folder, name)).read()
            for header in LIFECYCLE_HEADERS:
                if f'#include "{header}"' in text:
                    problems.append(f"{front_end}/{name} includes {header}")
            code = re.sub(r"//.*", "", text)
            for symbol in LIFECYCLE_NAMES:
                if symbol in code:
                    problems.append(f"{front_end}/{name} uses {symbol}")

    for p in problems:
        print(p)
    print(f"layers: {sum(checked.values())} sources checked, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
