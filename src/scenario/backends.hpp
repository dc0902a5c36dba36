#pragma once
// The scenario backends built into the library (one per example agent).
namespace droidlet::scenario {
/// Registers every built-in backend ("voxel", "locobot", "habitat" as they exist).
void register_builtin_backends();
}  // namespace droidlet::scenario
