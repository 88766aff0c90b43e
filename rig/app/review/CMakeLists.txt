# rig::app review: reading stored sessions: the session list and summaries, tags, notes and
# deletion, comparing two fits, the report model and its HTML rendering. May use common, fit,
# db, solver and plot.
target_sources(rig_app PRIVATE
  compare.cpp
  batch.cpp
  report.cpp
  report_html.cpp
  report_page_data.cpp
  report_stream.cpp
  report_density.cpp
  report_readings.cpp
  report_summary.cpp
  thermal_report.cpp
  thermal_html.cpp
  drift_report.cpp
  drift_timeline.cpp
  drift_html.cpp
  session_admin.cpp
  sessions.cpp
  uncertainty.cpp
  uncertainty_html.cpp
)
