# rig::app run: making sessions, on the rig or from a file: validating and planning a
# procedure, running and resuming it with its observer, the live view's state, the demo,
# turntable actions (probe, move) and the CSV import. May use common, fit (a run fits at its
# end), review (the report a run ends with, the session summaries the live view shows),
# procedures, drivers and db.
target_sources(rig_app PRIVATE
  demo.cpp
  import.cpp
  live.cpp
  probe.cpp
  run.cpp
  batch_run.cpp
  turntable_actions.cpp
  validate.cpp
)
