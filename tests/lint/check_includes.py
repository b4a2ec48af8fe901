#!/usr/bin/env python3
"""The include rules of ARCHITECTURE.md, checked (ctest `include_rules`, so CI runs it).

Every target exports the repository root as its include path, so nothing in the compiler stops
`vehicle/planning` from including `vehicle/sim/...`; this script does. For each module folder it
reads every `#include "..."` / `<...>` of its .h and .cpp files and fails, naming file and line,
when one reaches a module the table below does not allow, or when a public header (.h) includes a
heavy third-party header (PCL, Ceres, OpenCV, Embree, Cyclone DDS, Civetweb, OctoMap, yaml-cpp,
spdlog, nlohmann): those stay in the .cpp files of the module that owns them.
  tests/lint/check_includes.py [repo root]      exit 0 clean, 1 violations, 2 unknown folder
"""
import pathlib
import re
import sys

COMMON_BASE = ("common/math", "common/types", "common/params", "common/cli", "common/yaml",
               "common/log", "common/time", "common/text")
# The onboard libraries: no simulator, no transport, no ground, no DDS (the seams in ARCHITECTURE.md).
ONBOARD = {
    "vehicle/estimation": COMMON_BASE,
    "vehicle/mapping": COMMON_BASE + ("common/map_codec",),
    "vehicle/planning": COMMON_BASE + ("vehicle/mapping",),
    "vehicle/control": COMMON_BASE,
    "vehicle/mission": COMMON_BASE + ("vehicle/mapping", "vehicle/planning", "vehicle/control"),
    # The scheduler: every onboard module, run on the airframe seams, still no simulator.
    "vehicle/onboard": COMMON_BASE + ("vehicle/estimation", "vehicle/mapping", "vehicle/planning",
                                      "vehicle/control", "vehicle/mission"),
}
SIM = ("vehicle/sim/world", "vehicle/sim/physics", "vehicle/sim/sensors", "vehicle/sim/faults",
       "vehicle/sim/flight_controller", "vehicle/sim/worldgen")
ALLOWED = {
    "common/math": (),
    "common/time": (),
    "common/yaml": (),
    "common/log": (),
    "common/text": ("common/math",),
    "common/cli": ("common/yaml", "common/text"),
    "common/types": ("common/math",),
    "common/params": ("common/cli", "common/yaml", "common/text"),
    "common/map_codec": ("common/math",),
    "common/messages": ("common/math", "common/types", "common/map_codec"),  # the DDS adapter
    **ONBOARD,
    # The simulator: the world and the hardware it stands in for, never the onboard software.
    **{s: COMMON_BASE + SIM for s in SIM},
    "vehicle/transport": COMMON_BASE + ("common/messages", "common/map_codec"),
    # The one adapter that wires everything to the simulator and the transport.
    "vehicle/app": ("common/", "vehicle/"),
    "ground": ("common/", "ground/"),
}
HEAVY = re.compile(r"^(pcl|ceres|opencv2|embree3|dds|civetweb|octomap|yaml-cpp|spdlog|nlohmann)\b"
                   r"|^tunnelfly_msgs\.h$")
# Never in an onboard library, not even in a .cpp: the transport, the web server, the simulator's
# ray caster (the generated DDS types too).
ONBOARD_NEVER = re.compile(r"^(dds|civetweb|embree3)\b|^tunnelfly_msgs\.h$")
MIN_FILES = 150  # far fewer means a wrong root: fail rather than pass on nothing
# Public headers allowed a heavy include, each with its reason.
HEAVY_HEADER_EXCEPTIONS = {
    "common/messages/wire.h": "the DDS adapter's own header; linked privately by transport/ground",
}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')
PROJECT_ROOTS = ("common/", "vehicle/", "ground/", "tests/", "web/")


def module_of(rel):
    """The longest module folder of ALLOWED that contains rel (a path relative to the root)."""
    best = None
    for m in ALLOWED:
        if rel.startswith(m + "/") and (best is None or len(m) > len(best)):
            best = m
    return best


def resolve(root, path, inc):
    """A quoted include relative to the including file, as a path from the root (or None)."""
    candidate = (path.parent / inc).resolve()
    try:
        return candidate.relative_to(root).as_posix() if candidate.is_file() else None
    except ValueError:
        return None


def check_file(root, path, module):
    rel = path.relative_to(root).as_posix()
    allowed = (module + "/",) + tuple(a if a.endswith("/") else a + "/" for a in ALLOWED[module])
    problems = []
    for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
        m = INCLUDE.match(line)
        if not m:
            continue
        inc = m.group(1)
        if not inc.startswith(PROJECT_ROOTS) and '"' in line:
            inc = resolve(root, path, inc) or inc  # "../sim/world/world.h" is vehicle/sim/...
        if module in ONBOARD and ONBOARD_NEVER.match(inc):
            problems.append(f"{rel}:{n}: onboard library {module} includes <{inc}>: no DDS, web "
                            "server or simulator code onboard (the app wires them)")
        elif inc.startswith(PROJECT_ROOTS):
            if not inc.startswith(allowed):
                problems.append(f"{rel}:{n}: {module} may not include \"{inc}\" "
                                f"(allowed: {', '.join(sorted(allowed))})")
        elif path.suffix == ".h" and HEAVY.match(inc) and rel not in HEAVY_HEADER_EXCEPTIONS:
            problems.append(f"{rel}:{n}: public header includes <{inc}>: heavy headers stay in "
                            f"the .cpp files of {module}")
    return problems


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else
                        pathlib.Path(__file__).resolve().parents[2]).resolve()
    problems, files = [], 0
    for top in ("common", "vehicle", "ground"):
        for path in sorted((root / top).rglob("*")):
            if path.suffix not in (".h", ".cpp") or not path.is_file():
                continue
            rel = path.relative_to(root).as_posix()
            module = module_of(rel)
            if module is None:
                print(f"check_includes: {rel} is in no module of the table: add its folder")
                return 2
            files += 1
            problems += check_file(root, path, module)
    for p in problems:
        print(p)
    print(f"check_includes: {files} files, {len(problems)} forbidden includes")
    if files < MIN_FILES:
        print(f"check_includes: only {files} source files under {root} (expected >= {MIN_FILES})")
        return 2
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
