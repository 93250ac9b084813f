// Placeholder until the figures land (issue 6, in progress): writes nothing.
#include "agvsim/reports/figures.hpp"

namespace agvsim {

std::vector<std::string> write_report_figures(const ResultStore&, const ReportFilter&, const std::string&) {
  return {};
}

}  // namespace agvsim
