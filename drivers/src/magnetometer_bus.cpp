#include "rig/drivers/magnetometer_bus.h"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include "magnetometer_read.h"
#include "modbus_connection.h"
#include "rig/drivers/magnetometer_slots.h"
#include "rig/drivers/modbus_devices.h"

namespace rig::drivers {

namespace {

constexpr const char* kBusDevice = "magnetometer";

// Slots on one endpoint and unit id share a link; the key tells them apart.
std::pair<std::string, int> link_key(const detail::ModbusConnection& c) {
  return {c.endpoint(), c.unit_id()};
}

// One read request of `words` registers and its response, on the wire.
double request_seconds(const Connection& c, int words) {
  const auto* line = std::get_if<RtuLine>(&c.transport);
  if (!line) return kTcpRequestS;
  // Request: unit, function, address, count, CRC (8 bytes); response: unit, function, byte
  // count, the words, CRC (5 + 2n); a 3.5-character silence after each.
  const double bits_per_char =
      1 + line->data_bits + (line->parity == 'N' ? 0 : 1) + line->stop_bits;
  const double chars = 8 + 5 + 2.0 * words + 2 * 3.5;
  return chars * bits_per_char / line->baud;
}

}  // namespace

class MagnetometerBus::View final : public Magnetometer {
 public:
  View(MagnetometerBus& bus, std::size_t member) : bus_(bus), member_(member) {}
  void connect() override { bus_.connect(member_); }
  MagnetometerReading read() override {
    const std::size_t which[] = {member_};
    auto result = bus_.read(which).front();
    if (result.error) throw *result.error;
    return *result.reading;
  }

 private:
  MagnetometerBus& bus_;
  std::size_t member_;
};

struct MagnetometerBus::Link {
  Link(const std::string& device, const Connection& c, std::optional<int> unit_id)
      : connection(device, c, unit_id) {}
  detail::ModbusConnection connection;
  bool connected = false;
};

struct MagnetometerBus::Member {
  Link* link = nullptr;  // none: a serial-line instrument, read by `own`
  ModbusMagnetometerProfile modbus;
  std::unique_ptr<Magnetometer> own;
  std::optional<std::uint64_t> last_sample;
  std::string device;  // "magnetometer slot2": what its own errors name
  std::unique_ptr<View> view;
};

MagnetometerBus::MagnetometerBus(const RigProfile& profile, std::span<const std::size_t> slots) {
  // The Modbus slots of each link first, so that a link's errors name the sensors on it.
  std::map<std::pair<std::string, int>, std::string> names;
  const auto key_of = [&](std::size_t slot, const ModbusMagnetometerProfile& m) {
    return link_key(
        detail::ModbusConnection(kBusDevice, slot_connection(profile, slot), m.unit_id));
  };
  for (const std::size_t slot : slots) {
    const MagnetometerSlot& s = profile.magnetometers.at(slot);
    if (const auto* m = std::get_if<ModbusMagnetometerProfile>(&s.magnetometer.kind)) {
      std::string& name = names[key_of(slot, *m)];
      name += (name.empty() ? std::string(kBusDevice) + " " : "+") + s.name;
    }
  }
  std::map<std::pair<std::string, int>, Link*> by_key;
  for (const std::size_t slot : slots) {
    auto member = std::make_unique<Member>();
    const MagnetometerProfile& m = profile.magnetometers.at(slot).magnetometer;
    if (const auto* modbus = std::get_if<ModbusMagnetometerProfile>(&m.kind)) {
      member->modbus = *modbus;
      const auto key = key_of(slot, *modbus);
      if (const auto it = by_key.find(key); it != by_key.end()) {
        member->link = it->second;
      } else {
        links_.push_back(
            std::make_unique<Link>(names[key], slot_connection(profile, slot), modbus->unit_id));
        member->link = links_.back().get();
        by_key.emplace(key, member->link);
      }
      member->device = "magnetometer " + profile.magnetometers[slot].name;
    } else {
      member->own = make_magnetometer(slot_profile(profile, slot));
    }
    member->view = std::make_unique<View>(*this, members_.size());
    members_.push_back(std::move(member));
  }
}

MagnetometerBus::~MagnetometerBus() = default;

void MagnetometerBus::connect(std::size_t member) {
  Member& m = *members_.at(member);
  if (m.own) return m.own->connect();
  if (m.link->connected) return;
  m.link->connection.connect();
  m.link->connected = true;
}

Magnetometer& MagnetometerBus::member(std::size_t member) { return *members_.at(member)->view; }

std::vector<MagnetometerBus::Result> MagnetometerBus::read(std::span<const std::size_t> members) {
  std::vector<Result> out(members.size());
  // The members of each link, in the order the first of them is asked for.
  std::vector<std::pair<Link*, std::vector<std::size_t>>> groups;
  for (std::size_t i = 0; i < members.size(); ++i) {
    Member& m = *members_.at(members[i]);
    if (m.own) {
      try {
        out[i].reading = m.own->read();
      } catch (const DeviceError& e) {
        out[i].error = e;
      }
      continue;
    }
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& g) { return g.first == m.link; });
    if (it == groups.end()) it = groups.insert(groups.end(), {m.link, {}});
    it->second.push_back(i);
  }
  for (const auto& [link, indices] : groups) {
    std::vector<detail::SensorOnLink> sensors;
    for (const std::size_t i : indices) {
      Member& m = *members_[members[i]];
      sensors.push_back({&m.modbus, &m.last_sample, m.device.c_str()});
    }
    try {
      const auto readings = detail::read_on_link(link->connection, sensors);
      for (std::size_t k = 0; k < indices.size(); ++k) {
        out[indices[k]].reading = readings[k].reading;
        out[indices[k]].error = readings[k].error;
      }
    } catch (const DeviceError& e) {
      // The link failed: every sensor on it with it.
      for (const std::size_t i : indices) out[i].error = e;
    }
  }
  return out;
}

BusRequests bus_requests(const RigProfile& profile, std::span<const std::size_t> slots) {
  BusRequests out;
  struct OnLink {
    Connection connection;
    std::vector<const ModbusMagnetometerProfile*> sensors;
  };
  std::map<std::pair<std::string, int>, OnLink> by_link;
  for (const std::size_t slot : slots) {
    const auto* m =
        std::get_if<ModbusMagnetometerProfile>(&profile.magnetometers.at(slot).magnetometer.kind);
    if (!m) {
      ++out.serial_line;
      continue;
    }
    const Connection connection = slot_connection(profile, slot);
    const detail::ModbusConnection c(kBusDevice, connection, m->unit_id);
    auto& link = by_link.try_emplace(link_key(c), OnLink{connection, {}}).first->second;
    link.sensors.push_back(m);
  }
  for (const auto& [key, link] : by_link) {
    for (const int words : detail::link_request_sizes(link.sensors)) {
      ++out.modbus;
      out.seconds += request_seconds(link.connection, words);
    }
  }
  return out;
}

}  // namespace rig::drivers
