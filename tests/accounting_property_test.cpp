// Exact accounting, enforced: the sums docs/sql.md ("Sums that hold")
// promises, checked on a few hundred generated runs (small generated
// warehouses, fixed tasks and shifts of orders, every planner and dispatcher,
// batteries, breakdowns, runs cut off by the clock), on the RunResult and on
// what the store holds, by SQL, since that is what users read.
#include "agvsim/core/order_stream.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace agvsim {
namespace {

constexpr std::size_t kRuns = 400;

// The tolerance of every identity: 1e-6 relative, 1e-6 absolute near 0.
bool close(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max({1.0, std::abs(a), std::abs(b)});
}

// One generated run's settings, drawn from its seed; `describe` goes into
// every assertion message so that a failure names what to rerun.
struct Case {
  std::string label = "generated";
  std::uint64_t seed = 0;
  GridWarehouseConfig layout;
  std::string policy, dispatcher;
  bool shift = false;
  SimulationConfig config;
  OrderStreamConfig orders;
  std::string describe() const {
    return label + fmt::format(
        ": seed {} policy {} dispatcher {} agvs {} {} hours {:.3f} rate {:.0f}/h max_sim_time {:.0f} s shift {} "
        "mtbf {:.0f} s battery {:.0f} J soc0 {:.2f} energy {} accel {} idle {} layout {}x{}x{} parks {} doors {} "
        "chargers {} repairs {}",
        seed, policy, dispatcher, config.agv_count, shift ? "shift" : "fixed tasks", orders.hours,
        orders.rate_per_hour, config.max_sim_time_s, config.shift_s ? fmt::format("{:.0f} s", *config.shift_s) : "none",
        config.breakdowns.mtbf_s, config.battery.capacity_j, config.battery.initial_soc, to_string(config.energy.preset),
        config.motion.acceleration_mps2, to_string(config.idle), layout.block_rows, layout.block_columns,
        layout.slots_per_rack, layout.park_count, layout.door_count, layout.charger_count, layout.repair_count);
  }
};

Case make_case(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const auto real = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const auto coin = [&](double p) { return std::bernoulli_distribution(p)(rng); };
  Case c;
  c.seed = seed;
  const int agvs = pick(1, 5);
  c.layout.block_rows = pick(1, 2);
  c.layout.block_columns = pick(1, 3);
  c.layout.slots_per_rack = pick(2, 4);
  c.layout.halts_per_rack = pick(0, 1);
  c.layout.one_way_aisle_every = pick(0, 1);
  c.layout.park_count = agvs + pick(0, 2);
  c.layout.door_count = pick(1, 2);
  c.layout.charger_count = pick(1, 2);
  c.layout.repair_count = pick(0, 1);
  static const char* const kPolicies[] = {"shortest", "dstar-lite", "reserve"};
  c.policy = kPolicies[pick(0, 2)];
  c.shift = coin(0.6);
  static const char* const kDispatchers[] = {"fifo-nearest", "energy", "fixed"};
  c.dispatcher = c.shift ? kDispatchers[pick(0, 2)] : "fixed";
  SimulationConfig& s = c.config;
  s.seed = seed;
  s.agv_count = static_cast<std::size_t>(agvs);
  s.watchdog_s = 300.0;
  s.energy.preset = coin(0.5) ? EnergyPreset::paper : EnergyPreset::physical;
  if (coin(0.3)) s.motion.acceleration_mps2 = 0.5;
  static const IdleRule kIdle[] = {IdleRule::home, IdleRule::nearest_park, IdleRule::stay};
  s.idle = kIdle[pick(0, 2)];
  s.charge_parked_after_last_task = coin(0.3);
  c.orders.seed = seed;
  c.orders.hours = real(0.1, 0.4);
  c.orders.rate_per_hour = real(20.0, 90.0);
  c.orders.due_after_s = coin(0.5) ? std::optional<double>(real(60.0, 900.0)) : std::nullopt;
  if (c.shift) s.shift_s = c.orders.hours * 3600.0 + real(0.0, 600.0);
  // Cut off by the clock, often in the middle of a move, wait or repair.
  if (coin(0.3)) s.max_sim_time_s = real(20.0, 600.0);
  if (s.shift_s && coin(0.3)) s.shift_s = real(20.0, 600.0);
  if (coin(0.4)) {
    s.breakdowns.mtbf_s = real(200.0, 1500.0);
    s.breakdowns.response_s = real(10.0, 120.0);
    s.breakdowns.repair_s = real(30.0, 300.0);
    if (coin(0.4)) {  // failures faster than repairs: AGVs queue for the bay, some with an order
      s.breakdowns.mtbf_s = real(60.0, 300.0);
      s.breakdowns.repair_s = real(200.0, 600.0);
      c.layout.repair_count = 1;
      c.layout.park_count = agvs;
      s.idle = coin(0.5) ? IdleRule::home : IdleRule::nearest_park;
    }
  }
  if (coin(0.4)) {  // small batteries: charges, queues and flat AGVs
    s.battery.capacity_j = real(2e4, 2e5);
    s.battery.initial_soc = real(0.15, 1.0);
    s.battery.low_soc = 0.3;
    s.battery.target_soc = 0.9;
    s.battery.charge_power_w = real(200.0, 2000.0);
  }
  return c;
}

std::vector<Task> make_tasks(const Case& c, const Layout& layout) {
  std::vector<Task> tasks = generate_orders(layout, c.orders);
  if (!c.shift) {
    // Fixed tasks as in the paper: all known at the start, task i on AGV i.
    for (Task& t : tasks) t.release_s = 0.0;
    tasks.resize(std::min<std::size_t>(tasks.size(), 3 * c.config.agv_count));
  }
  return tasks;
}

double num(const std::string& text) { return text.empty() ? NAN : std::stod(text); }

// Every identity on the result, as the engine hands it over.
void check_result(const Case& c, const RunResult& r) {
  const std::string where = c.describe();
  double fleet_j = 0.0, fleet_wait_s = 0.0;
  std::vector<double> task_j_by_agv(r.agvs.size(), 0.0);
  for (const TaskRecord& t : r.tasks) {
    if (t.agv) task_j_by_agv[*t.agv] += t.energy_j;
  }
  for (std::size_t i = 0; i < r.agvs.size(); ++i) {
    const AgvRecord& a = r.agvs[i];
    const auto st = [&](AgvState s) { return a.state_s[static_cast<std::size_t>(s)]; };
    fleet_j += a.energy_j;
    fleet_wait_s += a.wait_s;
    const double phases_j = std::accumulate(a.energy_by_phase_j.begin(), a.energy_by_phase_j.end(), 0.0);
    EXPECT_TRUE(close(phases_j, a.energy_j)) << "AGV " << i << " phases " << phases_j << " vs " << a.energy_j << "; " << where;
    const double states_s = std::accumulate(a.state_s.begin(), a.state_s.end(), 0.0);
    EXPECT_TRUE(close(states_s, r.end_s)) << "AGV " << i << " states " << states_s << " vs end " << r.end_s << "; " << where;
    EXPECT_TRUE(close(a.moving_s, st(AgvState::moving) + st(AgvState::loaded))) << "AGV " << i << " moving; " << where;
    EXPECT_TRUE(close(a.wait_s, st(AgvState::blocked))) << "AGV " << i << " wait; " << where;
    EXPECT_TRUE(close(a.halt_s, st(AgvState::halted))) << "AGV " << i << " halt; " << where;
    EXPECT_TRUE(close(a.broken_s, st(AgvState::broken))) << "AGV " << i << " broken; " << where;
    EXPECT_TRUE(close(a.service_s, st(AgvState::servicing))) << "AGV " << i << " service; " << where;
    EXPECT_TRUE(close(a.idle_s, st(AgvState::idle) + st(AgvState::parked))) << "AGV " << i << " idle; " << where;
    const double phase_task_j = a.energy_by_phase_j[static_cast<std::size_t>(TaskPhase::to_load)] +
                                a.energy_by_phase_j[static_cast<std::size_t>(TaskPhase::loaded)];
    EXPECT_TRUE(close(task_j_by_agv[i], phase_task_j))
        << "AGV " << i << " tasks' energy " << task_j_by_agv[i] << " vs to_load + loaded " << phase_task_j << "; " << where;
  }
  EXPECT_TRUE(close(fleet_j, r.total_energy_j)) << "fleet energy; " << where;
  double conflicts_s = 0.0;
  for (const ConflictRecord& k : r.conflicts) {
    EXPECT_GE(k.duration_s, 0.0) << where;
    conflicts_s += k.duration_s;
  }
  EXPECT_TRUE(close(conflicts_s, r.wait_s)) << "conflicts " << conflicts_s << " vs run wait " << r.wait_s << "; " << where;
  EXPECT_TRUE(close(fleet_wait_s, r.wait_s)) << "AGVs' wait " << fleet_wait_s << " vs run wait " << r.wait_s << "; " << where;
  double last_done_s = 0.0, tasks_wait_s = 0.0, tasks_m = 0.0, agvs_m = 0.0;
  for (const AgvRecord& a : r.agvs) agvs_m += a.distance_m;
  for (const TaskRecord& t : r.tasks) {
    tasks_wait_s += t.wait_s;
    tasks_m += t.distance_m;
    const double parts_s = t.dispatch_wait_s + t.travel_empty_s + t.travel_loaded_s + t.wait_s + t.service_s + t.other_s;
    EXPECT_LE(t.door_wait_s, t.wait_s + 1e-9) << "task " << t.task << "; " << where;
    double expected_s = 0.0;  // refused, or not released before the end
    if (t.complete_s) expected_s = *t.complete_s - t.release_s;
    else if (!t.refused && t.release_s <= r.end_s) expected_s = r.end_s - t.release_s;
    EXPECT_TRUE(close(parts_s, expected_s))
        << "task " << t.task << " lead-time parts " << parts_s << " vs " << expected_s << " (complete "
        << t.complete_s.value_or(-1.0) << ", release " << t.release_s << ", end " << r.end_s << "); " << where;
    if (t.complete_s) last_done_s = std::max(last_done_s, *t.complete_s);
  }
  if (r.tasks_completed > 0) EXPECT_TRUE(close(r.makespan_s, last_done_s)) << "makespan; " << where;
  // Inequalities: AGVs also wait and drive without an order.
  EXPECT_LE(tasks_wait_s, fleet_wait_s * (1 + 1e-9) + 1e-9) << where;
  EXPECT_LE(tasks_m, agvs_m * (1 + 1e-9) + 1e-9) << where;
  for (const ChargeRecord& k : r.charges) {
    // A visit not over ends with the run: at the AGV's final charge, not at 0.
    if (!k.end_s) EXPECT_DOUBLE_EQ(k.soc_end, r.agvs[k.agv].final_soc) << "charge of AGV " << k.agv << "; " << where;
    if (!k.start_s) EXPECT_DOUBLE_EQ(k.soc_start, k.soc_end) << "charge of AGV " << k.agv << "; " << where;
  }
}

// The same sums by SQL on the stored run: each query returns (what, lhs, rhs) rows.
void check_store(const Case& c, const ResultStore& store, std::int64_t run_id) {
  const std::string where = fmt::format("run {} ({})", run_id, c.describe());
  const std::string id = std::to_string(run_id);
  static const char* const kPairs[] = {
      "SELECT 'fleet energy', r.total_energy_j, (SELECT sum(energy_j) FROM agvs WHERE run_id = r.run_id) "
      "FROM runs r WHERE r.run_id = ?1",
      "SELECT 'phases of AGV ' || agv, energy_j, energy_to_load_j + energy_loaded_j + energy_returning_j + "
      "energy_idle_j FROM agvs WHERE run_id = ?1",
      "SELECT 'states of AGV ' || s.agv, sum(s.seconds), r.end_s FROM agv_states s JOIN runs r USING (run_id) "
      "WHERE run_id = ?1 GROUP BY s.agv",
      "SELECT 'time of AGV ' || a.agv, a.moving_s + a.wait_s + a.halt_s + a.broken_s + a.service_s + a.idle_s + "
      "(SELECT sum(seconds) FROM agv_states s WHERE s.run_id = a.run_id AND s.agv = a.agv AND state IN "
      "('charging', 'flat')), r.end_s FROM agvs a JOIN runs r USING (run_id) WHERE run_id = ?1",
      "SELECT 'blocked state of AGV ' || a.agv, a.wait_s, s.seconds FROM agvs a JOIN agv_states s "
      "ON s.run_id = a.run_id AND s.agv = a.agv AND s.state = 'blocked' WHERE a.run_id = ?1",
      "SELECT 'broken state of AGV ' || a.agv, a.broken_s, s.seconds FROM agvs a JOIN agv_states s "
      "ON s.run_id = a.run_id AND s.agv = a.agv AND s.state = 'broken' WHERE a.run_id = ?1",
      "SELECT 'halted state of AGV ' || a.agv, a.halt_s, s.seconds FROM agvs a JOIN agv_states s "
      "ON s.run_id = a.run_id AND s.agv = a.agv AND s.state = 'halted' WHERE a.run_id = ?1",
      "SELECT 'lead time of task ' || task_id, dispatch_wait_s + travel_empty_s + travel_loaded_s + wait_s + "
      "service_s + other_s, complete_s - release_s FROM tasks WHERE run_id = ?1 AND complete_s IS NOT NULL",
      "SELECT 'time so far of open task ' || t.task_id, t.dispatch_wait_s + t.travel_empty_s + t.travel_loaded_s + "
      "t.wait_s + t.service_s + t.other_s, r.end_s - t.release_s FROM tasks t JOIN runs r USING (run_id) "
      "WHERE run_id = ?1 AND t.complete_s IS NULL AND t.refused IS NULL AND t.release_s <= r.end_s",
      "SELECT 'conflicts vs runs.wait_s', coalesce((SELECT sum(duration_s) FROM conflicts c WHERE c.run_id = "
      "r.run_id), 0), r.wait_s FROM runs r WHERE r.run_id = ?1",
      "SELECT 'AGVs wait vs runs.wait_s', (SELECT sum(wait_s) FROM agvs a WHERE a.run_id = r.run_id), r.wait_s "
      "FROM runs r WHERE r.run_id = ?1",
      "SELECT 'task energy of AGV ' || a.agv, coalesce((SELECT sum(energy_j) FROM tasks t WHERE t.run_id = "
      "a.run_id AND t.agv = a.agv), 0), a.energy_to_load_j + a.energy_loaded_j FROM agvs a WHERE a.run_id = ?1",
      "SELECT 'makespan', makespan_s, (SELECT max(complete_s) FROM tasks t WHERE t.run_id = r.run_id) "
      "FROM runs r WHERE r.run_id = ?1 AND tasks_completed > 0",
  };
  for (const char* sql : kPairs) {
    for (const auto& row : store.query(sql, {id})) {
      ASSERT_EQ(row.size(), 3u);
      EXPECT_TRUE(close(num(row[1]), num(row[2]))) << row[0] << ": " << row[1] << " vs " << row[2] << "; " << where;
    }
  }
  // Undefined without a completed task: NULL, never 0.
  const auto undefined = store.query(
      "SELECT makespan_s IS NULL, lead_mean_s IS NULL, lead_p50_s IS NULL, energy_per_order_j IS NULL, "
      "tasks_completed = 0 FROM runs WHERE run_id = ?1",
      {id});
  ASSERT_EQ(undefined.size(), 1u);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(undefined[0][k], undefined[0][4]) << "column " << k << "; " << where;
}

struct Tally {
  std::map<std::string, int> seen;
  // The runs that ended stalled (no event left with work undone), by their
  // settings, so that a failure names every one to rerun.
  std::vector<std::string> stalled;
  // Runs that ended in a gridlock (or had a gridlock episode in a shift)
  // with no flat battery to blame: the engine left work undone that the
  // fleet could have done.
  std::vector<std::string> stuck_unexplained;
  void add(const std::string& what) { ++seen[what]; }
};

// A store in a temporary file, closed and removed (with its WAL files) afterwards.
struct TempStore {
  std::filesystem::path path;
  std::optional<ResultStore> open;
  ResultStore& store;
  explicit TempStore(const std::string& name)
      : path(std::filesystem::temp_directory_path() / fmt::format("agvsim_{}_{}.sqlite", name, ::getpid())),
        open((remove_files(), std::optional<ResultStore>(std::in_place, path.string()))),
        store(*open) {}
  ~TempStore() {
    open.reset();
    remove_files();
  }
  void remove_files() const {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  }
};

// Runs the case, checks the result, stores it and checks the stored run.
void run_and_check(const Case& c, const Layout& layout, const std::vector<Task>& tasks, ResultStore& store,
                   Tally& tally) {
  auto policy = make_policy(c.policy, layout, c.seed);
  Simulation sim(layout, tasks, c.config, *policy, nullptr, make_dispatcher(c.dispatcher));
  const RunResult r = sim.run();
  check_result(c, r);
  RunInfo info;
  info.policy = c.policy;
  info.layout = c.label;
  info.tasks_file = c.label;
  info.seed = c.seed;
  info.energy_preset = std::string(to_string(c.config.energy.preset));
  info.scenario = "accounting";
  check_store(c, store, store.write_run(info, r, layout, tasks));
  tally.add(std::string(to_string(r.status)));
  if (r.status == RunStatus::stalled) tally.stalled.push_back(c.describe());
  const bool stuck =
      r.status == RunStatus::gridlock || r.status == RunStatus::unresolvable_deadlock || !r.gridlocks.empty();
  if (stuck && r.flat_batteries.empty()) tally.stuck_unexplained.push_back(c.describe());
  if (stuck && !r.flat_batteries.empty()) tally.add("stuck behind a flat battery");
  if (!r.breakdowns.empty()) tally.add("with breakdowns");
  if (!r.charges.empty()) tally.add("with charges");
  if (!r.flat_batteries.empty()) tally.add("with a flat battery");
  if (r.tasks_completed == 0) tally.add("no task done");
  if (r.wait_s > 0.0) tally.add("with waits");
  if (!r.deadlocks.empty()) tally.add("with deadlocks");
}

std::string summary(const Tally& tally) {
  std::string seen;
  for (const auto& [what, n] : tally.seen) seen += fmt::format("{} {}, ", what, n);
  return seen;
}

TEST(AccountingProperty, SumsHoldOnGeneratedRuns) {
  TempStore db("accounting");
  Tally tally;
  std::size_t runs = 0;
  for (std::uint64_t k = 0; k < kRuns; ++k) {
    const Case c = make_case(0x5eed0000 + 7919 * k);  // a fixed list of seeds
    const Layout layout = make_grid_warehouse(c.layout);
    run_and_check(c, layout, make_tasks(c, layout), db.store, tally);
    ++runs;
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "stopping after the first failing run: " << c.describe();
      break;
    }
  }
  EXPECT_EQ(runs, kRuns);
  std::printf("%zu runs: %s\n", runs, summary(tally).c_str());
  // A run that stopped making progress is a failure, whatever its exit
  // code: none may end stalled (its events ran out with work undone).
  EXPECT_TRUE(tally.stalled.empty()) << tally.stalled.size() << " stalled runs:\n"
                                     << fmt::format("{}", fmt::join(tally.stalled, "\n"));
  // Gridlocks only where the fleet is truly trapped. The generated layouts
  // are well-formed (the resolver frees every wait-for cycle on them), but a
  // small battery can run flat on the way to a charger, and a flat AGV
  // holds its node for good (docs/shifts.md): it keeps its own orders
  // undone and can close the only way to a door, charger or repair bay.
  // Counted exactly, so that a change that strands AGVs some other way, or
  // strands more of them, fails here. (20 while AGVs done with their fixed
  // tasks still broke down and drove to the repair bay: three of them ran flat so.)
  EXPECT_TRUE(tally.stuck_unexplained.empty()) << tally.stuck_unexplained.size() << " runs stuck without a flat battery:\n"
                                               << fmt::format("{}", fmt::join(tally.stuck_unexplained, "\n"));
  EXPECT_EQ(tally.seen["stuck behind a flat battery"], 17);
  // The generator must reach the situations the sums are about.
  EXPECT_GT(tally.seen["with breakdowns"], 10);
  EXPECT_GT(tally.seen["with charges"], 10);
  EXPECT_GT(tally.seen["sim_time_limit"] + tally.seen["shift_end"], 30);
  EXPECT_GT(tally.seen["no task done"], 0);
}

