// Elevation rasters through GDAL: read from the file's bytes in GDAL's memory file system (so
// GDAL opens nothing beside what the world may read), written there and moved into place.

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <thread>

#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/worlds/raster.hpp"

namespace groundstar::worlds {
namespace {

namespace fs = std::filesystem;

void register_drivers() {
  static std::once_flag once;  // GDAL's driver table is process-wide: fill it once
  std::call_once(once, [] { GDALAllRegister(); });
}

// GDAL reports through a process-wide handler; this thread's errors are kept quiet and the
// last message is read back for the user's one line.
class QuietErrors {
 public:
  QuietErrors() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietErrors() { CPLPopErrorHandler(); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  /// GDAL's last message, `memory` (the memory file's name) read as `name`.
  static std::string last(const std::string& memory = {}, const std::string& name = {}) {
    const char* m = CPLGetLastErrorMsg();
    std::string s = m ? m : "";
    for (std::size_t at; !memory.empty() && (at = s.find(memory)) != std::string::npos;) {
      s.replace(at, memory.size(), name);
    }
    if (s.size() > 200) s = s.substr(0, 200) + "...";
    for (char& c : s) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    return s.empty() ? "" : " (" + s + ")";
  }
};

// A name in GDAL's memory file system no other thread or process uses.
std::string memory_path(const std::string& ext) {
  std::ostringstream os;
  os << "/vsimem/groundstar_" << std::this_thread::get_id() << ext;
  return os.str();
}

struct Dataset {
  GDALDatasetH h = nullptr;
  ~Dataset() {
    if (h) GDALClose(h);
  }
};

// The file's bytes as a memory file while it is alive.
struct MemoryFile {
  std::string path;
  MemoryFile(std::string p, const std::string& bytes) : path(std::move(p)) {
    VSILFILE* f = VSIFileFromMemBuffer(path.c_str(),
                                       reinterpret_cast<GByte*>(const_cast<char*>(bytes.data())),
                                       vsi_l_offset(bytes.size()), FALSE);
    if (f) VSIFCloseL(f);
  }
  ~MemoryFile() { VSIUnlink(path.c_str()); }
};

}  // namespace

bool is_raster_file(const fs::path& file) {
  const std::string ext = files::extension_of(file);
  return ext == ".tif" || ext == ".tiff" || ext == ".asc";
}

HeightField read_raster(const fs::path& file, const files::Reach& reach, const std::string& name,
                        const RasterReadOptions& options) {
  if (!reach.contains(file)) {
    throw InputError(name + ": outside the folders the world may read (" + reach.describe() +
                     "); --allow-dir adds one");
  }
  const std::string bytes =
      files::read_input_file(file, std::uintmax_t(kMaxRasterSamples) * 4 + (1u << 20), name);
  register_drivers();
  const QuietErrors quiet;
  const MemoryFile memory(memory_path(files::extension_of(file)), bytes);
  const char* const drivers[] = {"GTiff", "AAIGrid", nullptr};
  Dataset ds;
  ds.h =
      GDALOpenEx(memory.path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, drivers, nullptr, nullptr);
  if (!ds.h) {
    throw InputError(name + ": not a raster GDAL reads as GeoTIFF or an ASCII grid" +
                     QuietErrors::last(memory.path, name));
  }
  double gt[6];
  if (GDALGetGeoTransform(ds.h, gt) != CE_None) {
    throw InputError(name +
                     ": the raster has no georeference (no geotransform: where it lies "
                     "and how large a pixel is)");
  }
  if (gt[2] != 0.0 || gt[4] != 0.0) {
    throw InputError(name +
                     ": the raster is rotated (geotransform terms 2 and 4 are not 0); "
                     "warp it north-up first (gdalwarp)");
  }
  const double dx = gt[1], dy = std::abs(gt[5]);
  if (!(dx > 0.0 && std::isfinite(dx) && dy > 0.0 && std::isfinite(dy) && gt[5] != 0.0)) {
    std::ostringstream os;
    os << name << ": pixel size " << gt[1] << " x " << gt[5] << ": must be non-zero and finite";
    throw InputError(os.str());
  }
  if (OGRSpatialReferenceH srs = GDALGetSpatialRef(ds.h)) {
    if (OSRIsGeographic(srs)) {
      throw InputError(name +
                       ": the raster's CRS is geographic (degrees); reproject it to a "
                       "metric one (gdalwarp -t_srs EPSG:326xx for UTM)");
    }
    const double unit = OSRGetLinearUnits(srs, nullptr);
    if (OSRIsProjected(srs) && std::abs(unit - 1.0) > 1e-9) {
      std::ostringstream os;
      os << name << ": the raster's CRS is in units of " << unit
         << " m, not metres; reproject it to a metric one (gdalwarp)";
      throw InputError(os.str());
    }
  }
  const int nx = GDALGetRasterXSize(ds.h), ny = GDALGetRasterYSize(ds.h);
  const int bands = GDALGetRasterCount(ds.h);
  if (options.band < 1 || options.band > bands) {
    throw InputError(name + ": band " + std::to_string(options.band) + " of a raster with " +
                     std::to_string(bands) + " band(s)");
  }
  if (nx < 2 || ny < 2 || std::uint64_t(nx) * std::uint64_t(ny) > kMaxRasterSamples) {
    throw InputError(name + ": " + std::to_string(nx) + " x " + std::to_string(ny) +
                     " samples: must be at least 2 x 2 and at most " +
                     std::to_string(kMaxRasterSamples));
  }
  GDALRasterBandH band = GDALGetRasterBand(ds.h, options.band);
  HeightField f;
  f.source = name;
  f.nx = nx;
  f.ny = ny;
  f.dx_m = dx;
  f.dy_m = dy;
  f.x0_m = gt[0] + 0.5 * gt[1];
  // Rows of a north-up raster run south; the field's j runs north (+y).
  const bool north_up = gt[5] < 0.0;
  f.y0_m = north_up ? gt[3] + (ny - 0.5) * gt[5] : gt[3] + 0.5 * gt[5];
  f.z_m.resize(std::size_t(nx) * std::size_t(ny));
  if (GDALRasterIO(band, GF_Read, 0, 0, nx, ny, f.z_m.data(), nx, ny, GDT_Float32, 0, 0) !=
      CE_None) {
    throw InputError(name + ": the heights cannot be read" + QuietErrors::last(memory.path, name));
  }
  if (north_up) {
    for (int j = 0; j < ny / 2; ++j) {
      std::swap_ranges(f.z_m.begin() + std::ptrdiff_t(j) * nx,
                       f.z_m.begin() + std::ptrdiff_t(j + 1) * nx,
                       f.z_m.begin() + std::ptrdiff_t(ny - 1 - j) * nx);
    }
  }
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &has_nodata);
  std::size_t valid = 0;
  for (float& z : f.z_m) {
    if (has_nodata && (double(z) == nodata || float(nodata) == z)) z = NAN;
    if (std::isfinite(z) && std::abs(z) > 1e6f) {
      throw InputError(name + ": a height of " + std::to_string(z) + " m, beyond 1e6 m");
    }
    if (std::isfinite(z)) ++valid;
  }
  if (valid == 0) throw InputError(name + ": no sample has data");
  if (!(std::abs(f.x0_m) < 1e7 && std::abs(f.y0_m) < 1e7 && std::abs(f.x0_m + dx * nx) < 1e7 &&
        std::abs(f.y0_m + dy * ny) < 1e7)) {
    throw InputError(name + ": the raster lies beyond 1e7 m of the origin");
  }
  return f;
}

void write_raster(const fs::path& file, const ColumnOccupancy& columns,
                  const RasterWriteOptions& options) {
  const std::string ext = files::extension_of(file);
  if (!is_raster_file(file)) {
    throw InputError(file.string() + ": an elevation raster is written as .tif, .tiff or .asc");
  }
  register_drivers();
  const QuietErrors quiet;
  const GridSpec& g = columns.spec();
  const int nx = columns.nx(), ny = columns.ny();
  constexpr float kNoData = -9999.0f;
  std::vector<float> rows(std::size_t(nx) * std::size_t(ny));
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const auto col = columns.column(x, y);
      float z = options.floor ? float(g.origin_m.z()) : kNoData;
      if (!col.empty()) z = float(g.origin_m.z() + g.resolution_m * col.back().z_end);
      rows[std::size_t(ny - 1 - y) * std::size_t(nx) + std::size_t(x)] = z;  // north up
    }
  }
  const std::string path = memory_path(ext);
  const auto fail = [&](const char* what) {
    VSIUnlink(path.c_str());
    return InputError(file.string() + ": GDAL cannot " + what + QuietErrors::last());
  };
  {
    // AAIGrid has no Create: build in memory, then copy (GeoTIFF the same way: one path).
    GDALDriverH mem = GDALGetDriverByName("MEM");
    Dataset src;
    src.h = GDALCreate(mem, "", nx, ny, 1, GDT_Float32, nullptr);
    if (!src.h) throw fail("make the raster");
    double gt[6] = {g.origin_m.x(), g.resolution_m, 0.0, g.origin_m.y() + g.resolution_m * ny, 0.0,
                    -g.resolution_m};
    GDALSetGeoTransform(src.h, gt);
    GDALRasterBandH band = GDALGetRasterBand(src.h, 1);
    GDALSetRasterNoDataValue(band, double(kNoData));
    if (GDALRasterIO(band, GF_Write, 0, 0, nx, ny, rows.data(), nx, ny, GDT_Float32, 0, 0) !=
        CE_None) {
      throw fail("fill the raster");
    }
    GDALDriverH out = GDALGetDriverByName(ext == ".asc" ? "AAIGrid" : "GTiff");
    Dataset dst;
    // Heights to a float's precision in an ASCII grid (not 0.050000000745058059692);
    // a GeoTIFF compressed.
    const char* const asc_options[] = {"SIGNIFICANT_DIGITS=7", nullptr};
    const char* const tif_options[] = {"COMPRESS=DEFLATE", nullptr};
    dst.h = GDALCreateCopy(out, path.c_str(), src.h, FALSE,
                           const_cast<char**>(ext == ".asc" ? asc_options : tif_options), nullptr,
                           nullptr);
    if (!dst.h) throw fail("write the raster");
  }
  vsi_l_offset size = 0;
  GByte* data = VSIGetMemFileBuffer(path.c_str(), &size, FALSE);
  if (!data) throw fail("write the raster");
  const std::string bytes(reinterpret_cast<const char*>(data), std::size_t(size));
  VSIUnlink(path.c_str());
  // AAIGrid also writes a .prj only with a CRS (none here) and an .aux.xml with statistics
  // (none): the raster is one file.
  VSIUnlink((path.substr(0, path.size() - ext.size()) + ".prj").c_str());
  VSIUnlink((path + ".aux.xml").c_str());
  write_file_atomic(file, bytes);
}

}  // namespace groundstar::worlds
