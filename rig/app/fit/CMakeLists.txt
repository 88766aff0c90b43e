# rig::app fit: turning a stored session into a fit: the request from options or a procedure,
# the models' inputs, the verdict of the quality gates, and managing a session's fits (accept,
# standing, the one that goes out). May use common, review's report model (a fit is returned
# as a Report), db, solver, procedures and drivers. Not yet as it should be: choose_export_fit
# and choose_release_fit (which fit goes out) take export's ExportFormat, and belong in export/.
target_sources(rig_app PRIVATE
  fit_request.cpp
  fit_verdict.cpp
  fits.cpp
  orthogonality_file.cpp
  session_fit.cpp
  drift_reference.cpp
  drift_record.cpp
  drift_lab_field.cpp
  drift_revisits.cpp
  thermal_session.cpp
  sensor_frame.cpp
)
