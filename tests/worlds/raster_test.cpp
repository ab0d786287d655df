#include "groundstar/worlds/raster.hpp"

#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <string>

#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/scene.hpp"
#include "groundstar/worlds/voxel_grid.hpp"
#include "groundstar/worlds/voxelizer.hpp"
#include "support/test_util.hpp"

namespace groundstar::worlds {
namespace {

using ::groundstar::testing::FailsWith;

class Rasters : public ::groundstar::testing::TempDirTest {
 protected:
  // A GeoTIFF written by GDAL itself, north up unless `gt` says otherwise; `epsg` 0: no CRS.
  std::filesystem::path tiff(const std::string& name, int nx, int ny, const std::vector<float>& z,
                             const double* gt, int epsg = 0, double nodata = NAN) {
    GDALAllRegister();
    const auto p = dir_ / name;
    std::filesystem::create_directories(p.parent_path());
    GDALDatasetH ds =
        GDALCreate(GDALGetDriverByName("GTiff"), p.c_str(), nx, ny, 1, GDT_Float32, nullptr);
    if (gt) GDALSetGeoTransform(ds, const_cast<double*>(gt));
    if (epsg) {
      OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
      OSRImportFromEPSG(srs, epsg);
      GDALSetSpatialRef(ds, srs);
      OSRDestroySpatialReference(srs);
    }
    GDALRasterBandH band = GDALGetRasterBand(ds, 1);
    if (!std::isnan(nodata)) GDALSetRasterNoDataValue(band, nodata);
    EXPECT_EQ(GDALRasterIO(band, GF_Write, 0, 0, nx, ny, const_cast<float*>(z.data()), nx, ny,
                           GDT_Float32, 0, 0),
              CE_None);
    GDALClose(ds);
    return p;
  }
  HeightField read(const std::filesystem::path& p) {
    return read_raster(p, files::Reach::of_file(p), p.string());
  }
};

TEST_F(Rasters, AGeoTiffsRowsRunSouthAndItsSamplesAreThePixelCentres) {
  // 3 x 2 pixels of 0.5 m, the north-west corner at (100, 20): row 0 is the north row.
  const double gt[6] = {100.0, 0.5, 0.0, 20.0, 0.0, -0.5};
  const HeightField f = read(tiff("a.tif", 3, 2, {1, 2, 3, 4, 5, 6}, gt));
  EXPECT_EQ(f.nx, 3);
  EXPECT_EQ(f.ny, 2);
  EXPECT_DOUBLE_EQ(f.x0_m, 100.25);
  EXPECT_DOUBLE_EQ(f.y0_m, 19.25);  // the south row's centres
  EXPECT_DOUBLE_EQ(f.dx_m, 0.5);
  EXPECT_DOUBLE_EQ(f.dy_m, 0.5);
  EXPECT_FLOAT_EQ(f.z(0, 0), 4.0f);  // south-west
  EXPECT_FLOAT_EQ(f.z(2, 1), 3.0f);  // north-east
}

TEST_F(Rasters, NoDataIsNoGroundAndAHoleInTheSurface) {
  const double gt[6] = {0.0, 1.0, 0.0, 3.0, 0.0, -1.0};
  const HeightField f = read(tiff("n.tif", 3, 3, {1, 1, 1, 1, -9999, 1, 1, 1, 1}, gt, 0, -9999));
  EXPECT_TRUE(std::isnan(f.z(1, 1)));
  int triangles = 0;
  f.for_each_triangle(0, 3, 0, 3,
                      [&](const Vec3&, const Vec3&, const Vec3&, float) { ++triangles; });
  EXPECT_EQ(triangles, 2);  // of 8: only those without the centre, two of the corner quads
}

TEST_F(Rasters, WrittenAndReadBackTheTopsAreTheColumnsTops) {
  const World w = builtin_scene("step:0.05");
  const ColumnOccupancy cols = voxelize_columns(w);
  for (const char* name : {"step.tif", "step.asc"}) {
    const auto p = dir_ / name;
    RasterWriteOptions o;
    o.floor = true;
    write_raster(p, cols, o);
    const HeightField f = read(p);
    ASSERT_EQ(f.nx, cols.nx());
    ASSERT_EQ(f.ny, cols.ny());
    EXPECT_NEAR(f.dx_m, w.grid.resolution_m, 1e-12);
    for (int y = 0; y < f.ny; y += 7) {
      for (int x = 0; x < f.nx; x += 5) {
        const auto c = cols.column(x, y);
        const double top =
            w.grid.origin_m.z() + w.grid.resolution_m * (c.empty() ? 0 : c.back().z_end);
        ASSERT_NEAR(f.z(x, y), top, 1e-6) << name << " " << x << " " << y;
        const Vec3 v = f.vertex(x, y);
        EXPECT_NEAR(v.x(), w.grid.cell_center({x, y, 0}).x(), 1e-9);
        EXPECT_NEAR(v.y(), w.grid.cell_center({x, y, 0}).y(), 1e-9);
      }
    }
  }
}

TEST(HeightFields, VoxeliseAsTheirTrianglesDoAsASolidMesh) {
  // Rolling ground with a hole: the tiled voxeliser, the dense one and the same triangles as
  // a mesh part give the same cells.
  HeightField f;
  f.source = "field";
  f.nx = 150;
  f.ny = 90;
  f.x0_m = -3.1;
  f.y0_m = 1.7;
  f.dx_m = 0.07;
  f.dy_m = 0.05;
  for (int j = 0; j < f.ny; ++j) {
    for (int i = 0; i < f.nx; ++i) {
      const bool hole = std::hypot(i - 60, j - 40) < 6;
      f.z_m.push_back(hole ? NAN : float(0.4 * std::sin(i * 0.09) + 0.3 * std::cos(j * 0.13)));
    }
  }
  World w;
  w.source = "field";
  w.fields.push_back(f);
  w.grid = fit_grid(w.geometry_bounds(), 0.05, 0.2, "field");
  World m = w;
  m.fields.clear();
  TriangleMesh mesh;
  f.for_each_triangle(0, f.nx, 0, f.ny, [&](const Vec3& a, const Vec3& b, const Vec3& c, float) {
    const auto v = std::uint32_t(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), {a, b, c});
    mesh.triangles.push_back({v, v + 1, v + 2});
  });
  m.add_part(mesh, "mesh", true);
  const ColumnOccupancy cols = voxelize_columns(w);
  EXPECT_EQ(to_columns(voxelize(w)), cols);
  const ColumnOccupancy as_mesh = voxelize_columns(m);
  for (int y = 0; y < cols.ny(); ++y) {
    for (int x = 0; x < cols.nx(); ++x) {
      const auto a = cols.column(x, y), b = as_mesh.column(x, y);
      ASSERT_EQ(a.size(), b.size()) << x << " " << y;
      for (std::size_t k = 0; k < a.size(); ++k) {
        ASSERT_EQ(a[k].z_begin, b[k].z_begin);
        ASSERT_EQ(a[k].z_end, b[k].z_end);
      }
    }
  }
}

TEST(HeightFields, AGroundOnACellFaceMakesNoCellAboveIt) {
  // 0.3 as a float is 0.30000001: the ground lies on the face 26 cells above z = -1, as the
  // mesh of that ground does, not one cell higher.
  HeightField f;
  f.nx = f.ny = 10;
  f.dx_m = f.dy_m = 0.05;
  f.z_m.assign(100, 0.3f);
  World w;
  w.source = "field";
  w.fields.push_back(f);
  w.grid.origin_m = Vec3(-0.5, -0.5, -1.0);
  w.grid.resolution_m = 0.05;
  w.grid.size_cells = {30, 30, 40};
  const ColumnOccupancy cols = voxelize_columns(w);
  ASSERT_EQ(cols.column(12, 12).size(), 1u);
  EXPECT_EQ(cols.column(12, 12)[0].z_end, 26);
  EXPECT_EQ(cols.column(12, 12)[0].z_begin, 0);
}

TEST(HeightFields, SlopesAreHornsAndAKerbsFacetIsARiser) {
  HeightField f;
  f.nx = 40;
  f.ny = 40;
  f.dx_m = f.dy_m = 0.05;
  // A 20 deg ramp along x.
  for (int j = 0; j < f.ny; ++j) {
    for (int i = 0; i < f.nx; ++i) f.z_m.push_back(float(std::tan(0.349066) * 0.05 * i));
  }
  EXPECT_NEAR(f.slope_rad(20, 20), 0.349066, 1e-4);
  // A 5 cm kerb between two samples 1 cm apart: a 79 deg facet, counted as vertical.
  HeightField k = f;
  k.dx_m = k.dy_m = 0.01;
  for (int j = 0; j < k.ny; ++j) {
    for (int i = 0; i < k.nx; ++i) k.z_m[std::size_t(j * k.nx + i)] = i < 20 ? 0.0f : 0.05f;
  }
  int risers = 0;
  k.for_each_triangle(19, 20, 0, k.ny, [&](const Vec3&, const Vec3&, const Vec3&, float s) {
    risers += std::abs(s - 1.5707963f) < 1e-5f;
  });
  EXPECT_EQ(risers, 2 * (k.ny - 1));
}

TEST_F(Rasters, ASceneItemMovesTheRasterAndBareFilesPlanAtTheirPixel) {
  const double gt[6] = {500000.0, 1.0, 0.0, 4000010.0, 0.0, -1.0};
  tiff("maps/dem.tif", 10, 10, std::vector<float>(100, 250.0f), gt);
  const auto scene = write("s.yaml",
                           "map: {resolution_m: 0.5}\n"
                           "meshes:\n"
                           "  - {file: maps/dem.tif, translation_m: [-500000, -4000000, -250]}\n");
  const World w = load_world(scene.string());
  ASSERT_EQ(w.fields.size(), 1u);
  EXPECT_DOUBLE_EQ(w.fields[0].x0_m, 0.5);
  EXPECT_DOUBLE_EQ(w.fields[0].y0_m, 0.5);
  EXPECT_FLOAT_EQ(w.fields[0].z(3, 3), 0.0f);
  const World bare = load_world((dir_ / "maps/dem.tif").string());
  EXPECT_DOUBLE_EQ(bare.grid.resolution_m, 1.0);
  const auto bad =
      write("b.yaml", "map: {resolution_m: 0.5}\nmeshes:\n  - {file: maps/dem.tif, band: 2}\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_world(bad.string()); },
                        {"b.yaml", "meshes[0].file", "band 2 of a raster with 1 band(s)"}));
}