// Seeds of the generator that once stalled, one per cause: each ends with
// its work done or the shift's clock run out, never stalled or gridlocked.
TEST(AccountingProperty, OnceStalledSeedsRunToTheirEnd) {
  struct Once {
    std::uint64_t seed;
    const char* cause;
    bool completes = false;  // fixed tasks the run finishes: it must end then, not at its time limit
  };
  const Once kOnce[] = {
      {1594102865, "idle stay: an AGV waited for one that turned idle in its way, never nudged"},
      {1592709121, "soc below low_soc at t = 0: the run ended before the first sample sent them to charge"},
      {1592804149, "a charger offered while its last user still stood on it: the queue was never served"},
      {1593944485,
       "a broken AGV queued for the repair bay stood in the way of the one holding it; then, its tasks done, "
       "idle AGVs kept breaking down (a failure every 288 s) until the 8-hour limit",
       true},
  };
  for (const Once& o : kOnce) {
    const Case c = make_case(o.seed);
    const Layout layout = make_grid_warehouse(c.layout);
    auto policy = make_policy(c.policy, layout, c.seed);
    Simulation sim(layout, make_tasks(c, layout), c.config, *policy, nullptr, make_dispatcher(c.dispatcher));
    const RunResult r = sim.run();
    check_result(c, r);
    // Or cut off by its max_sim_time (a run of the generator may be).
    EXPECT_TRUE(r.status == RunStatus::completed || r.status == RunStatus::shift_end ||
                r.status == RunStatus::sim_time_limit)
        << to_string(r.status) << " (" << o.cause << "); " << c.describe();
    std::printf("seed %llu: %s, %zu of %zu tasks, end %.0f s\n", static_cast<unsigned long long>(o.seed),
                std::string(to_string(r.status)).c_str(), r.tasks_completed, r.tasks.size(), r.end_s);
    EXPECT_TRUE(r.gridlocks.empty()) << o.cause << "; " << c.describe();
    if (!o.completes) continue;
    EXPECT_EQ(r.status, RunStatus::completed) << o.cause << "; " << c.describe();
    EXPECT_EQ(r.tasks_completed, r.tasks.size());
    // Ends once the AGVs are home from the last task: a drive across the small
    // warehouse and, at worst, one breakdown on the way (response and repair).
    const double home_bound_s = 600.0 + c.config.breakdowns.response_s + c.config.breakdowns.repair_s;
    EXPECT_LE(r.end_s, r.makespan_s + home_bound_s) << "makespan " << r.makespan_s << " s; " << c.describe();
  }
}

