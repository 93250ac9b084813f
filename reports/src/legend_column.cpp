// The legend column of the route map, congestion map and Gantt chart.
#include "figure_parts.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace agvsim::figures {

double legend_column_width_px(const std::vector<LegendRow>& rows, const LegendLook& look) {
  double widest = 0.0;
  for (const auto& row : rows) {
    widest = std::max(widest, row.swatch == LegendSwatch::heading
                                  ? estimated_text_width_px(row.text, look.heading_font_px)
                                  : look.swatch_px + estimated_text_width_px(row.text, look.entry_font_px));
  }
  return widest;
}

void draw_diamond(SvgDocument& svg, SvgPoint c, double r, const SvgStyle& style) {
  const std::array<SvgPoint, 5> corners = {SvgPoint{c.x_px, c.y_px - r}, SvgPoint{c.x_px + r, c.y_px},
                                           SvgPoint{c.x_px, c.y_px + r}, SvgPoint{c.x_px - r, c.y_px},
                                           SvgPoint{c.x_px, c.y_px - r}};
  svg.polyline(corners, style);
}

void draw_legend_column(SvgDocument& svg, const std::vector<LegendRow>& rows, SvgPoint corner,
                     std::string_view group_id, const LegendLook& look) {
  const auto heading = text_style(look.heading_font_px, "#222222", "start", "bold");
  const auto entry = text_style(look.entry_font_px, "#222222");
  constexpr double kMarkRadius_px = 6.0;
  const double x = corner.x_px;
  double y = corner.y_px;
  svg.begin_group({}, group_id);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const SvgPoint mark{x + kMarkRadius_px + 1.0, y - 4.0};
    switch (row.swatch) {
      case LegendSwatch::heading:
        if (i > 0) y += look.row_px / 2.0;  // a gap before each new section
        svg.text(x, y, row.text, heading);
        y += look.row_px;
        continue;
      case LegendSwatch::line: svg.line({x, y - 4.0}, {x + 16.0, y - 4.0}, row.style); break;
      case LegendSwatch::circle: svg.circle(mark.x_px, mark.y_px, kMarkRadius_px, row.style); break;
      case LegendSwatch::diamond: draw_diamond(svg, mark, kMarkRadius_px, row.style); break;
      case LegendSwatch::box: svg.rect(x, y - 10.0, 14.0, 10.0, row.style); break;
    }
    svg.text(x + look.swatch_px, y, row.text, entry);
    y += look.row_px;
  }
  svg.end_group();
  // The last row's descenders, and a little air below them.
  svg.grow_to(0.0, std::ceil(y - look.row_px + look.entry_font_px));
}

}  // namespace agvsim::figures
