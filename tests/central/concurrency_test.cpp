// Several people and rigs on one central store at once: accepts of one session, and readers
// while pushes commit. Through the real Store on connections of their own, in threads.
#include <atomic>
#include <barrier>
#include <thread>

#include "central_fixture.h"
#include "rig/app/common/store_access.h"
#include "rig/db/push.h"

namespace rig::testing {
namespace {

using nlohmann::json;

TEST_F(CentralStore, TwoPeopleAcceptingAtOnceOneWinsAndTheOthersAreTold) {
  const std::string a = rig_db("rig-a");
  import_paper(a, "MAG-RACE");
  for (const char* loss : {"l2", "huber", "cauchy", "l2"})
    ASSERT_EQ(rig(a, {"fit", "1", "--loss", loss}).status, 0);
  const int64_t id = push(a)["pushed"][0]["central_id"].get<int64_t>();
  std::vector<int64_t> fits;
  const json listed = rig_json(central_, {"fits", std::to_string(id)});  // outlives the loop
  for (const auto& f : listed["fits"]) fits.push_back(f["id"].get<int64_t>());
  ASSERT_EQ(fits.size(), 4u);

  for (int round = 0; round < 3; ++round) {
    db::AcceptedBefore seen;  // what each of them looked at: the same accepted fit
    {
      db::Store look(central_, db::Database::Mode::kReadOnly);
      if (auto accepted = look.accepted_fit(id, db::FitReadings::kWithout))
        seen = {accepted->id, accepted->accepted_at};
    }
    std::barrier start(4);
    std::atomic<int> won{0}, told{0};
    std::vector<std::string> messages(4);
    std::vector<std::thread> people;
    for (int k = 0; k < 4; ++k) {
      people.emplace_back([&, k] {
        db::Store store(central_);  // each person's own connection
        start.arrive_and_wait();
        try {
          store.accept_fit(id, fits[k], "person " + std::to_string(k), seen);
          ++won;
        } catch (const db::AcceptConflict& e) {
          messages[k] = e.what();
          ++told;
        }
      });
    }
    for (auto& p : people) p.join();
    EXPECT_EQ(won.load(), 1) << "round " << round;
    EXPECT_EQ(told.load(), 3) << "round " << round;
    const json after = rig_json(central_, {"fits", std::to_string(id)})["fits"];
    int accepted = 0;
    for (const auto& f : after) accepted += f["status"] == "accepted";
    EXPECT_EQ(accepted, 1);
    for (const auto& m : messages)
      if (!m.empty()) {
        EXPECT_NE(m.find("was accepted by person "), std::string::npos) << m;
      }
  }
  // From the command line, a stale look is refused the same way; a fresh one goes through.
  db::Store store(central_);
  const auto now = store.accepted_fit(id, db::FitReadings::kWithout);
  ASSERT_TRUE(now);
  EXPECT_THROW(store.accept_fit(id, fits[0], "late", db::AcceptedBefore{}), db::AcceptConflict);
  EXPECT_EQ(
      rig(central_, {"accept", std::to_string(id), "--fit", std::to_string(fits[0]), "--by", "bob"})
          .status,
      0);
}

TEST_F(CentralStore, AReaderWhilePushesCommitSeesWholeSessionsOnly) {
  std::vector<std::string> rigs;
  for (int k = 0; k < 4; ++k) {
    rigs.push_back(rig_db("rig-" + std::to_string(k)));
    demo(rigs.back(), 10 + k);
    import_paper(rigs.back(), "MAG-" + std::to_string(k));
    ASSERT_EQ(rig(rigs.back(), {"fit", "2"}).status, 0);
  }
  { db::Store create(central_); }  // the schema, before the reader's first look
  std::atomic<bool> done{false};
  std::string push_error;
  std::jthread pusher([&] {
    try {
      db::Store central(central_);
      for (int pass = 0; pass < 3; ++pass) {
        for (const auto& path : rigs) {
          if (pass > 0) {  // the session grew on the rig: a new fit, pushed as an update
            const ProcessResult fit =
                rig(path, {"fit", "1", "--loss", pass == 1 ? "huber" : "cauchy"});
            if (fit.status != 0) throw std::runtime_error(fit.err);
          }
          db::Store local(path, db::Database::Mode::kReadOnly);
          for (const auto& s : local.sessions())
            db::push_session(local, s.id, central, {"test-host", path});
        }
      }
    } catch (const std::exception& e) {
      push_error = e.what();
    }
    done = true;
  });
  int reads = 0, sessions_seen = 0;
  std::vector<std::string> partial;
  while (!done || reads == 0) {
    const db::Store store = app::open_store(central_, app::StoreAccess::kRead);
    for (const auto& s : store.sessions()) {
      ++sessions_seen;
      const auto steps = store.steps(s.id);
      const auto fits = store.fits(s.id);  // a fit's readings are made again from the steps
      const bool whole = static_cast<int>(steps.size()) == s.steps &&
                         static_cast<int>(store.reading_pairs(s.id).size()) == s.readings &&
                         !fits.empty() && fits.back().id == s.latest_fit;
      if (!whole) partial.push_back(s.uuid);
    }
    ++reads;
  }
  pusher.join();
  EXPECT_EQ(push_error, "");
  EXPECT_TRUE(partial.empty()) << partial.size() << " partial sessions seen, e.g. " << partial[0];
  EXPECT_GT(reads, 1);
  EXPECT_GT(sessions_seen, 0);
  EXPECT_EQ(rig_json(central_, {"sessions"})["sessions"].size(), 8u);
}

}  // namespace
}  // namespace rig::testing
