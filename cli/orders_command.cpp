// `agvsim orders generate`: a shift's orders drawn from the order stream
// (agvsim/core/order_stream.hpp), written as a tasks.csv that simulate reads.
#include "atomic_write.hpp"
#include "command.hpp"
#include "number_checks.hpp"

#include "agvsim/core/order_stream.hpp"
#include "agvsim/io/csv.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"

#include <fmt/format.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace agvsim::cli {
namespace {

struct GenerateArguments {
  std::string layout = std::string(AGVSIM_DEFAULT_DATA_DIR) + "/paper";
  std::string output_path;
  std::string mix_text;      // "delivered:transported:relocated"; empty: the config's default
  std::string profile_text = std::string(to_string(OrderStreamConfig{}.profile));
  double due_after_s = *OrderStreamConfig{}.due_after_s;
  bool no_due = false;
  OrderStreamConfig stream;
};

// "12:12:6" as three finite weights >= 0, not all 0; nullopt otherwise.
std::optional<std::array<double, 3>> parse_mix(std::string_view text) {
  std::array<double, 3> weights{};
  std::size_t start = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const bool last = i + 1 == weights.size();
    const std::size_t end = last ? text.size() : text.find(':', start);
    if (end == std::string_view::npos) return std::nullopt;
    const auto weight = parse_double(text.substr(start, end - start));
    if (!weight || *weight < 0.0) return std::nullopt;
    weights[i] = *weight;
    start = end + 1;
  }
  if (weights[0] + weights[1] + weights[2] <= 0.0) return std::nullopt;
  return weights;
}

CLI::Validator mix_validator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (parse_mix(text)) return {};
        return fmt::format(
            "'{}' is not a mix: give three weights >= 0, not all 0, as "
            "delivered:transported:relocated (e.g. 12:12:6)",
            text);
      },
      "D:T:R", "mix");
}

CLI::Validator profile_validator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (parse_arrival_profile(text)) return {};
        return fmt::format("unknown profile '{}' (expected flat, waves or peak)", text);
      },
      "flat|waves|peak", "profile");
}

int generate(const GenerateArguments& args) {
  OrderStreamConfig config = args.stream;
  if (!args.mix_text.empty()) config.mix = *parse_mix(args.mix_text);  // checked by the validator
  config.profile = *parse_arrival_profile(args.profile_text);
  config.due_after_s = args.no_due ? std::nullopt : std::optional<double>(args.due_after_s);

  const Layout layout = load_layout(args.layout);
  const auto orders = generate_orders(layout, config);
  write_file_atomically(args.output_path, format_tasks_csv(orders));

  std::array<std::size_t, 3> by_type{};
  for (const auto& order : orders) ++by_type[static_cast<std::size_t>(order.type)];
  fmt::print(status_stream_for(args.output_path), "wrote {}: {} orders (delivered {}, transported {}, relocated {}) over {:g} h, {} profile, seed {}\n",
             args.output_path, orders.size(), by_type[0], by_type[1], by_type[2], config.hours,
             to_string(config.profile), config.seed);
  return kExitOk;
}

}  // namespace

void add_orders_commands(CLI::App& app, CommandActions& actions) {
  auto* orders = app.add_subcommand("orders", "Generate a shift's orders");
  orders->require_subcommand(1);

  // On the heap, shared with the action: the parser fills it after this returns.
  auto args = std::make_shared<GenerateArguments>();
  auto* command = orders->add_subcommand(
      "generate",
      "Draw orders arriving as a Poisson process over a shift and write them as a tasks.csv");
  command->add_option("--layout", args->layout, "Layout: a folder of CSV files, a MovingAI .map, a VDA LIF .lif.json or an openTCS .xml "
                     "(docs/formats.md)")->capture_default_str();
  command->add_option("--hours", args->stream.hours, "Shift length in hours")
      ->required()
      ->check(positive_number());
  command->add_option("--rate", args->stream.rate_per_hour, "Mean orders per hour over the shift")
      ->required()
      ->check(positive_number());
  command->add_option("--mix", args->mix_text,
                      "Relative weights delivered:transported:relocated (default 12:12:6, Table 1)")
      ->check(mix_validator());
  command->add_option("--profile", args->profile_text,
                      "Rate over the shift: flat, waves (three waves) or peak (one in the middle)")
      ->capture_default_str()
      ->check(profile_validator());
  command->add_option("--amplitude", args->stream.profile_amplitude,
                      "How far waves and peak swing the rate around its mean, as a fraction in [0, 1]")
      ->capture_default_str()
      ->check(number_in(0.0, 1.0));
  command->add_option("--seed", args->stream.seed, "Seed of the order stream")->capture_default_str();
  auto* due = command->add_option("--due-after", args->due_after_s,
                                  "Each order is due this many seconds after its release")
                  ->capture_default_str()
                  ->check(non_negative_number());
  command->add_flag("--no-due", args->no_due, "Leave due_s empty")->excludes(due);
  command->add_option("-o,--output", args->output_path, "orders CSV to write")->required();
  actions.push_back({command, [args] { return generate(*args); }});
}

}  // namespace agvsim::cli
