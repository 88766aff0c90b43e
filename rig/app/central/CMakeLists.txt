# rig::app central: the central PostgreSQL store seen from a rig: pushing sessions to it. May
# use common and db.
target_sources(rig_app PRIVATE
  push.cpp
)
