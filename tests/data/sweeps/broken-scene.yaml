# A scene file that exists but cannot be loaded: a sweep records it as an error case.
map:
  resolution_m: -2
