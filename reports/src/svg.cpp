#include "agvsim/reports/svg.hpp"

#include "agvsim/io/text_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>

namespace agvsim {
namespace {

// Coordinates to 0.01 px: sub-pixel enough for any zoom, and stable text for diffs.
std::string number(double value) {
  std::string text = fmt::format("{:.2f}", value);
  while (text.back() == '0') text.pop_back();
  if (text.back() == '.') text.pop_back();
  if (text == "-0") text = "0";
  return text;
}

std::string attributes(const SvgStyle& s) {
  std::string out;
  if (!s.css_class.empty()) out += fmt::format(" class=\"{}\"", xml_escape(s.css_class));
  if (!s.fill.empty()) out += fmt::format(" fill=\"{}\"", xml_escape(s.fill));
  if (!s.stroke.empty()) out += fmt::format(" stroke=\"{}\"", xml_escape(s.stroke));
  if (s.stroke_width_px > 0.0) out += fmt::format(" stroke-width=\"{}\"", number(s.stroke_width_px));
  if (s.opacity < 1.0) out += fmt::format(" opacity=\"{}\"", number(s.opacity));
  if (!s.dash_array.empty()) out += fmt::format(" stroke-dasharray=\"{}\"", xml_escape(s.dash_array));
  if (!s.marker_mid.empty()) out += fmt::format(" marker-mid=\"url(#{})\"", xml_escape(s.marker_mid));
  return out;
}

}  // namespace

double estimated_text_width_px(std::string_view text, double font_size_px) {
  // DejaVu Sans averages about 0.55 em per character, bold capitals more;
  // 0.62 em errs on the side of room.
  constexpr double kEmPerCharacter = 0.62;
  std::size_t characters = 0;
  for (const char c : text) characters += (static_cast<unsigned char>(c) & 0xC0U) == 0x80U ? 0 : 1;
  return static_cast<double>(characters) * kEmPerCharacter * font_size_px;
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const auto byte = static_cast<unsigned char>(c);
    switch (c) {
      case '&': out += "&amp;"; ++i; continue;
      case '<': out += "&lt;"; ++i; continue;
      case '>': out += "&gt;"; ++i; continue;
      case '"': out += "&quot;"; ++i; continue;
      case '\'': out += "&apos;"; ++i; continue;
      default: break;
    }
    if (byte < 0x20 && c != '\t' && c != '\n' && c != '\r') {
      // XML 1.0 allows no other control character, not even as &#1;: show
      // its Unicode control picture (U+2400 + code, e.g. U+2401 for 0x01).
      const unsigned picture = 0x2400U + byte;
      out += static_cast<char>(0xE0U | (picture >> 12));
      out += static_cast<char>(0x80U | ((picture >> 6) & 0x3FU));
      out += static_cast<char>(0x80U | (picture & 0x3FU));
      ++i;
      continue;
    }
    const std::size_t length = utf8_sequence_length(text, i);
    if (length == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD: the document says UTF-8, so no stray byte may pass
      ++i;
      continue;
    }
    out.append(text.substr(i, length));
    i += length;
  }
  return out;
}

SvgStyle fill_style(std::string_view fill, std::string_view stroke, double stroke_width_px) {
  SvgStyle style;
  style.fill = fill;
  style.stroke = stroke;
  style.stroke_width_px = stroke_width_px;
  return style;
}

SvgStyle stroke_style(std::string_view stroke, double stroke_width_px) {
  SvgStyle style;
  style.stroke = stroke;
  style.stroke_width_px = stroke_width_px;
  return style;
}

SvgTextStyle text_style(double font_size_px, std::string_view fill, std::string_view anchor,
                        std::string_view font_weight) {
  SvgTextStyle style;
  style.font_size_px = font_size_px;
  style.fill = fill;
  style.anchor = anchor;
  style.font_weight = font_weight;
  return style;
}

SvgDocument::SvgDocument(double width_px, double height_px)
    : width_px_(width_px), height_px_(height_px) {}

void SvgDocument::title(std::string_view text) {
  title_ += fmt::format("<title>{}</title>\n", xml_escape(text));
}

