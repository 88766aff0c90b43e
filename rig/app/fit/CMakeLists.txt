# rig::app fit: turning a stored session into a fit: the request from options or a procedure,
# the models' inputs, the verdict of the quality gates, and managing a session's fits (accept,
# standing, the one that goes out). May use common, db, solver, procedures and drivers.
target_sources(rig_app PRIVATE
  fit_request.cpp
  fit_verdict.cpp
  fits.cpp
  orthogonality_file.cpp
  session_fit.cpp
)
