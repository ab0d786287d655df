# The 5 cm step (the built-in step:0.05) as an elevation raster: step-0.01.tif was written by
#   groundstar export step:0.05 -o step-0.01.tif
# (the top of each 1 cm column at its centre; GeoTIFF, float32). The kerb is a riser between
# two samples a centimetre apart; physics drives on Bullet's height field of the same
# samples. Plan and drive it:
#   groundstar sim examples/rasters/step-dem.yaml
name: step-dem
map:
  resolution_m: 0.01         # the raster's pixel: each column one quad of its surface
meshes:
  - file: step-0.01.tif      # .tif, .tiff or .asc; translation_m moves it (UTM to local)
start_m: [0.755, 1.005, 0.0]
goal_m: [4.505, 1.005, 0.05]
vehicle: ugv-small
