// Modbus round trips per second on loopback against the simulator (the same server `rig sim`
// runs, started in-process on a free port). Results: docs/benchmarks.md, "Modbus".
//   build-bench/bin/bench_modbus --benchmark_min_time=2
#include <benchmark/benchmark.h>
#include <modbus/modbus.h>

#include <memory>

#include "rig/drivers/modbus_devices.h"
#include "rig/drivers/simulator.h"

namespace {

using namespace rig::drivers;

struct Rig {
  Rig() : sim(options()) {
    sim.start();
    client = load_default_profile();
    apply_endpoint(client, "127.0.0.1:" + std::to_string(sim.port()));
  }
  static SimOptions options() {
    SimOptions o;
    o.profile = load_default_profile();
    o.port = 0;
    return o;
  }
  Simulator sim;
  RigProfile client;
};

Rig& rig() {
  static Rig instance;
  return instance;
}

// Baseline: bare libmodbus, one input register per request.
void BM_LibmodbusReadOneRegister(benchmark::State& state) {
  std::unique_ptr<modbus_t, void (*)(modbus_t*)> ctx(modbus_new_tcp("127.0.0.1", rig().sim.port()),
                                                     [](modbus_t* c) {
                                                       modbus_close(c);
                                                       modbus_free(c);
                                                     });
  if (modbus_connect(ctx.get()) != 0) {
    state.SkipWithError("connect failed");
    return;
  }
  std::uint16_t word = 0;
  for (auto _ : state) {
    if (modbus_read_input_registers(ctx.get(), 0, 1, &word) != 1) {
      state.SkipWithError("read failed");
      break;
    }
    benchmark::DoNotOptimize(word);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LibmodbusReadOneRegister)->UseRealTime();

// The driver's full status: 16 input registers in one request, decoded.
void BM_TurntableStatus(benchmark::State& state) {
  ModbusTurntable turntable(rig().client);
  turntable.connect();
  for (auto _ : state) benchmark::DoNotOptimize(turntable.status());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TurntableStatus)->UseRealTime();

// A write round trip: one coil through the fixture driver.
void BM_FixtureWriteCoil(benchmark::State& state) {
  ModbusFixture fixture(rig().client);
  fixture.connect();
  bool on = false;
  for (auto _ : state) fixture.set("carrier", on = !on);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FixtureWriteCoil)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
