// [connection] of a rig profile: Modbus TCP or RTU, and a serial line (profile_keys.h).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "profile_keys.h"
#include "rig/drivers/spelling.h"

namespace rig::drivers::detail {

RtuLine parse_line(const TomlSection& s, const char* default_device) {
  RtuLine line;
  line.device = s.string("device").value_or(default_device);
  if (line.device.empty()) s.fail(s.line(), "missing required key '" + s.path() + ".device'");
  line.baud = int_in(s, "baud", 50, 4'000'000, false, line.baud);
  if (const auto parity = s.string("parity")) {
    if (*parity != "N" && *parity != "E" && *parity != "O") {
      s.fail_key("parity", "must be \"N\", \"E\" or \"O\"");
    }
    line.parity = (*parity)[0];
  }
  line.data_bits = int_in(s, "data_bits", 5, 8, false, line.data_bits);
  line.stop_bits = int_in(s, "stop_bits", 1, 2, false, line.stop_bits);
  return line;
}

Connection parse_connection(const TomlSection& s) {
  s.allow_only({"transport", "host", "port", "device", "baud", "parity", "data_bits", "stop_bits",
                "unit_id", "response_timeout_ms", "retries", "retry_backoff_ms"});
  Connection c;
  const std::string transport = *s.string("transport", true);
  if (transport == "tcp") {
    for (auto key : {"device", "baud", "parity", "data_bits", "stop_bits"}) {
      if (s.has(key)) s.fail_key(key, "is for transport = \"rtu\", not \"tcp\"");
    }
    TcpEndpoint tcp;
    tcp.host = s.string("host").value_or(tcp.host);
    tcp.port = int_in(s, "port", 0, 65535, false, tcp.port);
    c.transport = tcp;
  } else if (transport == "rtu") {
    for (auto key : {"host", "port"}) {
      if (s.has(key)) s.fail_key(key, "is for transport = \"tcp\", not \"rtu\"");
    }
    c.transport = parse_line(s, "");
  } else {
    s.fail_key("transport", "must be \"tcp\" or \"rtu\", not '" + transport + "'");
  }
  c.unit_id = int_in(s, "unit_id", 0, 247, false, c.unit_id);
  c.response_timeout = ms_in(s, "response_timeout_ms", 1, kMaxTimeoutMs, c.response_timeout);
  c.retries = int_in(s, "retries", 0, 100, false, c.retries);
  c.retry_backoff = ms_in(s, "retry_backoff_ms", 0, 60'000, c.retry_backoff);
  return c;
}

// A flag's value: a bit of the status word (an integer 0..15), or a discrete input or coil of
// its own ({ table = "discrete", address = N }).

}  // namespace rig::drivers::detail