TEST_F(Rasters, RastersThatAreNotMetricGroundAreRefusedWithTheirFault) {
  const std::vector<float> z(16, 1.0f);
  const double gt[6] = {0.0, 1.0, 0.0, 4.0, 0.0, -1.0};
  const auto none = tiff("none.tif", 4, 4, z, nullptr);
  EXPECT_TRUE(FailsWith([&] { (void)read(none); }, {"none.tif", "no georeference"}));
  const double rotated_gt[6] = {0.0, 1.0, 0.2, 4.0, 0.1, -1.0};
  const auto rotated = tiff("rot.tif", 4, 4, z, rotated_gt);
  EXPECT_TRUE(FailsWith([&] { (void)read(rotated); }, {"rot.tif", "rotated"}));
  const auto degrees = tiff("wgs84.tif", 4, 4, z, gt, 4326);
  EXPECT_TRUE(FailsWith([&] { (void)read(degrees); }, {"wgs84.tif", "geographic (degrees)"}));
  const auto feet = tiff("feet.tif", 4, 4, z, gt, 2227);  // California zone 3, US feet
  EXPECT_TRUE(FailsWith([&] { (void)read(feet); }, {"feet.tif", "not metres"}));
  const auto empty = tiff("empty.tif", 4, 4, std::vector<float>(16, -1.0f), gt, 0, -1.0);
  EXPECT_TRUE(FailsWith([&] { (void)read(empty); }, {"empty.tif", "no sample has data"}));
  const auto junk = write("junk.tif", "II*\\0 this is not a tiff");
  EXPECT_TRUE(FailsWith([&] { (void)read(junk); }, {"junk.tif", "not a raster GDAL reads"}));
  const auto asc =
      write("short.asc", "ncols 4\nnrows 4\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3 4\n5 6\n");
  EXPECT_TRUE(FailsWith([&] { (void)read(asc); }, {"short.asc"}));
  const auto utm = tiff("utm.tif", 4, 4, z, gt, 32633);  // metres: accepted
  EXPECT_EQ(read(utm).nx, 4);
}

}  // namespace
}  // namespace groundstar::worlds
