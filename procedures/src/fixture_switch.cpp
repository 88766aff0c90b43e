// The fixture's outputs and the wait for their switch (issue 27): a phase's outputs are set
// as it starts; when one changes and the profile states a switch time, the first sample of
// the phase waits until the switch is over. The move and the settling run meanwhile, so a
// per-attitude run pays only what is left of the switch after them (phase_order.h).
#include <cmath>
#include <thread>

#include "phase_order.h"
#include "rig/procedures/run_engine.h"

namespace rig::procedures {

std::optional<std::chrono::milliseconds> fixture_switch_time(const drivers::RigProfile& profile) {
  if (!profile.fixture.switch_s) return std::nullopt;
  return std::chrono::milliseconds(std::llround(*profile.fixture.switch_s * 1000));
}

void RunEngine::set_fixture(int64_t session_id, const Phase& phase) {
  bool changed = false;
  for (const auto& [output, on] : phase.fixture_outputs) {
    if (!devices_.fixture)
      throw std::invalid_argument("phase " + phase.name + " sets fixture output " + output +
                                  " but the rig profile has no fixture");
    devices_.fixture->set(output, on);
    store_.add_event(session_id, "fixture", output + (on ? " on" : " off"));
    const auto was = fixture_state_.find(output);
    changed = changed || was == fixture_state_.end() || was->second != on;
    fixture_state_[output] = on;
  }
  // From when the write was answered: the fixture has had the command since, at the latest.
  if (changed && options_.fixture_switch) {
    fixture_ready_ =
        drivers::Clock::now() +
        std::chrono::duration_cast<drivers::Clock::duration>(
            std::chrono::duration<double>(*options_.fixture_switch) / options_.time_scale);
  }
}

void RunEngine::add_switch_waits(std::vector<PlanStep>& steps) const {
  if (!options_.fixture_switch) return;
  const double switch_s = std::chrono::duration<double>(*options_.fixture_switch).count();
  for (std::size_t i = 0; i < steps.size() && i < switching_.size(); ++i)
    if (switching_[i])
      steps[i].estimate.switch_s = internal::switch_wait_s(switch_s, steps[i].estimate);
}

void RunEngine::wait_fixture(const drivers::Attitude& command) {
  if (!fixture_ready_) return;
  while (drivers::Clock::now() < *fixture_ready_) {
    static_cast<void>(rest_problem(command));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  fixture_ready_.reset();
}

}  // namespace rig::procedures
