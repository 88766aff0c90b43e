# rig::app design: `rig design`, a procedure made for a target uncertainty (issue 27): the user's
# terms parsed, procedures' design search called, the file rendered and validated. May use common
# and run (the validation it prints), procedures, drivers and solver.
target_sources(rig_app PRIVATE
  design.cpp
  design_file.cpp
)