void SvgDocument::background(std::string_view colour) { background_ = colour; }

void SvgDocument::grow_to(double width_px, double height_px) {
  width_px_ = std::max(width_px_, width_px);
  height_px_ = std::max(height_px_, height_px);
}

void SvgDocument::arrow_marker(std::string_view id, std::string_view colour, double size_px) {
  defs_ += fmt::format(
      "<marker id=\"{0}\" viewBox=\"0 0 10 10\" refX=\"5\" refY=\"5\" markerUnits=\"userSpaceOnUse\" "
      "markerWidth=\"{1}\" markerHeight=\"{1}\" orient=\"auto\">"
      "<path d=\"M0,0 L10,5 L0,10 z\" fill=\"{2}\"/></marker>\n",
      xml_escape(id), number(size_px), xml_escape(colour));
}

void SvgDocument::begin_group(const SvgStyle& style, std::string_view id) {
  std::string id_attribute;
  if (!id.empty()) id_attribute = fmt::format(" id=\"{}\"", xml_escape(id));
  body_ += fmt::format("<g{}{}>\n", id_attribute, attributes(style));
  ++open_groups_;
}

void SvgDocument::end_group() {
  assert(open_groups_ > 0 && "end_group without begin_group");
  body_ += "</g>\n";
  --open_groups_;
}

void SvgDocument::rect(double x_px, double y_px, double width_px, double height_px,
                       const SvgStyle& style) {
  body_ += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"{}/>\n", number(x_px),
                       number(y_px), number(width_px), number(height_px), attributes(style));
}

void SvgDocument::circle(double cx_px, double cy_px, double r_px, const SvgStyle& style) {
  body_ += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\"{}/>\n", number(cx_px), number(cy_px),
                       number(r_px), attributes(style));
}

void SvgDocument::line(SvgPoint a, SvgPoint b, const SvgStyle& style) {
  body_ += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"{}/>\n", number(a.x_px),
                       number(a.y_px), number(b.x_px), number(b.y_px), attributes(style));
}

void SvgDocument::polyline(std::span<const SvgPoint> points, const SvgStyle& style) {
  std::string coordinates;
  for (const auto& p : points) {
    if (!coordinates.empty()) coordinates += ' ';
    coordinates += number(p.x_px) + ',' + number(p.y_px);
  }
  body_ += fmt::format("<polyline points=\"{}\"{}/>\n", coordinates, attributes(style));
}

void SvgDocument::text(double x_px, double y_px, std::string_view content,
                       const SvgTextStyle& style) {
  std::string extra;
  if (style.anchor != "start") extra += fmt::format(" text-anchor=\"{}\"", xml_escape(style.anchor));
  if (!style.font_weight.empty()) {
    extra += fmt::format(" font-weight=\"{}\"", xml_escape(style.font_weight));
  }
  if (!style.halo.empty()) {
    // paint-order draws the outline under the glyphs, so it widens nothing.
    constexpr double kHaloPerFontSize = 0.3;
    extra += fmt::format(" stroke=\"{}\" stroke-width=\"{}\" paint-order=\"stroke\"",
                         xml_escape(style.halo), number(style.font_size_px * kHaloPerFontSize));
  }
  if (style.rotate_deg != 0.0) {
    extra += fmt::format(" transform=\"rotate({} {} {})\"", number(style.rotate_deg), number(x_px),
                         number(y_px));
  }
  body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" fill=\"{}\"{}>{}</text>\n",
                       number(x_px), number(y_px), number(style.font_size_px),
                       xml_escape(style.fill), extra, xml_escape(content));
}

std::string SvgDocument::finish() {
  while (open_groups_ > 0) end_group();
  // The size is known only now: drawings may have grown it.
  std::string out = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n",
      number(width_px_), number(height_px_));
  out += title_;
  if (!defs_.empty()) out += "<defs>\n" + defs_ + "</defs>\n";
  if (!background_.empty()) {
    out += fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"{}\"/>\n", number(width_px_),
                       number(height_px_), xml_escape(background_));
  }
  out += body_;
  out += "</svg>\n";
  return out;
}

}  // namespace agvsim
