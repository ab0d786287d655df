map: {resolution_m: 0.5}
meshes:
  - {file: raster_good.asc, band: 3}
