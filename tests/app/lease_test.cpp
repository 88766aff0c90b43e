// The run lease (issue 10): two processes never drive one session, a session left running by a
// dead process is marked interrupted by the next command, and --force takes over only a lease
// that is provably dead or, on another host, stale. Also: what a procedure's [fit] names is
// checked before anything is stored or moves.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "app_test_util.h"
#include "rig/app/common/profiles.h"
#include "rig/app/run/run.h"
#include "rig/drivers/simulator.h"

namespace rig::app::testing {
namespace {

using rig::testing::TempDir;

const std::string kQuick6 = std::string(RIG_PROCEDURES_DIR) + "/quick6.toml";
constexpr double kSpeed = 50.0;

class Quiet final : public RunObserver {
 public:
  void progress(const procedures::Progress&) override {}
  void note(const std::string& message) override { notes.push_back(message); }
  std::vector<std::string> notes;
};

std::string host_name() {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

// A pid that names no process any more: a child that has exited and been reaped.
int64_t gone_pid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

class Leases : public ::testing::Test {
 protected:
  void SetUp() override {
    drivers::SimOptions options;
    options.profile = load_rig_profile({});
    options.port = 0;
    options.speed = kSpeed;
    sim_.emplace(options);
    sim_->start();
    profile_ = load_rig_profile({"", sim_->host() + ":" + std::to_string(sim_->port())});
  }

  // A run session left `running`, its lease held by `holder` (on this host unless given).
  int64_t running_session(int64_t holder_pid, const std::string& host = host_name()) {
    db::Store store = open_store(db_, StoreAccess::kCreate);
    const int64_t id = create_run_session(store, plan_run(kQuick6, profile_), {});
    store.set_session_status(id, db::SessionStatus::kRunning);
    db::RunLease lease{id, host, holder_pid, "", "", ""};
    store.acquire_lease(lease, {});
    return id;
  }

  TempDir dir_;
  std::filesystem::path db_ = dir_ / "rig.db";
  std::optional<drivers::Simulator> sim_;
  drivers::RigProfile profile_;
};

TEST_F(Leases, ASessionLeftRunningByADeadProcessIsInterruptedByTheNextCommand) {
  const int64_t pid = gone_pid();
  const int64_t id = running_session(pid);
  db::Store store = open_store(db_, StoreAccess::kWrite);
  const db::SessionRecord s = store.session(id);
  EXPECT_EQ(s.status, db::SessionStatus::kInterrupted);
  ASSERT_TRUE(s.status_reason);
  EXPECT_NE(
      s.status_reason->find("process " + std::to_string(pid) + " on " + host_name() + " is gone"),
      std::string::npos)
      << *s.status_reason;
  EXPECT_TRUE(store.leases().empty());
}

TEST_F(Leases, AReadingCommandMarksItTooWhenItMayWriteTheFile) {
  const int64_t id = running_session(gone_pid());
  const db::Store store = open_store(db_, StoreAccess::kRead);
  EXPECT_EQ(store.session(id).status, db::SessionStatus::kInterrupted);
}

TEST_F(Leases, ALiveProcessKeepsItsSessionEvenAgainstForce) {
  const int64_t id = running_session(getppid());  // alive, and not us
  db::Store store = open_store(db_, StoreAccess::kWrite);
  EXPECT_EQ(store.session(id).status, db::SessionStatus::kRunning);
  Quiet quiet;
  try {
    plan_resume(store, id, profile_, /*force=*/true, quiet);
    FAIL() << "resumed a session that a live process drives";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is being run by pid " + std::to_string(getppid())),
              std::string::npos)
        << e.what();
  }
  // The lease itself refuses too, whatever the caller checked before.
  procedures::UnattendedOperator op;
  procedures::StopRequest stop;
  RunSettings settings{true, kSpeed, /*take_over_stale_lease=*/true};
  EXPECT_THROW(execute_run(store, id, plan_run(kQuick6, profile_), settings, op, stop, quiet),
               db::LeaseHeld);
  EXPECT_EQ(store.steps(id).size(), 0u);
}

TEST_F(Leases, AnotherHostsLeaseIsTakenOverWithForceOnlyOnceItsHeartbeatIsStale) {
  const int64_t id = running_session(4242, "another-rig-pc");
  db::Store store = open_store(db_, StoreAccess::kWrite);
  Quiet quiet;
  EXPECT_THROW(plan_resume(store, id, profile_, true, quiet), std::invalid_argument);  // fresh
  store.database().execute("UPDATE run_leases SET heartbeat = '2026-01-01T00:00:00.000Z'");
  EXPECT_THROW(plan_resume(store, id, profile_, false, quiet), std::invalid_argument);
  const RunPlan run = plan_resume(store, id, profile_, true, quiet);
  procedures::UnattendedOperator op;
  procedures::StopRequest stop;
  const RunResult result = execute_run(store, id, run, {true, kSpeed, true}, op, stop, quiet);
  EXPECT_EQ(result.outcome.status, db::SessionStatus::kCompleted);
  EXPECT_TRUE(store.leases().empty());  // given back at the end
}

TEST_F(Leases, ARunHoldsItsLeaseWhileItRunsAndGivesItBack) {
  db::Store store = open_store(db_, StoreAccess::kCreate);
  const RunPlan run = plan_run(kQuick6, profile_);
  const int64_t id = create_run_session(store, run, {});
  class Watch final : public RunObserver {
   public:
    explicit Watch(db::Store& s) : store_(s) {}
    void progress(const procedures::Progress& p) override {
      if (p.state == procedures::RunState::kStoring) {
        const auto leases = store_.leases();
        held = held && leases.size() == 1 && leases[0].pid == getpid();
      }
    }
    void note(const std::string&) override {}
    bool held = true;

   private:
    db::Store& store_;
  } watch(store);
  procedures::UnattendedOperator op;
  procedures::StopRequest stop;
  execute_run(store, id, run, {true, kSpeed, false}, op, stop, watch);
  EXPECT_TRUE(watch.held);
  EXPECT_TRUE(store.leases().empty());
}

TEST_F(Leases, AProcedureNamingAMissingSessionIsRefusedBeforeASessionExists) {
  std::ifstream in(kQuick6);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto procedure = dir_ / "needs-field.toml";
  rig::testing::write_text(procedure, text + "lab_field_from = 7\n");
  db::Store store = open_store(db_, StoreAccess::kCreate);
  const RunPlan run = plan_run(procedure, profile_);
  try {
    create_run_session(store, run, {});
    FAIL() << "a procedure naming session 7 was accepted on an empty store";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no session 7"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(store.sessions().empty());
}

TEST_F(Leases, AProcedureNamingASessionWithoutAnOrthogonalityFitIsRefusedToo) {
  std::ifstream in(kQuick6);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto procedure = dir_ / "needs-c.toml";
  rig::testing::write_text(procedure, text + "orthogonality_from = 1\n");
  db::Store store = open_store(db_, StoreAccess::kCreate);
  import_paper(store);  // session 1: readings, but no orthogonality fit
  const RunPlan run = plan_run(procedure, profile_);
  try {
    create_run_session(store, run, {});
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has no orthogonality fit"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(store.sessions().size(), 1u);
}

}  // namespace
}  // namespace rig::app::testing
