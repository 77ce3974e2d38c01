irbl_core_module(cell SOURCES
  ball_centroid.cpp beta_rule.cpp cell.cpp obstacle_escape.cpp cell_params.cpp cell_samples.cpp cwvd.cpp density_centroid.cpp
  field_of_view.cpp heading_rule.cpp projection.cpp sensor_band.cpp separating_halfspaces.cpp waypoint_rule.cpp)
