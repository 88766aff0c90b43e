// cpp-httplib for rig/web (private). httplib.h includes <resolv.h>, which defines `_res` as a
// macro; Eigen (through every rig header) names parameters `_res`, so the macro goes: nothing
// here uses the resolver's state.
#pragma once

#include <httplib.h>

#ifdef _res
#undef _res
#endif
