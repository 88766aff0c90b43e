# rig::app export: what leaves the rig for a deployed sensor or a reader: the export formats
# (JSON, CSV, C header, ArduPilot, PX4) with the consumers' conventions and limits, and the
# calibration certificate. May use common, fit (which fit goes out, its standing), review (the
# report model), db and solver.
target_sources(rig_app PRIVATE
  ardupilot_rotations.cpp
  autopilot_export.cpp
  certificate.cpp
  certificate_drift.cpp
  certificate_html.cpp
  certificate_uncertainty.cpp
  export_common.cpp
  export_formats.cpp
  thermal_export.cpp
  export_options.cpp
  export_request.cpp
  batch_export.cpp
  px4_thresholds.cpp
)
