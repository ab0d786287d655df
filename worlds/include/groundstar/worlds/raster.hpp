#pragma once
// Elevation rasters (DEMs): GeoTIFF (.tif, .tiff) and ESRI ASCII grids (.asc), through GDAL
// (linked privately). A raster becomes a height field: a ground surface, solid below, with
// its resolution and extent from the raster and no ground where it has no data.

#include <filesystem>
#include <string>

#include "groundstar/common/files.hpp"
#include "groundstar/worlds/columns.hpp"
#include "groundstar/worlds/height_field.hpp"

namespace groundstar::worlds {

/// Whether `file` is read as an elevation raster: a .tif, .tiff or .asc (by its name).
[[nodiscard]] bool is_raster_file(const std::filesystem::path& file);

struct RasterReadOptions {
  int band = 1;  ///< the band holding the heights, >= 1
};

/// Rasters with more samples than this are refused (1 GB of heights).
inline constexpr std::uint64_t kMaxRasterSamples = 250'000'000;

/// Reads an elevation raster inside `reach` (GDAL's GTiff and AAIGrid drivers only, so a file
/// cannot make GDAL open another; sidecars such as .prj beside it are read). Samples are
/// pixel centres, heights in metres; rows run north to south in the file and +y in the field.
/// Throws InputError naming the file and the fault: not a raster GDAL reads, no
/// georeference, a rotated or non-square grid, a geographic (degrees) or non-metre CRS, no
/// such band, fewer than 2 x 2 samples or more than kMaxRasterSamples, no sample with data.
[[nodiscard]] HeightField read_raster(const std::filesystem::path& file, const files::Reach& reach,
                                      const std::string& name,
                                      const RasterReadOptions& options = {});

struct RasterWriteOptions {
  /// Columns with no occupied cell: at the floor plane (the grid's bottom) when true, else
  /// no data.
  bool floor = false;
};

/// Writes the top of each column of `columns` (metres: the top face of its highest run) as a
/// raster of one sample per column at its centre: GeoTIFF (.tif, .tiff, float32) or an ASCII
/// grid (.asc), north up, no data -9999, no CRS (the grid's own metric frame). Appears whole or
/// not at all. Throws InputError naming `file` when GDAL cannot write it.
void write_raster(const std::filesystem::path& file, const ColumnOccupancy& columns,
                  const RasterWriteOptions& options = {});

}  // namespace groundstar::worlds