// The paper's warehouse and its 8-hour shift of orders (30 AGVs) with
// breakdowns every hour and small batteries: the scale users run.
TEST(AccountingProperty, SumsHoldOnThePaperShiftWithBreakdowns) {
  const Layout layout = load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  const std::vector<Task> orders = load_tasks(std::string(AGVSIM_SOURCE_DIR) + "/data/paper/orders.csv", layout);
  TempStore db("accounting_paper");
  Tally tally;
  struct PaperRun {
    const char* policy;
    const char* dispatcher;
    IdleRule idle;
    double battery_kwh;
  };
  // Home parking (simulate's default) with breakdowns is where a broken AGV
  // finds its home taken and once turned idle with its order.
  const PaperRun kPaperRuns[] = {{"dstar-lite", "fifo-nearest", IdleRule::home, 1.0},
                                 {"shortest", "energy", IdleRule::nearest_park, 0.3},
                                 {"reserve", "fifo-nearest", IdleRule::home, 0.3}};
  for (const PaperRun& p : kPaperRuns) {
    Case c;
    c.label = fmt::format("data/paper orders, idle {}, battery {} kWh", to_string(p.idle), p.battery_kwh);
    c.seed = 7;
    c.policy = p.policy;
    c.dispatcher = p.dispatcher;
    c.shift = true;
    c.config.seed = c.seed;
    c.config.agv_count = 30;
    c.config.idle = p.idle;
    c.config.shift_s = 8 * 3600.0;
    c.config.breakdowns.mtbf_s = 3600.0;
    c.config.battery.capacity_j = p.battery_kwh * 3.6e6;
    run_and_check(c, layout, orders, db.store, tally);
  }
  std::printf("paper shifts: %s\n", summary(tally).c_str());
  EXPECT_GT(tally.seen["with breakdowns"], 0);
}

}  // namespace
}  // namespace agvsim
