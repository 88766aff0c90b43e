# rig::app common: what every capability shares and nothing of its own: files written
# atomically, digests, UTC times, escaping for each output format, child processes, opening the
# store and the rig profile, the shipped example files, HTML building, how a run's angles and
# durations read on every front end (display_text). May use db, drivers and
# the standard library; uses no other folder of rig/app.
target_sources(rig_app PRIVATE
  digest.cpp
  display_text.cpp
  json_text.cpp
  files.cpp
  html.cpp
  iso_time.cpp
  process.cpp
  profiles.cpp
  shipped_files.cpp
  store_access.cpp
  text_escape.cpp
)
