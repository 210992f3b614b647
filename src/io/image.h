// PNG snapshots drawn with cairo: discs coloured by a chosen field, walls in grey, bonds or
// force chains as lines, and a caption with the time and the field's scale.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include "io/scene.h"
#include "qs/world.h"

namespace qs::io {

// x_min, y_min, x_max, y_max around the discs and segment walls, with a margin.
std::array<double, 4> automatic_view(const World& world);

// "images/image_000012.png": snapshot `index` of a run folder.
std::string image_file_name(std::uint64_t index);

// Writes the PNG atomically. Throws std::runtime_error when cairo fails.
void write_png(const std::filesystem::path& path, const World& world, ImageField field,
               int width_pixels, const std::array<double, 4>& view);

}  // namespace qs::io
