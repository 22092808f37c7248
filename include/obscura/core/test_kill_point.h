// SPDX-License-Identifier: Apache-2.0
/// @file test_kill_point.h
/// @brief Test hook for the crash-safety tests: named points at which the process can be made to
///        die by SIGKILL, as a crash or an OOM kill would, with no cleanup.
///
/// OBSCURA_TEST_KILL_AT=<point>:<n> makes the n-th pass (1-based) through the named point call
/// raise(SIGKILL). Unset (the normal case) a point costs one cached getenv. The points:
///  - frame_written            after a frame's dynamic.vdb (+ meshes) is on disk (stage_write.cc);
///  - checkpoint               at a checkpoint commit, after its map is saved and before
///                             tracks.csv and checkpoint.json (stage_write.cc);
///  - rename:<file name>       in WriteFileAtomically, after the temporary is complete and before
///                             it is renamed over <file name> (e.g. rename:occluder.ot,
///                             rename:dynamic.vdb, rename:checkpoint.json): "during a write".
/// Only tests set it (tests/pipeline/batch_crash_test.cc); it is not an option of any command.
#pragma once

#include <string_view>

namespace obscura {

/// Counts a pass through `point`; raises SIGKILL on the pass that OBSCURA_TEST_KILL_AT names.
void TestKillPoint(std::string_view point);

}  // namespace obscura
