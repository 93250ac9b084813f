#include "shift_options.hpp"

#include "number_checks.hpp"


#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace agvsim::cli {
namespace {
constexpr double kJoulesPerKwh = 3.6e6;
constexpr double kWattsPerKw = 1e3;

std::string clock_text(double t_s) {
  const auto total = static_cast<long long>(t_s);
  return fmt::format("{:02}:{:02}:{:02}", total / 3600, (total / 60) % 60, total % 60);
}
}  // namespace

void add_shift_options(CLI::App& c, ShiftSpec& o) {
  c.add_option("--dispatch", o.dispatch,
               "Dispatcher: fixed (task i -> AGV i), fifo-nearest, energy (default: fixed with "
               "--tasks, fifo-nearest with --orders)")
      ->check(CLI::IsMember(list_dispatchers()));
  c.add_option("--agvs", o.agvs, "Fleet size (default: one per task; 30 with --orders)")
      ->check(positive_number());
  c.add_option("--hours", o.hours, "Shift length in hours (default with --orders: up to the last release)")
      ->check(positive_number());
  c.add_option("--idle", o.idle, "Where idle AGVs go: home, nearest-park, stay")
      ->check(CLI::IsMember({"home", "nearest-park", "stay"}))
      ->capture_default_str();
  c.add_option("--stock", o.stock, "Rack stock (stock.csv: node,capacity,fill); default: the layout's");
  c.add_flag("--no-stock", o.no_stock, "Do not track rack stock (no order is refused)");
  c.add_option_function<double>(
       "--battery-kwh", [&o](double v) { o.battery.capacity_j = v * kJoulesPerKwh; },
       fmt::format("Battery capacity, kWh [{}]", o.battery.capacity_j / kJoulesPerKwh))
      ->check(positive_number());
  c.add_option("--initial-soc", o.battery.initial_soc, "State of charge at the start, 0..1")
      ->check(number_in(0.0, 1.0))
      ->capture_default_str();
  c.add_option("--low-soc", o.battery.low_soc, "Go to charge below this state of charge")
      ->check(number_in(0.0, 1.0))
      ->capture_default_str();
  c.add_option("--target-soc", o.battery.target_soc, "Charge up to this state of charge (< 1)")
      ->check(number_in(0.0, 0.999))
      ->capture_default_str();
  c.add_option_function<double>(
       "--charge-kw", [&o](double v) { o.battery.charge_power_w = v * kWattsPerKw; },
       fmt::format("Charger power, kW [{}]", o.battery.charge_power_w / kWattsPerKw))
      ->check(positive_number());
  c.add_option("--mtbf-h", o.mtbf_h, "Mean time between breakdowns per AGV, hours (0: none)")
      ->check(non_negative_number())
      ->capture_default_str();
  c.add_option("--response-min", o.response_min, "A broken AGV waits this long for a technician, min")
      ->check(non_negative_number())
      ->capture_default_str();
  c.add_option("--repair-min", o.repair_min, "Repair time at the repair node, min")
      ->check(non_negative_number())
      ->capture_default_str();
  c.add_option("--deadlock-retry", o.deadlock_retry_s,
               "With --orders: AGVs of a gridlock no one can back out of decide again after this "
               "long, s (0: the run ends there)")
      ->check(non_negative_number())
      ->capture_default_str();
  c.add_option("--bay-admission", o.bay_admission_nodes,
               "An AGV bound for a cul-de-sac of at most this many nodes (a door or park bay) waits short "
               "of its mouth while another AGV is in it (0: off; docs/engine.md, \"Bays\")")
      ->capture_default_str();
  c.add_option("--max-agvs-per-bay", o.max_agvs_per_bay,
               "Dynamic dispatch offers an order only while a bay it needs has fewer AGVs bound for it "
               "(0: no limit; docs/shifts.md, \"Capacity\")")
      ->capture_default_str();
  c.add_option("--sample-interval", o.sample_interval_s, "Battery and charger-queue sampling, s")
      ->check(positive_number())
      ->capture_default_str();
}

void ProgressPrinter::on_progress(const RunProgress& p) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::seconds(1)) return;
  last_ = now;
  const double wall_s = std::chrono::duration<double>(now - start_).count();
  const double done = p.end_s > 0.0 ? std::clamp(p.now_s / p.end_s, 0.0, 1.0) : 0.0;
  const double eta_s = done > 0.0 ? wall_s * (1.0 - done) / done : 0.0;
  fmt::print(stderr, "\rsim {} / {} | orders {} / {} | ETA {:.0f} s   ", clock_text(p.now_s),
             clock_text(p.end_s), p.orders_done, p.orders, eta_s);
  std::fflush(stderr);
  printed_ = true;
}

void ProgressPrinter::finish() {
  if (printed_) fmt::print(stderr, "\n");
  printed_ = false;
}

}  // namespace agvsim::cli
