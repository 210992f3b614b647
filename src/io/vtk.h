// ParaView output written by hand (docs/decisions/0003-hand-written-vtk.md): one VTK XML PolyData
// file (.vtp) per frame for the discs, one for the contact network, and a .pvd collection that
// lists them with their times as parts 0 and 1 of each time step.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "qs/world.h"

namespace qs::io {

// Discs as vertices at their centres, with point data radius, velocity, angular_velocity,
// coordination (closed contacts), bonds (bonded contacts), id and dynamic (1 dynamic, 0
// prescribed).
std::string particles_vtp(const World& world);

// Contacts of the last step that carry a force or a bond, as lines from the centre of disc a
// along the normal to the centre of b (or the contact point on a wall), with cell data
// normal_force, tangential_force, rolling_torque, bonded, gap, and the pair: a (a disc) and b (a
// disc, or -1 - w for wall w).
std::string contacts_vtp(const World& world);

struct FrameRecord {
  std::uint64_t step = 0;
  double time = 0.0;
  friend bool operator==(const FrameRecord&, const FrameRecord&) = default;
};

// File names of frame `index` relative to the run folder.
std::string particles_frame_name(std::size_t index);
std::string contacts_frame_name(std::size_t index);

// The series.pvd collection of every frame so far.
std::string pvd_collection(const std::vector<FrameRecord>& frames);

// Writes frame number frames.size() of `world` into `folder` (both VTP files, atomically), adds
// it to `frames` and writes series.pvd again. Throws std::runtime_error on I/O failure.
void write_frame(const std::filesystem::path& folder, const World& world,
                 std::vector<FrameRecord>& frames);
// Whether an output written every `interval` of simulated time (0: never) is due at time t: at a
// moment the caller offers (`offered`: a new series sample) once t has reached `next`, or at the
// `last` step when the last one (at time `written`; -1 for none) is older. When due, `next`
// moves past t.
bool output_due(double interval, double& next, double t, bool offered, bool last, double written);
// Removes the frame files from number `kept` on (written after a checkpoint) and writes
// series.pvd for the first `kept`.
void trim_frames(const std::filesystem::path& folder, const std::vector<FrameRecord>& kept);

// The data arrays of a VTP file this writer wrote, by name ("Points" included), each flattened
// (components in order). Throws InputError naming `name` when the text is not such a file.
std::map<std::string, std::vector<double>> read_vtp_arrays(std::string_view text,
                                                           const std::string& name);

}  // namespace qs::io
