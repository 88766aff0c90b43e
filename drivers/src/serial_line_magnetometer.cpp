#include "rig/drivers/serial_line_magnetometer.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "rig/drivers/errors.h"

namespace rig::drivers {

namespace {

constexpr const char* kDevice = "magnetometer";

speed_t speed_of(int baud) {
  switch (baud) {
    case 1200:
      return B1200;
    case 2400:
      return B2400;
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    default:
      return B0;
  }
}

std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

LinePattern::LinePattern(const std::string& pattern) {
  // Rewrite (?<name> as ( while counting capturing groups, skipping escapes and [...] classes.
  std::string plain;
  std::size_t group = 0;
  bool in_class = false;
  std::array<bool, 3> seen{};
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const char c = pattern[i];
    if (c == '\\' && i + 1 < pattern.size()) {
      plain += pattern.substr(i, 2);
      ++i;
      continue;
    }
    if (in_class) {
      in_class = c != ']';
    } else if (c == '[') {
      in_class = true;
    } else if (c == '(') {
      if (pattern.compare(i, 3, "(?<") == 0 && pattern.compare(i, 4, "(?<=") != 0 &&
          pattern.compare(i, 4, "(?<!") != 0) {
        const auto close = pattern.find('>', i + 3);
        if (close == std::string::npos) throw std::invalid_argument("unterminated group name");
        const std::string name = pattern.substr(i + 3, close - i - 3);
        ++group;
        if (name == "x" || name == "y" || name == "z") {
          const std::size_t axis = static_cast<std::size_t>(name[0] - 'x');
          if (seen[axis]) throw std::invalid_argument("group '" + name + "' appears twice");
          seen[axis] = true;
          xyz_group_[axis] = group;
        } else if (name == "t") {
          t_group_ = group;
        } else {
          throw std::invalid_argument("unknown group name '" + name + "' (x, y, z or t)");
        }
        plain += '(';
        i = close;
        continue;
      }
      if (pattern.compare(i, 2, "(?") != 0) ++group;
    }
    plain += c;
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {
    if (!seen[axis]) {
      throw std::invalid_argument(std::string("missing the named group (?<") +
                                  static_cast<char>('x' + axis) + ">...)");
    }
  }
  try {
    regex_ = std::regex(plain, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw std::invalid_argument(std::string("not a valid regex: ") + e.what());
  }
}

std::optional<LinePattern::Fields> LinePattern::match(std::string_view line) const {
  std::match_results<std::string_view::const_iterator> m;
  if (!std::regex_match(line.begin(), line.end(), m, regex_)) return std::nullopt;
  auto number = [&](std::size_t g) -> std::optional<double> {
    if (!m[g].matched) return std::nullopt;
    const std::string text = m[g].str();
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0') return std::nullopt;
    return v;
  };
  Fields f;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const auto v = number(xyz_group_[axis]);
    if (!v) return std::nullopt;
    f.xyz[axis] = *v;
  }
  if (t_group_) f.t = number(t_group_);
  return f;
}

SerialLineMagnetometer::SerialLineMagnetometer(SerialLineMagnetometerProfile profile)
    : profile_(std::move(profile)), pattern_(profile_.pattern) {}

SerialLineMagnetometer::~SerialLineMagnetometer() = default;

void SerialLineMagnetometer::connect() {
  fd_.reset();
  detail::UniqueFd fd(::open(profile_.line.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!fd) throw DeviceError(kDevice, "connect", std::nullopt, system_error(profile_.line.device));
  termios tio{};
  if (tcgetattr(fd.get(), &tio) != 0) {
    throw DeviceError(kDevice, "connect", std::nullopt, system_error("tcgetattr"));
  }
  cfmakeraw(&tio);
  const speed_t speed = speed_of(profile_.line.baud);
  if (speed == B0) {
    throw DeviceError(kDevice, "connect", std::nullopt,
                      "unsupported baud rate " + std::to_string(profile_.line.baud));
  }
  cfsetispeed(&tio, speed);
  cfsetospeed(&tio, speed);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB);
  const tcflag_t sizes[] = {CS5, CS6, CS7, CS8};
  tio.c_cflag |= sizes[profile_.line.data_bits - 5] | CLOCAL | CREAD;
  if (profile_.line.parity != 'N') tio.c_cflag |= PARENB;
  if (profile_.line.parity == 'O') tio.c_cflag |= PARODD;
  if (profile_.line.stop_bits == 2) tio.c_cflag |= CSTOPB;
  if (tcsetattr(fd.get(), TCSANOW, &tio) != 0) {
    throw DeviceError(kDevice, "connect", std::nullopt, system_error("tcsetattr"));
  }
  fd_ = std::move(fd);  // only a fully configured line is kept
  buffer_.clear();
}

MagnetometerReading SerialLineMagnetometer::read() {
  if (!fd_) connect();
  const auto deadline = Clock::now() + profile_.read_timeout;
  std::string last_line;
  for (;;) {
    // Complete lines already buffered first.
    for (auto nl = buffer_.find('\n'); nl != std::string::npos; nl = buffer_.find('\n')) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (const auto f = pattern_.match(line)) {
        MagnetometerReading r;
        r.time = Clock::now();
        for (std::size_t i = 0; i < 3; ++i) r.field_nt[i] = f->xyz[i] * profile_.scale;
        r.temperature_c = f->t;
        return r;
      }
      last_line = line;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      throw DeviceError(kDevice, "read", std::nullopt,
                        "no line matching the pattern within " +
                            std::to_string(profile_.read_timeout.count()) + " ms" +
                            (last_line.empty() ? "" : "; last line: '" + last_line + "'"));
    }
    pollfd p{fd_.get(), POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno != EINTR) {
      throw DeviceError(kDevice, "read", std::nullopt, system_error("poll"));
    }
    if (ready <= 0) continue;
    char chunk[256];
    const ssize_t n = ::read(fd_.get(), chunk, sizeof chunk);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
    } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
      throw DeviceError(kDevice, "read", std::nullopt,
                        n == 0 ? std::string("device closed") : system_error("read"));
    }
    if (buffer_.size() > 1 << 16) buffer_.erase(0, buffer_.size() - 4096);  // no newline: junk
  }
}

}  // namespace rig::drivers
