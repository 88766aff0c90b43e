// The UTF-8 check is public (rig serve checks requests with it): rig/db/utf8.h.
#pragma once

#include "rig/db/utf8.h"
